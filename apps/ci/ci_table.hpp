// ci table schema (tables/ci.toml) and its typed view.
#pragma once

#include <cstdint>
#include <string>

#include <fsw/table.hpp>

namespace ci {

extern const fsw::TableSchema kCiTableSchema;

struct CiParams {
  std::string mode;             // "sim", "bench" or "flight"
  std::string bind_address;     // dotted quad
  std::uint16_t port = 1234;
  std::uint32_t max_packets_per_cycle = 256;
  std::uint32_t max_packet_bytes = 1024;
  std::uint32_t socket_rcvbuf_bytes = 1 << 20;
  bool allow_unauthenticated = false;
  bool create_dev_key = false;
  std::string key_file;         // "" = default_key_path()
  std::string counter_file;     // "" = default_flight_counter_path()
  bool counter_fsync = false;
  std::uint64_t hk_period_us = 1000000;
};

// Reads a validated table image (start-up only: builds strings).
CiParams read_params(const fsw::TableImage& t);

}  // namespace ci

// ci table schema (tables/ci.toml) and its typed view.
#pragma once

#include <cstdint>
#include <cstddef>

#include <fsw/table.hpp>

namespace ci {

extern const fsw::TableSchema kCiTableSchema;

// Fixed storage (the schema bounds every string): a ground-activated table is read at ci's
// safe point on the scheduled path, where nothing may allocate.
constexpr std::size_t kModeChars = 8;      // "sim", "bench", "flight" (schema: 3..6)
constexpr std::size_t kAddressChars = 16;  // dotted quad (schema: 7..15)
constexpr std::size_t kPathChars = 64;     // key_file, counter_file (schema: 0..63)

struct CiParams {
  char mode[kModeChars] = "sim";
  char bind_address[kAddressChars] = "0.0.0.0";
  std::uint16_t port = 1234;
  std::uint32_t max_packets_per_cycle = 256;
  std::uint32_t max_packet_bytes = 1024;
  std::uint32_t socket_rcvbuf_bytes = 1 << 20;
  bool allow_unauthenticated = false;
  bool create_dev_key = false;
  char key_file[kPathChars] = "";       // "" = default_key_path()
  char counter_file[kPathChars] = "";   // "" = default_flight_counter_path()
  bool counter_fsync = false;
  std::uint64_t hk_period_us = 1000000;
};

// The first key whose change a running ci cannot apply (socket, keys, counter file and the
// authentication rules are set up once at start-up), or nullptr if next only changes what
// ci can take at its safe point (max_packets_per_cycle, socket_rcvbuf_bytes, hk_period_us).
const char* startup_only_change(const CiParams& active, const CiParams& next);

// Reads a validated table image (no allocation).
CiParams read_params(const fsw::TableImage& t);

}  // namespace ci

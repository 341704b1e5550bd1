// to table schema (tables/to.toml) and its typed view.
#pragma once

#include <cstdint>

#include <fsw/table.hpp>

#include "to_router.hpp"

namespace to {

constexpr std::size_t kTableRoutesMax = 32;  // fsw tables hold arrays of up to 32

extern const fsw::TableSchema kToTableSchema;

// Fixed storage: a ground-activated table is read on the scheduled path (at to's safe point).
constexpr std::size_t kAddressChars = 16;  // "255.255.255.255" + NUL (the schema allows 7..15)

struct ToParams {
  char ground_address[kAddressChars] = "127.0.0.1";
  std::uint16_t ground_port = 1235;
  std::uint32_t max_packets_per_cycle = 256;
  std::uint16_t pipe_depth = 64;
  bool downlink_all_hk = true;
  double hk_max_rate_hz = 1.0;
  std::uint64_t hk_period_us = 1000000;
  std::size_t route_count = 0;
  Route routes[kTableRoutesMax];
};

ToParams read_params(const fsw::TableImage& t);
// 0 Hz means "no limit".
std::uint32_t interval_from_rate(double rate_hz);

}  // namespace to

// to parameters (tables/to.toml): declared once, here.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/params.hpp"
#include "to_router.hpp"

namespace to {

constexpr std::size_t kTableRoutesMax = 32;  // fsw tables hold arrays of up to 32

// name, [type,] unit, min, max, default, flags, description. Only the pipe depth is fixed at
// start-up (it sizes the bus pipe); the address, the limits and the routes are taken at to's
// next cycle. Strings are fixed storage, so a ground table is read without allocating.
#define TO_PARAMS(F, I, B, S, A)                                                                               \
  S(ground_address, 7, 15, "127.0.0.1", fsw::kRequired, "IPv4 address telemetry is sent to")                  \
  I(ground_port, std::uint16_t, "", 1, 65535, 1235, fsw::kTunable, "UDP telemetry port (TO_LAB uses 1235)")    \
  I(max_packets_per_cycle, std::uint32_t, "", 1, 4096, 256, fsw::kTunable, "bus packets forwarded per cycle")  \
  I(pipe_depth, std::uint16_t, "", 4, 64, 64, fsw::kStartupOnly, "depth of TO's bus pipe")                      \
  B(downlink_all_hk, true, fsw::kTunable, "also route every *.HK packet in the dictionary at hk_max_rate_hz")   \
  F(hk_max_rate_hz, "Hz", 0, 100, 1, fsw::kTunable, "rate limit of the automatic HK routes (0 = none)")         \
  I(hk_period_us, std::uint64_t, "us", 100000, 10000000, 1000000, fsw::kTunable, "TO's own housekeeping period") \
  A(route_mids, std::uint16_t, "", 0, 4095, 0, kTableRoutesMax, (), fsw::kTunable, "telemetry ids sent to the ground") \
  A(route_max_rate_hz, double, "Hz", 0, 1000, 0, kTableRoutesMax, (), fsw::kTunable,                           \
    "per-id rate limit, same order as route_mids (0 = every packet)")

// The table's values as declared.
struct TableParams {
  FSW_PARAM_FIELDS(TO_PARAMS)
};

// Plus the routes derived from the two arrays (read_params fills them).
struct ToParams : TableParams {
  std::size_t route_count = 0;
  Route routes[kTableRoutesMax];
};

extern const fsw::TableSchema kToTableSchema;
bool read_params(const fsw::TableImage& t, TableParams& out);
bool read_params(const fsw::TableImage& t, ToParams& out);
// 0 Hz means "no limit".
std::uint32_t interval_from_rate(double rate_hz);

}  // namespace to

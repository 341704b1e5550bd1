#include "to_table.hpp"

#include <cmath>
#include <cstdio>
#include <iterator>

namespace to {

namespace {

bool rule_routes(const fsw::TableImage& t, char* msg, std::size_t cap) {
  double mids[kTableRoutesMax];
  double rates[kTableRoutesMax];
  const std::size_t n = t.get_array("route_mids", mids, kTableRoutesMax);
  const std::size_t m = t.get_array("route_max_rate_hz", rates, kTableRoutesMax);
  if (n != m) {
    std::snprintf(msg, cap, "route_mids has %zu entries, route_max_rate_hz %zu", n, m);
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto mid = static_cast<std::uint32_t>(mids[i]);
    if (mids[i] != std::floor(mids[i]) || mid > fsw::kMaxMsgId || fsw::mid_is_cmd(static_cast<fsw::MsgId>(mid))) {
      std::snprintf(msg, cap, "route_mids[%zu] = %.0f is not a telemetry id (0x0000-0x0FFF)", i, mids[i]);
      return false;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (mids[j] == mids[i]) {
        std::snprintf(msg, cap, "route_mids[%zu] repeats 0x%04X", i, mid);
        return false;
      }
    }
  }
  return true;
}

bool rule_address(const fsw::TableImage& t, char* msg, std::size_t cap) {
  unsigned a, b, c, d;
  char extra;
  if (std::sscanf(t.get_string("ground_address"), "%u.%u.%u.%u%c", &a, &b, &c, &d, &extra) == 4 &&
      a < 256 && b < 256 && c < 256 && d < 256) {
    return true;
  }
  std::snprintf(msg, cap, "ground_address must be a dotted quad such as 127.0.0.1");
  return false;
}

const fsw::ParamDesc kParams[] = {
    {"ground_address", fsw::ParamType::kString, "", 7, 15, true, "IPv4 address telemetry is sent to"},
    {"ground_port", fsw::ParamType::kInt, "", 1, 65535, false, "UDP telemetry port (TO_LAB uses 1235)", 1235},
    {"max_packets_per_cycle", fsw::ParamType::kInt, "", 1, 4096, false, "bus packets forwarded per cycle", 256},
    {"pipe_depth", fsw::ParamType::kInt, "", 4, 64, false, "depth of TO's bus pipe", 64},
    {"downlink_all_hk", fsw::ParamType::kBool, "", 0, 1, false,
     "also route every *.HK packet in the dictionary at hk_max_rate_hz", 1},
    {"hk_max_rate_hz", fsw::ParamType::kFloat, "Hz", 0, 100, false, "rate limit of the automatic HK routes (0 = none)", 1},
    {"hk_period_us", fsw::ParamType::kInt, "us", 100000, 10000000, false, "TO's own housekeeping period", 1000000},
    {"route_mids", fsw::ParamType::kIntArray, "", 0, 4095, false, "telemetry ids sent to the ground", 0, "", 0, 32},
    {"route_max_rate_hz", fsw::ParamType::kFloatArray, "Hz", 0, 1000, false,
     "per-id rate limit, same order as route_mids (0 = every packet)", 0, "", 0, 32},
};

const fsw::CrossRule kRules[] = {
    {"routes_consistent", "route arrays have equal length; ids are telemetry and unique", rule_routes},
    {"ground_address_dotted_quad", "ground_address parses as IPv4", rule_address},
};

}  // namespace

const fsw::TableSchema kToTableSchema = {
    "to", "to.toml", "Telemetry output: ground address, routes and rate limits",
    kParams, std::size(kParams), kRules, std::size(kRules)};

std::uint32_t interval_from_rate(double rate_hz) {
  if (!(rate_hz > 0)) return 0;
  return static_cast<std::uint32_t>(1e6 / rate_hz);
}

ToParams read_params(const fsw::TableImage& t) {
  ToParams p;
  std::snprintf(p.ground_address, sizeof p.ground_address, "%s", t.get_string("ground_address"));
  p.ground_port = static_cast<std::uint16_t>(t.get_int("ground_port", 1235));
  p.max_packets_per_cycle = static_cast<std::uint32_t>(t.get_int("max_packets_per_cycle", 256));
  p.pipe_depth = static_cast<std::uint16_t>(t.get_int("pipe_depth", 64));
  p.downlink_all_hk = t.get_bool("downlink_all_hk", true);
  p.hk_max_rate_hz = t.get_float("hk_max_rate_hz", 1.0);
  p.hk_period_us = static_cast<std::uint64_t>(t.get_int("hk_period_us", 1000000));
  double mids[kTableRoutesMax];
  double rates[kTableRoutesMax];
  const std::size_t n = t.get_array("route_mids", mids, kTableRoutesMax);
  const std::size_t m = t.get_array("route_max_rate_hz", rates, kTableRoutesMax);
  p.route_count = n < m ? n : m;
  for (std::size_t i = 0; i < p.route_count; ++i) {
    p.routes[i].mid = static_cast<fsw::MsgId>(mids[i]);
    p.routes[i].min_interval_us = interval_from_rate(rates[i]);
  }
  return p;
}

}  // namespace to

#include "to_table.hpp"

#include <cmath>
#include <cstdio>
#include <iterator>

namespace to {

namespace {

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(TO_PARAMS)};

bool routes_consistent(const TableParams& p, char* msg, std::size_t cap) {
  if (p.route_mids_count != p.route_max_rate_hz_count) {
    std::snprintf(msg, cap, "route_mids has %u entries, route_max_rate_hz %u", p.route_mids_count,
                  p.route_max_rate_hz_count);
    return false;
  }
  for (std::size_t i = 0; i < p.route_mids_count; ++i) {
    const fsw::MsgId mid = p.route_mids[i];
    if (mid > fsw::kMaxMsgId || fsw::mid_is_cmd(mid)) {
      std::snprintf(msg, cap, "route_mids[%zu] = %u is not a telemetry id (0x0000-0x0FFF)", i, mid);
      return false;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (p.route_mids[j] == mid) {
        std::snprintf(msg, cap, "route_mids[%zu] repeats 0x%04X", i, mid);
        return false;
      }
    }
  }
  return true;
}

bool ground_address_dotted_quad(const TableParams& p, char* msg, std::size_t cap) {
  unsigned a, b, c, d;
  char extra;
  if (std::sscanf(p.ground_address, "%u.%u.%u.%u%c", &a, &b, &c, &d, &extra) == 4 && a < 256 && b < 256 &&
      c < 256 && d < 256) {
    return true;
  }
  std::snprintf(msg, cap, "ground_address must be a dotted quad such as 127.0.0.1");
  return false;
}

const fsw::CrossRule kRules[] = {
    {"routes_consistent", "route arrays have equal length; ids are telemetry and unique",
     fsw::typed_rule<TableParams, &routes_consistent>},
    {"ground_address_dotted_quad", "ground_address parses as IPv4",
     fsw::typed_rule<TableParams, &ground_address_dotted_quad>},
};

}  // namespace

const fsw::TableSchema kToTableSchema = {
    "to", "to.toml", "Telemetry output: ground address, routes and rate limits",
    kParams, std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kAnyCycle};

FSW_PARAM_READER(TableParams, TO_PARAMS)

bool read_params(const fsw::TableImage& t, ToParams& out) {
  if (!read_params(t, static_cast<TableParams&>(out))) return false;
  out.route_count = out.route_mids_count < out.route_max_rate_hz_count ? out.route_mids_count : out.route_max_rate_hz_count;
  for (std::size_t i = 0; i < out.route_count; ++i) {
    out.routes[i].mid = static_cast<fsw::MsgId>(out.route_mids[i]);
    out.routes[i].min_interval_us = interval_from_rate(out.route_max_rate_hz[i]);
  }
  return true;
}

std::uint32_t interval_from_rate(double rate_hz) {
  if (!(rate_hz > 0)) return 0;
  return static_cast<std::uint32_t>(1e6 / rate_hz);
}

}  // namespace to

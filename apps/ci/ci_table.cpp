#include "ci_table.hpp"

#include <cstdio>
#include <cstring>
#include <iterator>

namespace ci {

namespace {

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(CI_PARAMS)};

bool mode_known(const CiParams& p, char* msg, std::size_t cap) {
  if (std::strcmp(p.mode, "sim") == 0 || std::strcmp(p.mode, "bench") == 0 || std::strcmp(p.mode, "flight") == 0) {
    return true;
  }
  std::snprintf(msg, cap, "mode must be \"sim\", \"bench\" or \"flight\"");
  return false;
}

// The bench switches are refused in flight, whatever else the table says.
bool flight_rule(const CiParams& p, char* msg, std::size_t cap) {
  const bool flight = std::strcmp(p.mode, "flight") == 0;
  if (flight && p.allow_unauthenticated) {
    std::snprintf(msg, cap, "allow_unauthenticated is bench-only");
    return false;
  }
  if (flight && p.create_dev_key) {
    std::snprintf(msg, cap, "create_dev_key is sim/bench-only");
    return false;
  }
  return true;
}

bool bind_address_dotted_quad(const CiParams& p, char* msg, std::size_t cap) {
  unsigned a, b, c, d;
  char extra;
  if (std::sscanf(p.bind_address, "%u.%u.%u.%u%c", &a, &b, &c, &d, &extra) == 4 && a < 256 && b < 256 &&
      c < 256 && d < 256) {
    return true;
  }
  std::snprintf(msg, cap, "bind_address must be a dotted quad such as 127.0.0.1");
  return false;
}

const fsw::CrossRule kRules[] = {
    {"mode_known", "mode is sim, bench or flight", fsw::typed_rule<CiParams, &mode_known>},
    {"flight_rule", "flight: no unauthenticated commands, no dev key", fsw::typed_rule<CiParams, &flight_rule>},
    {"bind_address_dotted_quad", "bind_address parses as IPv4", fsw::typed_rule<CiParams, &bind_address_dotted_quad>},
};

}  // namespace

const fsw::TableSchema kCiTableSchema = {
    "ci", "ci.toml", "Command ingest: UDP port, limits, authentication",
    kParams, std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kAnyCycle};

FSW_PARAM_READER(CiParams, CI_PARAMS)

}  // namespace ci

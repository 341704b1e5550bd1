#include "ci_table.hpp"

#include <cstdio>
#include <cstring>
#include <iterator>

namespace ci {

namespace {

bool is_mode(const char* m) {
  return std::strcmp(m, "sim") == 0 || std::strcmp(m, "bench") == 0 || std::strcmp(m, "flight") == 0;
}

bool rule_mode(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (is_mode(t.get_string("mode"))) return true;
  std::snprintf(msg, cap, "mode must be \"sim\", \"bench\" or \"flight\"");
  return false;
}

// The bench switches are refused in flight, whatever else the table says.
bool rule_flight(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const bool flight = std::strcmp(t.get_string("mode"), "flight") == 0;
  if (flight && t.get_bool("allow_unauthenticated")) {
    std::snprintf(msg, cap, "allow_unauthenticated is bench-only");
    return false;
  }
  if (flight && t.get_bool("create_dev_key")) {
    std::snprintf(msg, cap, "create_dev_key is sim/bench-only");
    return false;
  }
  return true;
}

bool rule_address(const fsw::TableImage& t, char* msg, std::size_t cap) {
  unsigned a, b, c, d;
  char extra;
  if (std::sscanf(t.get_string("bind_address"), "%u.%u.%u.%u%c", &a, &b, &c, &d, &extra) == 4 &&
      a < 256 && b < 256 && c < 256 && d < 256) {
    return true;
  }
  std::snprintf(msg, cap, "bind_address must be a dotted quad such as 127.0.0.1");
  return false;
}

const fsw::ParamDesc kParams[] = {
    {"mode", fsw::ParamType::kString, "", 3, 6, true, "sim, bench or flight (flight refuses the bench switches)"},
    {"bind_address", fsw::ParamType::kString, "", 7, 15, false, "address the command socket binds", 0, "0.0.0.0"},
    {"port", fsw::ParamType::kInt, "", 0, 65535, false, "UDP command port (CI_LAB uses 1234; 0 = any free port, tests only)", 1234},
    {"max_packets_per_cycle", fsw::ParamType::kInt, "", 1, 4096, false,
     "datagrams read per 50 Hz cycle; bounds the cycle's time under a flood", 128},
    {"max_packet_bytes", fsw::ParamType::kInt, "bytes", 8, 1024, false, "largest datagram accepted", 1024},
    {"socket_rcvbuf_bytes", fsw::ParamType::kInt, "bytes", 65536, 16777216, false,
     "kernel receive buffer: absorbs bursts between cycles", 4194304},
    {"allow_unauthenticated", fsw::ParamType::kBool, "", 0, 1, false,
     "bench only: accept commands without an authentication trailer", 0},
    {"create_dev_key", fsw::ParamType::kBool, "", 0, 1, false,
     "sim/bench only: create a development key on first use if none exists", 0},
    {"key_file", fsw::ParamType::kString, "", 0, 63, false, "key file; empty = ~/.local/share/quadfsw/dev.key", 0, ""},
    {"counter_file", fsw::ParamType::kString, "", 0, 63, false,
     "last accepted counter; empty = ~/.local/share/quadfsw/ci_last_counter", 0, ""},
    {"counter_fsync", fsw::ParamType::kBool, "", 0, 1, false,
     "fsync the anti-replay counter on every accepted command (power-loss safe, ms on SD cards)", 0},
    {"hk_period_us", fsw::ParamType::kInt, "us", 100000, 10000000, false, "housekeeping period", 1000000},
};

const fsw::CrossRule kRules[] = {
    {"mode_known", "mode is sim, bench or flight", rule_mode},
    {"flight_rule", "flight: no unauthenticated commands, no dev key", rule_flight},
    {"bind_address_dotted_quad", "bind_address parses as IPv4", rule_address},
};

}  // namespace

const fsw::TableSchema kCiTableSchema = {
    "ci", "ci.toml", "Command ingest: UDP port, limits, authentication",
    kParams, std::size(kParams), kRules, std::size(kRules)};

namespace {
void copy_string(char* dst, std::size_t cap, const char* src) { std::snprintf(dst, cap, "%s", src); }
}  // namespace

CiParams read_params(const fsw::TableImage& t) {
  CiParams p;
  copy_string(p.mode, sizeof p.mode, t.get_string("mode"));
  copy_string(p.bind_address, sizeof p.bind_address, t.get_string("bind_address"));
  p.port = static_cast<std::uint16_t>(t.get_int("port", 1234));
  p.max_packets_per_cycle = static_cast<std::uint32_t>(t.get_int("max_packets_per_cycle", 128));
  p.max_packet_bytes = static_cast<std::uint32_t>(t.get_int("max_packet_bytes", 1024));
  p.socket_rcvbuf_bytes = static_cast<std::uint32_t>(t.get_int("socket_rcvbuf_bytes", 4194304));
  p.allow_unauthenticated = t.get_bool("allow_unauthenticated");
  p.create_dev_key = t.get_bool("create_dev_key");
  copy_string(p.key_file, sizeof p.key_file, t.get_string("key_file"));
  copy_string(p.counter_file, sizeof p.counter_file, t.get_string("counter_file"));
  p.counter_fsync = t.get_bool("counter_fsync");
  p.hk_period_us = static_cast<std::uint64_t>(t.get_int("hk_period_us", 1000000));
  return p;
}

const char* startup_only_change(const CiParams& a, const CiParams& n) {
  if (std::strcmp(a.mode, n.mode) != 0) return "mode";
  if (std::strcmp(a.bind_address, n.bind_address) != 0) return "bind_address";
  if (a.port != n.port) return "port";
  if (a.max_packet_bytes != n.max_packet_bytes) return "max_packet_bytes";
  if (a.allow_unauthenticated != n.allow_unauthenticated) return "allow_unauthenticated";
  if (a.create_dev_key != n.create_dev_key) return "create_dev_key";
  if (std::strcmp(a.key_file, n.key_file) != 0) return "key_file";
  if (std::strcmp(a.counter_file, n.counter_file) != 0) return "counter_file";
  if (a.counter_fsync != n.counter_fsync) return "counter_fsync";
  return nullptr;
}

}  // namespace ci

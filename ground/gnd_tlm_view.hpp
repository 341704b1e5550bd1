// How telemetry values are printed (gnd tlm, gnd replay --print) and shown (gnd serve), and
// gnd tlm's per-packet / per-field filters. Plain logic over decoded values; no sockets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <fsw/msg.hpp>

#include "gnd_codec.hpp"

namespace gnd {

// How a field is shown: integers exactly (never through a double), CRCs, masks and message
// ids in hex, floating point with 7 significant digits, text as is.
enum class ValueFormat : std::uint8_t { kInteger, kHex, kFloat, kText };

// The format of field `name` (a FieldDesc name) of type `type`.
ValueFormat value_format(const std::string& name, fsw::FieldType type);
// "0x8a3f12c4", "18446744073709551615", "-3", "0.1234567", or the text.
std::string format_value(const FieldValue& v);

// Case-insensitive glob with '*' (any run) and '?' (one character).
bool glob_match(const std::string& pattern, const std::string& text);

// gnd tlm --packet / --field: a packet is shown if it matches a packet pattern (or there
// are none) and, when there are field patterns, has a matching field; a field if "field" or
// "PACKET.field" matches a field pattern (or there are none). So `--field cmd_count` alone
// shows every packet's cmd_count and nothing else.
class TlmFilter {
 public:
  void add_packet_pattern(const std::string& p) { packets_.push_back(p); }
  void add_field_pattern(const std::string& p) { fields_.push_back(p); }
  bool packet_shown(const fsw::MessageDesc& d) const;
  bool field_shown(const char* packet, const std::string& field) const;

 private:
  std::vector<std::string> packets_;
  std::vector<std::string> fields_;
};

// One packet in the compact view: a header line "NAME (0xMID) xCOUNT t=T s" followed by
// "field=value" pairs wrapped at width_chars; arrays as name=[a,b,c]; bulk data omitted.
// full = one field per line with its unit (the previous long view).
std::string render_packet(const fsw::MessageDesc& d, const std::vector<FieldValue>& values, std::uint32_t count,
                          double time_s, const TlmFilter& filter, bool full, std::size_t width_chars);

}  // namespace gnd

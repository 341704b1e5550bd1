// Ground-side encoding and decoding, driven entirely by the flight software's
// fsw::MessageDictionary (the same FieldDesc lists the apps register): no second dictionary.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <fsw/msg.hpp>

namespace gnd {

// One decoded field value (arrays decode to one value per element).
struct FieldValue {
  std::string name;  // "position_m[2]" for array elements
  std::string unit;
  double value = 0;  // 64-bit integers above 2^53 are rounded here: use integer_text
  std::string text;  // kChar fields
  bool is_text = false;
  fsw::FieldType type = fsw::FieldType::kF64;
  bool is_integer = false;     // integer types: the exact value is in u64 / i64
  std::uint64_t u64 = 0;       // unsigned integers
  std::int64_t i64 = 0;        // signed integers
};

// Decodes every field of a telemetry (or command) packet. Fields past len are skipped.
std::vector<FieldValue> decode_fields(const fsw::MessageDesc& desc, const std::uint8_t* pkt, std::size_t len);
// Reads field `name` ("x" or "x[i]") as a number; false if absent or out of the packet.
bool read_field(const fsw::MessageDesc& desc, const std::uint8_t* pkt, std::size_t len,
                const std::string& name, double& out);

struct EncodeResult {
  bool ok = false;
  std::string error;               // operator text: what was wrong and what is allowed
  std::vector<std::uint8_t> packet;  // plain cFS command, checksum set
};

// Builds the command `desc` from "key=value" arguments, checking names, types and ranges.
EncodeResult encode_command(const fsw::MessageDesc& desc, const std::vector<std::string>& args);

// The dictionary names closest to `name` (edit distance), best first.
std::vector<std::string> closest_names(const fsw::MessageDictionary& dict, const std::string& name,
                                       fsw::MsgKind kind, std::size_t max_count);
std::size_t edit_distance(const std::string& a, const std::string& b);

// Telemetry dictionary lookup by mid (nullptr if unknown).
const fsw::MessageDesc* find_telemetry(const fsw::MessageDictionary& dict, fsw::MsgId mid);

std::string type_range_text(const fsw::FieldDesc& f);

}  // namespace gnd

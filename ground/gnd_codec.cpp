#include "gnd_codec.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>

namespace gnd {

namespace {

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

double read_scalar(fsw::FieldType t, const std::uint8_t* p) {
  using fsw::FieldType;
  switch (t) {
    case FieldType::kU8: return load<std::uint8_t>(p);
    case FieldType::kI8: return load<std::int8_t>(p);
    case FieldType::kChar: return load<std::uint8_t>(p);
    case FieldType::kU16: return load<std::uint16_t>(p);
    case FieldType::kI16: return load<std::int16_t>(p);
    case FieldType::kU32: return load<std::uint32_t>(p);
    case FieldType::kI32: return load<std::int32_t>(p);
    case FieldType::kU64: return static_cast<double>(load<std::uint64_t>(p));
    case FieldType::kI64: return static_cast<double>(load<std::int64_t>(p));
    case FieldType::kF32: return load<float>(p);
    case FieldType::kF64: return load<double>(p);
  }
  return 0;
}

// Integer fields exactly (a double holds only 53 bits). Non-integer types leave both 0.
void read_exact_integer(fsw::FieldType t, const std::uint8_t* p, std::uint64_t& u, std::int64_t& i) {
  using fsw::FieldType;
  u = 0;
  i = 0;
  switch (t) {
    case FieldType::kU8: u = load<std::uint8_t>(p); break;
    case FieldType::kU16: u = load<std::uint16_t>(p); break;
    case FieldType::kU32: u = load<std::uint32_t>(p); break;
    case FieldType::kU64: u = load<std::uint64_t>(p); break;
    case FieldType::kI8: i = load<std::int8_t>(p); break;
    case FieldType::kI16: i = load<std::int16_t>(p); break;
    case FieldType::kI32: i = load<std::int32_t>(p); break;
    case FieldType::kI64: i = load<std::int64_t>(p); break;
    default: break;
  }
}

template <typename T>
void store(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

void write_scalar(fsw::FieldType t, std::uint8_t* p, double v) {
  using fsw::FieldType;
  switch (t) {
    case FieldType::kU8: case FieldType::kChar: store(p, static_cast<std::uint8_t>(v)); break;
    case FieldType::kI8: store(p, static_cast<std::int8_t>(v)); break;
    case FieldType::kU16: store(p, static_cast<std::uint16_t>(v)); break;
    case FieldType::kI16: store(p, static_cast<std::int16_t>(v)); break;
    case FieldType::kU32: store(p, static_cast<std::uint32_t>(v)); break;
    case FieldType::kI32: store(p, static_cast<std::int32_t>(v)); break;
    case FieldType::kU64: store(p, static_cast<std::uint64_t>(v)); break;
    case FieldType::kI64: store(p, static_cast<std::int64_t>(v)); break;
    case FieldType::kF32: store(p, static_cast<float>(v)); break;
    case FieldType::kF64: store(p, v); break;
  }
}

bool is_integer(fsw::FieldType t) {
  return t != fsw::FieldType::kF32 && t != fsw::FieldType::kF64 && t != fsw::FieldType::kChar;
}

void type_limits(fsw::FieldType t, double& lo, double& hi) {
  using fsw::FieldType;
  switch (t) {
    case FieldType::kU8: lo = 0; hi = 255; break;
    case FieldType::kI8: lo = -128; hi = 127; break;
    case FieldType::kU16: lo = 0; hi = 65535; break;
    case FieldType::kI16: lo = -32768; hi = 32767; break;
    case FieldType::kU32: lo = 0; hi = 4294967295.0; break;
    case FieldType::kI32: lo = -2147483648.0; hi = 2147483647.0; break;
    case FieldType::kU64: lo = 0; hi = 18446744073709551615.0; break;
    case FieldType::kI64: lo = -9223372036854775808.0; hi = 9223372036854775807.0; break;
    case FieldType::kF32: lo = -3.4e38; hi = 3.4e38; break;
    default: lo = -std::numeric_limits<double>::max(); hi = std::numeric_limits<double>::max(); break;
  }
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

bool parse_number(const std::string& s, bool integer, double& out) {
  if (s.empty()) return false;
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  if (integer) {
    // Accept 0x.. hex for ids and masks.
    if (s[0] == '-') {
      const long long v = std::strtoll(begin, &end, 0);
      out = static_cast<double>(v);
    } else {
      const unsigned long long v = std::strtoull(begin, &end, 0);
      out = static_cast<double>(v);
    }
  } else {
    out = std::strtod(begin, &end);
  }
  return errno == 0 && end != nullptr && *end == '\0' && std::isfinite(out);
}

const fsw::FieldDesc* find_field(const fsw::MessageDesc& d, const std::string& name) {
  for (std::uint16_t i = 0; i < d.field_count; ++i) {
    if (name == d.fields[i].name) return &d.fields[i];
  }
  return nullptr;
}

std::string field_names(const fsw::MessageDesc& d) {
  std::string s;
  for (std::uint16_t i = 0; i < d.field_count; ++i) {
    if (!s.empty()) s += ", ";
    s += d.fields[i].name;
  }
  return s.empty() ? "(none)" : s;
}

std::string encode_field(const fsw::FieldDesc& f, const std::string& value, std::uint8_t* pkt,
                         std::size_t pkt_len) {
  const std::size_t elem = fsw::field_type_size(f.type);
  if (static_cast<std::size_t>(f.offset) + elem * f.count > pkt_len) return "field lies outside the packet";
  if (f.type == fsw::FieldType::kChar) {
    if (value.size() >= f.count) {
      return "text too long: at most " + std::to_string(f.count - 1) + " characters";
    }
    std::memset(pkt + f.offset, 0, f.count);
    std::memcpy(pkt + f.offset, value.data(), value.size());
    return "";
  }
  std::vector<std::string> parts;
  std::stringstream ss(value);
  std::string part;
  while (std::getline(ss, part, ',')) parts.push_back(part);
  if (parts.size() != f.count) {
    return "expects " + std::to_string(f.count) + (f.count == 1 ? " value" : " comma-separated values");
  }
  double lo, hi;
  type_limits(f.type, lo, hi);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    double v = 0;
    if (!parse_number(parts[i], is_integer(f.type), v)) {
      return "'" + parts[i] + "' is not " + (is_integer(f.type) ? "an integer" : "a number");
    }
    if (f.has_range && (v < f.min || v > f.max)) {
      return fmt(v) + " is out of range [" + fmt(f.min) + ", " + fmt(f.max) + "]" +
             (f.unit[0] ? std::string(" ") + f.unit : std::string());
    }
    if (v < lo || v > hi) return fmt(v) + " does not fit " + fsw::to_string(f.type);
    write_scalar(f.type, pkt + f.offset + i * elem, v);
  }
  return "";
}

}  // namespace

std::string type_range_text(const fsw::FieldDesc& f) {
  std::string s = fsw::to_string(f.type);
  if (f.count > 1) s += "[" + std::to_string(f.count) + "]";
  if (f.has_range) s += " in [" + fmt(f.min) + ", " + fmt(f.max) + "]";
  if (f.unit[0]) s += std::string(" ") + f.unit;
  return s;
}

std::vector<FieldValue> decode_fields(const fsw::MessageDesc& desc, const std::uint8_t* pkt, std::size_t len) {
  std::vector<FieldValue> out;
  for (std::uint16_t i = 0; i < desc.field_count; ++i) {
    const fsw::FieldDesc& f = desc.fields[i];
    const std::size_t elem = fsw::field_type_size(f.type);
    if (static_cast<std::size_t>(f.offset) + elem * f.count > len) continue;
    if (f.type == fsw::FieldType::kChar) {
      FieldValue v;
      v.name = f.name;
      v.is_text = true;
      const char* p = reinterpret_cast<const char*>(pkt + f.offset);
      v.text.assign(p, strnlen(p, f.count));
      out.push_back(v);
      continue;
    }
    if (f.count > 64) {  // bulk data (image bytes): shown as a size, not as values
      FieldValue v;
      v.name = f.name;
      v.is_text = true;
      v.text = "(" + std::to_string(f.count) + " x " + fsw::to_string(f.type) + ")";
      out.push_back(v);
      continue;
    }
    for (std::uint16_t k = 0; k < f.count; ++k) {
      FieldValue v;
      v.name = f.count == 1 ? std::string(f.name) : std::string(f.name) + "[" + std::to_string(k) + "]";
      v.unit = f.unit;
      const std::uint8_t* at = pkt + f.offset + k * elem;
      v.value = read_scalar(f.type, at);
      v.type = f.type;
      v.is_integer = is_integer(f.type);
      read_exact_integer(f.type, at, v.u64, v.i64);
      out.push_back(v);
    }
  }
  return out;
}

bool read_field(const fsw::MessageDesc& desc, const std::uint8_t* pkt, std::size_t len,
                const std::string& name, double& out) {
  std::string base = name;
  std::size_t index = 0;
  const std::size_t br = name.find('[');
  if (br != std::string::npos && name.back() == ']') {
    base = name.substr(0, br);
    index = static_cast<std::size_t>(std::strtoul(name.c_str() + br + 1, nullptr, 10));
  }
  const fsw::FieldDesc* f = find_field(desc, base);
  if (f == nullptr || f->type == fsw::FieldType::kChar || index >= f->count) return false;
  const std::size_t elem = fsw::field_type_size(f->type);
  const std::size_t at = f->offset + index * elem;
  if (at + elem > len) return false;
  out = read_scalar(f->type, pkt + at);
  return true;
}

EncodeResult encode_command(const fsw::MessageDesc& desc, const std::vector<std::string>& args) {
  EncodeResult r;
  if (desc.kind != fsw::MsgKind::kCommand || desc.size < fsw::kCmdHeaderSize) {
    r.error = std::string(desc.name) + " is not a command";
    return r;
  }
  r.packet.assign(desc.size, 0);
  fsw::init_packet(r.packet.data(), desc.mid, desc.size);
  fsw::set_function_code(r.packet.data(), desc.function_code);
  std::vector<bool> given(desc.field_count, false);
  for (const std::string& a : args) {
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0) {
      r.error = "argument '" + a + "' is not key=value (arguments of " + desc.name + ": " + field_names(desc) + ")";
      return r;
    }
    const std::string key = a.substr(0, eq);
    const fsw::FieldDesc* f = find_field(desc, key);
    if (f == nullptr) {
      r.error = std::string(desc.name) + " has no argument '" + key + "' (arguments: " + field_names(desc) + ")";
      return r;
    }
    const std::string err = encode_field(*f, a.substr(eq + 1), r.packet.data(), r.packet.size());
    if (!err.empty()) {
      r.error = std::string(desc.name) + " " + key + ": " + err;
      return r;
    }
    given[static_cast<std::size_t>(f - desc.fields)] = true;
  }
  for (std::uint16_t i = 0; i < desc.field_count; ++i) {
    if (!given[i]) {
      r.error = std::string(desc.name) + " needs " + desc.fields[i].name + " (" + type_range_text(desc.fields[i]) + ")";
      return r;
    }
  }
  fsw::set_checksum(r.packet.data(), r.packet.size());
  r.ok = true;
  return r;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::toupper(static_cast<unsigned char>(a[i - 1])) ==
                        std::toupper(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    prev.swap(cur);
  }
  return prev[b.size()];
}

std::vector<std::string> closest_names(const fsw::MessageDictionary& dict, const std::string& name,
                                       fsw::MsgKind kind, std::size_t max_count) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (std::size_t i = 0; i < dict.size(); ++i) {
    const fsw::MessageDesc& d = dict.at(i);
    if (d.kind != kind) continue;
    scored.emplace_back(edit_distance(name, d.name), d.name);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && out.size() < max_count; ++i) out.push_back(scored[i].second);
  return out;
}

const fsw::MessageDesc* find_telemetry(const fsw::MessageDictionary& dict, fsw::MsgId mid) {
  if (fsw::mid_is_cmd(mid)) return nullptr;
  return dict.find(mid, 0);
}

}  // namespace gnd

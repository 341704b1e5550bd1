#include "gnd_tlm_view.hpp"

#include <cctype>
#include <cinttypes>
#include <cstdio>
#include <cstring>

namespace gnd {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_signed_type(fsw::FieldType t) {
  return t == fsw::FieldType::kI8 || t == fsw::FieldType::kI16 || t == fsw::FieldType::kI32 ||
         t == fsw::FieldType::kI64;
}

// Hex digits for the type's width, so a CRC32 always prints as 8 digits.
int hex_digits(fsw::FieldType t) { return static_cast<int>(fsw::field_type_size(t)) * 2; }

// "position_m[2]" -> "position_m": arrays are grouped under their field name.
std::string base_name(const std::string& n) {
  const std::size_t br = n.find('[');
  return br == std::string::npos ? n : n.substr(0, br);
}

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

ValueFormat value_format(const std::string& name, fsw::FieldType type) {
  if (type == fsw::FieldType::kChar) return ValueFormat::kText;
  if (type == fsw::FieldType::kF32 || type == fsw::FieldType::kF64) return ValueFormat::kFloat;
  const std::string n = lower(base_name(name));
  // Checksums, bit masks and message ids read as hex everywhere else in the project.
  if (n.find("crc") != std::string::npos || ends_with(n, "mask") || ends_with(n, "_mid") || n == "mid") {
    return is_signed_type(type) ? ValueFormat::kInteger : ValueFormat::kHex;
  }
  return ValueFormat::kInteger;
}

std::string format_value(const FieldValue& v) {
  if (v.is_text) return v.text;
  char buf[48];
  if (!v.is_integer) {
    std::snprintf(buf, sizeof buf, "%.7g", v.value);
    return buf;
  }
  switch (value_format(v.name, v.type)) {
    case ValueFormat::kHex:
      std::snprintf(buf, sizeof buf, "0x%0*" PRIx64, hex_digits(v.type), v.u64);
      break;
    default:
      if (is_signed_type(v.type)) {
        std::snprintf(buf, sizeof buf, "%" PRId64, v.i64);
      } else {
        std::snprintf(buf, sizeof buf, "%" PRIu64, v.u64);
      }
      break;
  }
  return buf;
}

bool glob_match(const std::string& pattern, const std::string& text) {
  // Iterative matcher with one backtrack point for the last '*': linear in practice and
  // bounded by pattern x text steps.
  std::size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  auto same = [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) == std::tolower(static_cast<unsigned char>(b));
  };
  while (t < text.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || same(pattern[p], text[t]))) {
      ++p;
      ++t;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool TlmFilter::packet_shown(const fsw::MessageDesc& d) const {
  bool packet_ok = packets_.empty();
  for (std::size_t i = 0; i < packets_.size() && !packet_ok; ++i) packet_ok = glob_match(packets_[i], d.name);
  if (!packet_ok) return false;
  if (fields_.empty()) return true;
  // With field patterns, only packets that have a matching field are shown.
  for (std::uint16_t i = 0; i < d.field_count; ++i) {
    if (field_shown(d.name, d.fields[i].name)) return true;
  }
  return false;
}

bool TlmFilter::field_shown(const char* packet, const std::string& field) const {
  if (fields_.empty()) return true;
  const std::string base = base_name(field);
  const std::string full = std::string(packet) + "." + base;
  // "common.cmd_count" also answers to "cmd_count" (the part after its last dot).
  const std::size_t dot = base.rfind('.');
  const std::string leaf = dot == std::string::npos ? base : base.substr(dot + 1);
  for (const std::string& p : fields_) {
    if (glob_match(p, base) || glob_match(p, full) || glob_match(p, leaf)) return true;
  }
  return false;
}

std::string render_packet(const fsw::MessageDesc& d, const std::vector<FieldValue>& values, std::uint32_t count,
                          double time_s, const TlmFilter& filter, bool full, std::size_t width_chars) {
  char head[160];
  std::snprintf(head, sizeof head, "%s (0x%04X) x%u  t=%.3f s\n", d.name, d.mid, count, time_s);
  std::string out = head;
  if (full) {
    for (const FieldValue& v : values) {
      if (!filter.field_shown(d.name, v.name)) continue;
      char line[256];
      std::snprintf(line, sizeof line, "    %-28s %s %s\n", v.name.c_str(), format_value(v).c_str(),
                    v.is_text ? "" : v.unit.c_str());
      out += line;
    }
    return out;
  }
  // Compact: group array elements, wrap "name=value" items at the width.
  std::vector<std::string> items;
  for (std::size_t i = 0; i < values.size();) {
    const std::string base = base_name(values[i].name);
    if (!filter.field_shown(d.name, base)) {
      ++i;
      continue;
    }
    if (values[i].is_text && values[i].text.size() > 1 && values[i].text[0] == '(') {  // bulk data
      ++i;
      continue;
    }
    std::string item = base + "=";
    if (values[i].name.size() != base.size()) {  // an array: collect its elements
      std::vector<std::string> elems;
      std::size_t k = i;
      for (; k < values.size() && base_name(values[k].name) == base; ++k) elems.push_back(format_value(values[k]));
      // A trailing run of one value (unused slots) prints once with its count: "0 x14".
      std::size_t run = 1;
      while (run < elems.size() && elems[elems.size() - 1 - run] == elems.back()) ++run;
      const std::size_t shown = run >= 4 ? elems.size() - run : elems.size();
      item += "[";
      for (std::size_t e = 0; e < shown; ++e) item += (e == 0 ? "" : ",") + elems[e];
      if (shown < elems.size()) item += (shown == 0 ? "" : ",") + elems.back() + " x" + std::to_string(run);
      item += "]";
      i = k;
    } else {
      item += values[i].is_text ? "\"" + values[i].text + "\"" : format_value(values[i]);
      ++i;
    }
    items.push_back(item);
  }
  std::string line = "   ";
  for (const std::string& item : items) {
    if (line.size() > 3 && line.size() + 1 + item.size() > width_chars) {
      out += line + "\n";
      line = "   ";
    }
    line += " " + item;
  }
  if (line.size() > 3) out += line + "\n";
  return out;
}

}  // namespace gnd

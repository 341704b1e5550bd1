// page_dictionary_json and the description parsers (gnd_console.hpp).
#include <cctype>
#include <cstdio>
#include <cstring>
#include <regex>
#include <vector>

#include "gnd_codec.hpp"
#include "gnd_console.hpp"
#include "gnd_tlm_view.hpp"

namespace gnd {

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && (std::isspace(static_cast<unsigned char>(s[b - 1])) || s[b - 1] == ')')) --b;
  return s.substr(a, b - a);
}

// Splits the description at commas and reads "<prefix><number> <label>" at the end of
// each part's start, e.g. "mode (0 idle" -> 0 idle, "1 takeoff" -> 1 takeoff.
std::map<int, std::string> labelled(const std::string& description, const std::regex& item) {
  std::map<int, std::string> out;
  std::size_t start = 0;
  while (start <= description.size()) {
    std::size_t comma = description.find(',', start);
    if (comma == std::string::npos) comma = description.size();
    const std::string part = description.substr(start, comma - start);
    std::smatch m;
    if (std::regex_search(part, m, item)) {
      const std::string label = trim(m[2].str());
      if (!label.empty()) out[std::stoi(m[1].str())] = label;
    }
    start = comma + 1;
  }
  if (out.size() < 2) out.clear();
  return out;
}

std::string labels_json(const std::map<int, std::string>& m) {
  std::string o = "{";
  bool first = true;
  for (const auto& kv : m) {
    o += std::string(first ? "" : ",") + "\"" + std::to_string(kv.first) + "\":" + json_string(kv.second);
    first = false;
  }
  return o + "}";
}

const char* format_name(ValueFormat f) {
  switch (f) {
    case ValueFormat::kHex: return "hex";
    case ValueFormat::kFloat: return "float";
    case ValueFormat::kText: return "text";
    default: return "int";
  }
}

const fsw::FieldDesc* field_of(const fsw::MessageDesc& d, const std::string& column) {
  const std::string base = column.substr(0, column.find('['));
  for (std::uint16_t i = 0; i < d.field_count; ++i) {
    if (base == d.fields[i].name) return &d.fields[i];
  }
  return nullptr;
}

std::string packet_json(const fsw::MessageDesc& d) {
  // The columns are exactly what decode_fields yields (the order of every telemetry
  // message's "v" array): decode an all-zero packet of the right size.
  std::vector<std::uint8_t> zero(d.size, 0);
  std::string o = "{\"name\":" + json_string(d.name) + ",\"mid\":" + std::to_string(d.mid) +
                  ",\"desc\":" + json_string(d.description) + ",\"cols\":[";
  bool first = true;
  for (const FieldValue& v : decode_fields(d, zero.data(), zero.size())) {
    const fsw::FieldDesc* f = field_of(d, v.name);
    if (f == nullptr) continue;
    const bool bulk = v.is_text && f->type != fsw::FieldType::kChar;
    o += std::string(first ? "" : ",") + "{\"n\":" + json_string(v.name) + ",\"u\":" + json_string(f->unit) +
         ",\"f\":\"" + (bulk ? "bulk" : format_name(value_format(v.name, f->type))) + "\",\"d\":" +
         json_string(f->description);
    if (f->has_range) o += ",\"min\":" + num(f->min) + ",\"max\":" + num(f->max);
    const auto e = description_enum(f->description);
    if (!e.empty()) o += ",\"enum\":" + labels_json(e);
    const auto b = description_bits(f->description);
    if (!b.empty()) o += ",\"bits\":" + labels_json(b);
    o += "}";
    first = false;
  }
  return o + "]}";
}

// Integer arguments (the page checks them as such): the types gnd tlm prints as integers.
bool is_integer_type(const fsw::FieldDesc& f) {
  const ValueFormat v = value_format(f.name, f.type);
  return v == ValueFormat::kInteger || v == ValueFormat::kHex;
}

std::string command_json(const fsw::MessageDesc& d) {
  std::string o = "{\"name\":" + json_string(d.name) + ",\"mid\":" + std::to_string(d.mid) +
                  ",\"fc\":" + std::to_string(d.function_code) + ",\"desc\":" + json_string(d.description) +
                  ",\"args\":[";
  for (std::uint16_t i = 0; i < d.field_count; ++i) {
    const fsw::FieldDesc& f = d.fields[i];
    o += std::string(i ? "," : "") + "{\"n\":" + json_string(f.name) + ",\"type\":" +
         json_string(fsw::to_string(f.type)) + ",\"count\":" + std::to_string(f.count) +
         ",\"u\":" + json_string(f.unit) + ",\"d\":" + json_string(f.description) +
         ",\"int\":" + (is_integer_type(f) ? "true" : "false") + ",\"text\":" +
         (f.type == fsw::FieldType::kChar ? "true" : "false") + ",\"range\":" + json_string(type_range_text(f));
    if (f.has_range) o += ",\"min\":" + num(f.min) + ",\"max\":" + num(f.max);
    o += "}";
  }
  return o + "]}";
}

bool ends_with(const char* s, const char* suffix) {
  const std::size_t a = std::strlen(s), b = std::strlen(suffix);
  return a >= b && std::strcmp(s + a - b, suffix) == 0;
}

}  // namespace

std::map<int, std::string> description_enum(const std::string& description) {
  static const std::regex item(R"((?:^|[\s(:])(\d+)\s+([A-Za-z][^,()]*))");
  return labelled(description, item);
}

std::map<int, std::string> description_bits(const std::string& description) {
  static const std::regex item(R"(bit\s*(\d+)\s+([A-Za-z][^,()]*))");
  return labelled(description, item);
}

std::string page_dictionary_json(const fsw::MessageDictionary& dict) {
  std::string packets, commands, abort_cmd, hold_cmd;
  for (std::size_t i = 0; i < dict.size(); ++i) {
    const fsw::MessageDesc& d = dict.at(i);
    if (d.kind == fsw::MsgKind::kTelemetry) {
      packets += (packets.empty() ? "" : ",") + packet_json(d);
    } else {
      commands += (commands.empty() ? "" : ",") + command_json(d);
      // The one-click safety commands: the first command named *.ABORT and *.HOLD.
      if (abort_cmd.empty() && ends_with(d.name, ".ABORT")) abort_cmd = d.name;
      if (hold_cmd.empty() && ends_with(d.name, ".HOLD")) hold_cmd = d.name;
    }
  }
  return "{\"packets\":[" + packets + "],\"commands\":[" + commands + "],\"abort\":" + json_string(abort_cmd) +
         ",\"hold\":" + json_string(hold_cmd) + "}";
}

}  // namespace gnd

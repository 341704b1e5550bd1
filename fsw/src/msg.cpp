#include "fsw/msg.hpp"

#include <cstdio>
#include <cstring>

#include "fsw/byte_order.hpp"

namespace fsw {
namespace {

const std::uint8_t* bytes(const void* p) { return static_cast<const std::uint8_t*>(p); }
std::uint8_t* bytes(void* p) { return static_cast<std::uint8_t*>(p); }

constexpr std::uint16_t kSecHdrFlag = 0x0800;
constexpr std::uint16_t kTypeCmd = 0x1000;
constexpr std::uint16_t kSeqFlagsUnsegmented = 0xC000;

}  // namespace

MsgId get_msg_id(const void* packet) {
  // Version bits (top 3) are not part of the id.
  return static_cast<MsgId>(load_be16(bytes(packet)) & 0x1FFF);
}

std::size_t get_total_length(const void* packet) {
  return static_cast<std::size_t>(load_be16(bytes(packet) + 4)) + 7;
}

std::uint16_t get_sequence(const void* packet) { return load_be16(bytes(packet) + 2) & 0x3FFF; }

void set_sequence(void* packet, std::uint16_t count) {
  store_be16(bytes(packet) + 2, static_cast<std::uint16_t>(kSeqFlagsUnsegmented | (count & 0x3FFF)));
}

bool set_total_length(void* packet, std::size_t total_len) {
  if (total_len < 7 || total_len > 65535u + 7u) return false;
  store_be16(bytes(packet) + 4, static_cast<std::uint16_t>(total_len - 7));
  return true;
}

bool init_packet(void* packet, MsgId mid, std::size_t total_len) {
  const bool cmd = mid_is_cmd(mid);
  const std::size_t need = cmd ? kCmdHeaderSize : kTlmHeaderSize;
  if (packet == nullptr || total_len < need) return false;
  std::memset(packet, 0, total_len);
  // Every packet we define has a secondary header; the flag is part of the cFS v1 msg id.
  const std::uint16_t sid = static_cast<std::uint16_t>((mid & (kTypeCmd | kApidMask)) | kSecHdrFlag);
  store_be16(bytes(packet), sid);
  set_sequence(packet, 0);
  return set_total_length(packet, total_len);
}

std::uint8_t get_function_code(const void* packet) { return bytes(packet)[6] & 0x7F; }
void set_function_code(void* packet, std::uint8_t fc) { bytes(packet)[6] = fc & 0x7F; }

void set_checksum(void* packet, std::size_t total_len) {
  std::uint8_t* p = bytes(packet);
  p[7] = 0;
  std::uint8_t x = 0xFF;
  for (std::size_t i = 0; i < total_len; ++i) x ^= p[i];
  p[7] = x;
}

bool checksum_valid(const void* packet, std::size_t total_len) {
  const std::uint8_t* p = bytes(packet);
  std::uint8_t x = 0xFF;
  for (std::size_t i = 0; i < total_len; ++i) x ^= p[i];
  return x == 0;
}

void set_timestamp_us(void* packet, std::uint64_t time_us) {
  std::uint8_t* p = bytes(packet) + 6;
  std::uint32_t sec = static_cast<std::uint32_t>(time_us / 1000000u);
  const std::uint64_t rem_us = time_us % 1000000u;
  // Round to the nearest subsecond tick; a round-up to 65536 carries into the seconds.
  std::uint64_t sub64 = ((rem_us << 16) + 500000u) / 1000000u;
  if (sub64 >= 65536u) {
    sub64 -= 65536u;
    ++sec;
  }
  const std::uint16_t sub = static_cast<std::uint16_t>(sub64);
  store_be32(p, sec);
  store_be16(p + 4, sub);
}

std::uint64_t get_timestamp_us(const void* packet) {
  const std::uint8_t* p = bytes(packet) + 6;
  const std::uint32_t sec = load_be32(p);
  const std::uint64_t sub = load_be16(p + 4);
  // Round to nearest so set/get round-trips within half a subsecond tick.
  return static_cast<std::uint64_t>(sec) * 1000000u + ((sub * 1000000u + 32768u) >> 16);
}

const char* to_string(FieldType t) {
  switch (t) {
    case FieldType::kU8: return "uint8";
    case FieldType::kI8: return "int8";
    case FieldType::kU16: return "uint16";
    case FieldType::kI16: return "int16";
    case FieldType::kU32: return "uint32";
    case FieldType::kI32: return "int32";
    case FieldType::kU64: return "uint64";
    case FieldType::kI64: return "int64";
    case FieldType::kF32: return "float32";
    case FieldType::kF64: return "float64";
    case FieldType::kChar: return "char";
  }
  return "?";
}

DictStatus MessageDictionary::add(const MessageDesc& d) {
  const DictStatus st = add_checked(d);
  if (st != DictStatus::kOk) {
    ++rejected_;
    last_rejected_name_ = d.name != nullptr ? d.name : "";
    last_rejected_status_ = st;
  }
  return st;
}

const char* MessageDictionary::store_name(const char* text) {
  if (text == nullptr) return nullptr;
  const std::size_t n = std::strlen(text) + 1;
  if (n > kNameStoreBytes - name_store_used_) return nullptr;
  char* out = name_store_ + name_store_used_;
  std::memcpy(out, text, n);
  name_store_used_ += n;
  return out;
}

const char* to_string(DictStatus s) {
  switch (s) {
    case DictStatus::kOk: return "ok";
    case DictStatus::kFull: return "dictionary full";
    case DictStatus::kDuplicate: return "duplicate name or message id";
    case DictStatus::kBadDesc: return "bad description";
  }
  return "?";
}

DictStatus add_message(MessageDictionary& dict, const char* name, MsgId mid, MsgKind kind,
                       std::uint8_t function_code, std::size_t size, const char* description,
                       const FieldDesc* fields, std::size_t field_count) {
  MessageDesc m;
  m.name = name;
  m.mid = mid;
  m.kind = kind;
  m.function_code = function_code;
  m.size = static_cast<std::uint16_t>(size);
  m.description = description;
  m.fields = fields;
  m.field_count = static_cast<std::uint16_t>(field_count);
  return dict.add(m);
}

DictStatus MessageDictionary::add_checked(const MessageDesc& d) {
  if (d.name == nullptr || d.name[0] == '\0' || (d.field_count > 0 && d.fields == nullptr)) return DictStatus::kBadDesc;
  const bool cmd = d.kind == MsgKind::kCommand;
  if (cmd != mid_is_cmd(d.mid)) return DictStatus::kBadDesc;
  const std::size_t hdr = cmd ? kCmdHeaderSize : kTlmHeaderSize;
  if (d.size < hdr || d.size > kMaxPacketSize) return DictStatus::kBadDesc;
  for (std::uint16_t i = 0; i < d.field_count; ++i) {
    const FieldDesc& f = d.fields[i];
    const std::size_t end = f.offset + field_type_size(f.type) * f.count;
    if (f.offset < hdr || end > d.size || f.count == 0) return DictStatus::kBadDesc;
  }
  // A declared packet (fsw::add_tlm / add_cmd) also carries its struct's members: the fields
  // must describe exactly those.
  if (d.members != nullptr &&
      layout_error(d.fields, d.field_count, d.members, d.member_count, d.size) != nullptr) {
    return DictStatus::kBadDesc;
  }
  for (std::size_t i = 0; i < count_; ++i) {
    const MessageDesc& e = entries_[i];
    if (std::strcmp(e.name, d.name) == 0) {
      // Re-registering the identical description (two instances of an app) is harmless.
      if (e.mid == d.mid && e.function_code == d.function_code && e.size == d.size) return DictStatus::kOk;
      return DictStatus::kDuplicate;
    }
    if (e.mid == d.mid && (!cmd || e.function_code == d.function_code)) return DictStatus::kDuplicate;
  }
  if (count_ >= kCapacity) return DictStatus::kFull;
  entries_[count_++] = d;
  return DictStatus::kOk;
}

const MessageDesc* MessageDictionary::find(MsgId mid, std::uint8_t fc) const {
  for (std::size_t i = 0; i < count_; ++i) {
    const MessageDesc& e = entries_[i];
    if (e.mid != mid) continue;
    if (e.kind == MsgKind::kTelemetry || e.function_code == fc) return &e;
  }
  return nullptr;
}

const MessageDesc* MessageDictionary::find_by_name(const char* name) const {
  if (name == nullptr) return nullptr;
  for (std::size_t i = 0; i < count_; ++i) {
    if (std::strcmp(entries_[i].name, name) == 0) return &entries_[i];
  }
  return nullptr;
}

namespace {

void json_str(std::FILE* f, const char* s) {
  std::fputc('"', f);
  for (const char* p = s ? s : ""; *p; ++p) {
    const unsigned char c = static_cast<unsigned char>(*p);
    if (c == '"' || c == '\\') {
      std::fputc('\\', f);
      std::fputc(c, f);
    } else if (c < 0x20) {
      std::fprintf(f, "\\u%04x", c);
    } else {
      std::fputc(c, f);
    }
  }
  std::fputc('"', f);
}

// Sorted view (by mid, then fc) so generated files are stable whatever the start-up order.
std::size_t sorted_order(const MessageDictionary& d, std::size_t* idx, std::size_t cap) {
  const std::size_t n = d.size() < cap ? d.size() : cap;
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  for (std::size_t i = 1; i < n; ++i) {
    std::size_t j = i;
    while (j > 0) {
      const MessageDesc& a = d.at(idx[j - 1]);
      const MessageDesc& b = d.at(idx[j]);
      const bool swap = a.mid > b.mid || (a.mid == b.mid && a.function_code > b.function_code);
      if (!swap) break;
      const std::size_t t = idx[j];
      idx[j] = idx[j - 1];
      idx[j - 1] = t;
      --j;
    }
  }
  return n;
}

}  // namespace

bool write_dictionary_json(const MessageDictionary& dict, const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  static std::size_t idx[MessageDictionary::kCapacity];
  const std::size_t n = sorted_order(dict, idx, MessageDictionary::kCapacity);
  std::fprintf(f, "{\n  \"format\": \"quadfsw-dictionary-1\",\n  \"byte_order\": \"header big-endian, payload little-endian\",\n");
  std::fprintf(f, "  \"cmd_header_bytes\": %zu,\n  \"tlm_header_bytes\": %zu,\n  \"messages\": [\n", kCmdHeaderSize, kTlmHeaderSize);
  for (std::size_t k = 0; k < n; ++k) {
    const MessageDesc& m = dict.at(idx[k]);
    std::fprintf(f, "    {\"name\": ");
    json_str(f, m.name);
    std::fprintf(f, ", \"mid\": %u, \"mid_hex\": \"0x%04X\", \"kind\": \"%s\", \"function_code\": %u, \"size\": %u, \"description\": ",
                 m.mid, m.mid, m.kind == MsgKind::kCommand ? "command" : "telemetry", m.function_code, m.size);
    json_str(f, m.description);
    std::fprintf(f, ",\n     \"fields\": [");
    for (std::uint16_t i = 0; i < m.field_count; ++i) {
      const FieldDesc& fd = m.fields[i];
      std::fprintf(f, "%s\n       {\"name\": ", i ? "," : "");
      json_str(f, fd.name);
      std::fprintf(f, ", \"type\": \"%s\", \"offset\": %u, \"count\": %u, \"unit\": ", to_string(fd.type), fd.offset, fd.count);
      json_str(f, fd.unit);
      std::fprintf(f, ", \"description\": ");
      json_str(f, fd.description);
      if (fd.has_range) std::fprintf(f, ", \"min\": %.17g, \"max\": %.17g", fd.min, fd.max);
      std::fprintf(f, "}");
    }
    std::fprintf(f, "]}%s\n", k + 1 < n ? "," : "");
  }
  std::fprintf(f, "  ]\n}\n");
  return std::fclose(f) == 0;
}

bool write_dictionary_markdown(const MessageDictionary& dict, const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  static std::size_t idx[MessageDictionary::kCapacity];
  const std::size_t n = sorted_order(dict, idx, MessageDictionary::kCapacity);
  std::fprintf(f,
               "# Interface control document: bus messages\n\n"
               "Generated by `build/bin/fsw_dict --icd docs/icd.md` from the message dictionary that every\n"
               "app fills at start-up (do not edit by hand; re-run after adding messages).\n\n"
               "All packets are CCSDS space packets. Primary header (6 bytes, big-endian): stream id\n"
               "(version 0, type bit 0x1000 for commands, secondary-header flag 0x0800, 11-bit APID),\n"
               "sequence (flags 0b11 + 14-bit count), data length = total length - 7.\n"
               "Commands: byte 6 = function code, byte 7 = checksum (0xFF XOR every byte of the packet;\n"
               "a valid packet XORs to 0); payload from byte 8. Telemetry: bytes 6-9 seconds, 10-11\n"
               "subseconds (1/65536 s) of mission time, big-endian; bytes 12-15 padding; payload from\n"
               "byte 16. Payload fields are little-endian. Message id = stream id & 0x1FFF (cFS v1).\n\n");
  std::fprintf(f, "## Summary\n\n| mid | fc | name | kind | bytes | description |\n| --- | --- | --- | --- | --- | --- |\n");
  for (std::size_t k = 0; k < n; ++k) {
    const MessageDesc& m = dict.at(idx[k]);
    const bool cmd = m.kind == MsgKind::kCommand;
    if (cmd) {
      std::fprintf(f, "| 0x%04X | %u | %s | command | %u | %s |\n", m.mid, m.function_code, m.name, m.size, m.description);
    } else {
      std::fprintf(f, "| 0x%04X | - | %s | telemetry | %u | %s |\n", m.mid, m.name, m.size, m.description);
    }
  }
  std::fprintf(f, "\n## Layouts\n");
  for (std::size_t k = 0; k < n; ++k) {
    const MessageDesc& m = dict.at(idx[k]);
    const bool cmd = m.kind == MsgKind::kCommand;
    std::fprintf(f, "\n### %s (0x%04X", m.name, m.mid);
    if (cmd) std::fprintf(f, ", fc %u", m.function_code);
    std::fprintf(f, ")\n\n%s. %u bytes total.\n\n", m.description, m.size);
    if (m.field_count == 0) {
      std::fprintf(f, "No payload fields.\n");
      continue;
    }
    std::fprintf(f, "| offset | field | type | count | unit | range | description |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    for (std::uint16_t i = 0; i < m.field_count; ++i) {
      const FieldDesc& fd = m.fields[i];
      char range[64] = "-";
      if (fd.has_range) std::snprintf(range, sizeof range, "%g .. %g", fd.min, fd.max);
      std::fprintf(f, "| %u | %s | %s | %u | %s | %s | %s |\n", fd.offset, fd.name, to_string(fd.type), fd.count,
                   (fd.unit && fd.unit[0]) ? fd.unit : "-", range, fd.description);
    }
  }
  return std::fclose(f) == 0;
}

}  // namespace fsw

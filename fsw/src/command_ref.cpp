#include "fsw/command_ref.hpp"

#include <cstdio>

namespace fsw {

bool command_ref_of(const void* packet, std::size_t len, CommandRef& out) {
  if (packet == nullptr || len < kCmdHeaderSize) return false;
  out.mid = get_msg_id(packet);
  out.function_code = get_function_code(packet);
  out.sequence = get_sequence(packet);
  return true;
}

std::size_t format_command_ref(const CommandRef& ref, char* out, std::size_t cap) {
  if (out == nullptr || cap == 0) return 0;
  const int n = std::snprintf(out, cap, "[0x%04X fc %u seq %u] ", static_cast<unsigned>(ref.mid),
                              static_cast<unsigned>(ref.function_code), static_cast<unsigned>(ref.sequence));
  if (n <= 0 || static_cast<std::size_t>(n) >= cap) {
    out[0] = '\0';
    return 0;
  }
  return static_cast<std::size_t>(n);
}

namespace {
// Reads an unsigned number of at most max_digits digits in base 10 or 16; p advances.
bool read_number(const char*& p, unsigned base, int max_digits, unsigned long& v) {
  v = 0;
  int digits = 0;
  for (; digits < max_digits; ++digits, ++p) {
    const char c = *p;
    unsigned d = 0;
    if (c >= '0' && c <= '9') {
      d = static_cast<unsigned>(c - '0');
    } else if (base == 16 && c >= 'A' && c <= 'F') {
      d = static_cast<unsigned>(c - 'A' + 10);
    } else if (base == 16 && c >= 'a' && c <= 'f') {
      d = static_cast<unsigned>(c - 'a' + 10);
    } else {
      break;
    }
    v = v * base + d;
  }
  return digits > 0;
}

bool expect(const char*& p, const char* lit) {
  for (; *lit != '\0'; ++lit, ++p) {
    if (*p != *lit) return false;
  }
  return true;
}
}  // namespace

bool parse_command_ref(const char* text, CommandRef& out) {
  if (text == nullptr) return false;
  const char* p = text;
  unsigned long mid = 0, fc = 0, seq = 0;
  if (!expect(p, "[0x") || !read_number(p, 16, 4, mid) || !expect(p, " fc ") || !read_number(p, 10, 3, fc) ||
      fc > 255 || !expect(p, " seq ") || !read_number(p, 10, 5, seq) || seq > 0x3FFF || !expect(p, "]")) {
    return false;
  }
  out.mid = static_cast<MsgId>(mid);
  out.function_code = static_cast<std::uint8_t>(fc);
  out.sequence = static_cast<std::uint16_t>(seq);
  return true;
}

}  // namespace fsw

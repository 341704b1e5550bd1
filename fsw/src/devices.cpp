// Helpers of the device interfaces that need no driver (fsw/devices.hpp).
#include "fsw/devices.hpp"

namespace fsw::dev {

bool parse_ipv4(const char* text, std::uint16_t port, DatagramAddress& out) {
  if (text == nullptr) return false;
  std::uint32_t addr = 0;
  const char* p = text;
  for (int part = 0; part < 4; ++part) {
    if (part > 0) {
      if (*p != '.') return false;
      ++p;
    }
    // One to three decimal digits, value 0..255. Bounded: at most 3 digits per part.
    std::uint32_t v = 0;
    int digits = 0;
    while (digits < 3 && *p >= '0' && *p <= '9') {
      v = v * 10u + static_cast<std::uint32_t>(*p - '0');
      ++p;
      ++digits;
    }
    const bool leading_zero = digits > 1 && p[-digits] == '0';
    if (digits == 0 || leading_zero || v > 255u || (*p >= '0' && *p <= '9')) return false;
    addr = (addr << 8) | v;
  }
  if (*p != '\0') return false;
  out.ipv4 = addr;
  out.port = port;
  return true;
}

}  // namespace fsw::dev

#include "plat/can_signal.hpp"

#include <cmath>

namespace plat::can {

namespace {
std::uint64_t mask_bits(std::uint8_t n) { return n >= 64 ? ~0ull : ((1ull << n) - 1ull); }
}  // namespace

void put_raw(std::uint8_t* data, const Signal& s, std::uint64_t raw) {
  raw &= mask_bits(s.length_bits);
  for (std::uint8_t i = 0; i < s.length_bits; ++i) {
    const unsigned bit = static_cast<unsigned>(s.start_bit) + i;
    const std::uint8_t m = static_cast<std::uint8_t>(1u << (bit % 8u));
    if ((raw >> i) & 1ull) {
      data[bit / 8u] = static_cast<std::uint8_t>(data[bit / 8u] | m);
    } else {
      data[bit / 8u] = static_cast<std::uint8_t>(data[bit / 8u] & ~m);
    }
  }
}

std::uint64_t get_raw(const std::uint8_t* data, const Signal& s) {
  std::uint64_t raw = 0;
  for (std::uint8_t i = 0; i < s.length_bits; ++i) {
    const unsigned bit = static_cast<unsigned>(s.start_bit) + i;
    if ((data[bit / 8u] >> (bit % 8u)) & 1u) raw |= (1ull << i);
  }
  return raw;
}

bool encode(std::uint8_t* data, const Signal& s, double physical) {
  bool clamped = false;
  if (std::isnan(physical)) {
    physical = s.offset;
    clamped = true;
  }
  if (physical < s.min) {
    physical = s.min;
    clamped = true;
  }
  if (physical > s.max) {
    physical = s.max;
    clamped = true;
  }
  const double raw_d = std::round((physical - s.offset) / s.scale);
  const std::int64_t raw = static_cast<std::int64_t>(raw_d);
  put_raw(data, s, static_cast<std::uint64_t>(raw));
  return clamped;
}

double decode(const std::uint8_t* data, const Signal& s) {
  const std::uint64_t raw = get_raw(data, s);
  double v = 0.0;
  if (s.is_signed && s.length_bits < 64 && ((raw >> (s.length_bits - 1)) & 1ull)) {
    // Sign-extend: the top bit of the field is the sign.
    const std::int64_t sx = static_cast<std::int64_t>(raw | ~mask_bits(s.length_bits));
    v = static_cast<double>(sx);
  } else {
    v = static_cast<double>(raw);
  }
  return v * s.scale + s.offset;
}

}  // namespace plat::can

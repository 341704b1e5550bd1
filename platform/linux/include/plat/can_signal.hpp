// CAN signal packing as a DBC file describes it: Intel (little-endian) byte order, start bit
// counted from bit 0 of byte 0, raw integer = round((physical - offset) / scale), clamped to
// the signal's [min, max]. Only Intel order is supported because quadfsw.dbc uses only it.
#pragma once

#include <cstdint>

namespace plat::can {

struct Signal {
  const char* name;
  std::uint8_t start_bit;
  std::uint8_t length_bits;
  bool is_signed;
  double scale;
  double offset;
  double min;
  double max;
};

struct Message {
  const char* name;
  std::uint32_t id;
  std::uint8_t dlc;
  const Signal* signals;
  std::uint8_t signal_count;
};

// Writes the raw bits of a signal into data (length >= dlc). Other bits are untouched.
void put_raw(std::uint8_t* data, const Signal& s, std::uint64_t raw);
std::uint64_t get_raw(const std::uint8_t* data, const Signal& s);

// Physical <-> wire. encode clamps to [min, max] and returns true if clamping was needed, so a
// caller can count saturated commands. NaN encodes as the offset (zero) and reports clamped.
bool encode(std::uint8_t* data, const Signal& s, double physical);
double decode(const std::uint8_t* data, const Signal& s);

}  // namespace plat::can

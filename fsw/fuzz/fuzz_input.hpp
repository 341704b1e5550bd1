// Shared helper of the libFuzzer harnesses: split one input into a bounded number of
// length-prefixed pieces (a length of length_bytes bytes, little-endian: 1 by default, 2 for
// datagrams longer than 255 bytes; then that many bytes), so a harness can feed a sequence of
// datagrams or frames from one input. Bounded: at most max_pieces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fuzz_support {

inline std::vector<std::vector<std::uint8_t>> split_pieces(const std::uint8_t* data, std::size_t size,
                                                           std::size_t max_pieces, std::size_t length_bytes = 1) {
  std::vector<std::vector<std::uint8_t>> out;
  std::size_t at = 0;
  while (at + length_bytes <= size && out.size() < max_pieces) {
    std::size_t n = 0;
    for (std::size_t b = 0; b < length_bytes; ++b) n |= static_cast<std::size_t>(data[at++]) << (8 * b);
    const std::size_t take = n < size - at ? n : size - at;
    out.emplace_back(data + at, data + at + take);  // exact-size heap copy: ASan sees overreads
    at += take;
  }
  return out;
}

}  // namespace fuzz_support

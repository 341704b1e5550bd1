// Shared helper of the libFuzzer harnesses: split one input into a bounded number of
// length-prefixed pieces (one byte of length, then that many bytes), so a harness can feed a
// sequence of datagrams or frames from one input. Bounded: at most max_pieces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fuzz_support {

inline std::vector<std::vector<std::uint8_t>> split_pieces(const std::uint8_t* data, std::size_t size,
                                                           std::size_t max_pieces) {
  std::vector<std::vector<std::uint8_t>> out;
  std::size_t at = 0;
  while (at < size && out.size() < max_pieces) {
    const std::size_t n = data[at++];
    const std::size_t take = n < size - at ? n : size - at;
    out.emplace_back(data + at, data + at + take);  // exact-size heap copy: ASan sees overreads
    at += take;
  }
  return out;
}

}  // namespace fuzz_support

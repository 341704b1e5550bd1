// Shared helpers for the ci suites: temp folders and command construction.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "ci_validator.hpp"

namespace ci_test {

inline std::string make_temp_dir() {
  char tmpl[] = "/tmp/ci_test_XXXXXX";
  const char* dir = ::mkdtemp(tmpl);
  return dir != nullptr ? std::string(dir) : std::string();
}

inline void remove_tree(const std::string& dir) {
  if (dir.rfind("/tmp/ci_test_", 0) != 0) return;  // never delete outside our temp folders
  const std::string cmd = "rm -rf '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) {
    // leaving a temp folder behind is harmless
  }
}

// A plain cFS command: header, function code, args, valid checksum.
inline std::vector<std::uint8_t> plain_cmd(std::uint16_t mid, std::uint8_t fc, std::size_t args_len,
                                           std::uint8_t fill = 0xA5) {
  std::vector<std::uint8_t> p(8 + args_len, fill);
  const std::size_t total = p.size();
  p[0] = static_cast<std::uint8_t>(mid >> 8);
  p[1] = static_cast<std::uint8_t>(mid);
  p[2] = 0xC0;
  p[3] = 0x00;
  p[4] = static_cast<std::uint8_t>((total - 7) >> 8);
  p[5] = static_cast<std::uint8_t>(total - 7);
  p[6] = fc;
  ci::write_checksum(p.data(), total);
  return p;
}

inline ci::Key test_key(std::uint16_t id, std::uint8_t seed) {
  ci::Key k;
  k.id = id;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(seed + i);
  return k;
}

inline std::vector<std::uint8_t> signed_cmd(const std::vector<std::uint8_t>& plain, const ci::Key& key,
                                            std::uint64_t counter) {
  std::vector<std::uint8_t> out(plain.size() + ci::kTrailerBytes);
  const std::size_t n = ci::sign_command(plain.data(), plain.size(), key, counter, out.data(), out.size());
  out.resize(n);
  return out;
}

}  // namespace ci_test

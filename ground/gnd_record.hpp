// Raw telemetry recordings: "QFSWTLM1" then, per datagram, u64 receive time (Unix us, LE),
// u32 length (LE) and the bytes exactly as received. Replay and plot read the same files.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace gnd {

struct Record {
  std::uint64_t rx_unix_us = 0;
  std::vector<std::uint8_t> bytes;
};

class RecordWriter {
 public:
  ~RecordWriter();
  bool open(const std::string& path, std::string* error);
  bool write(std::uint64_t rx_unix_us, const std::uint8_t* data, std::size_t len);
  void close();

 private:
  std::FILE* f_ = nullptr;
};

class RecordReader {
 public:
  ~RecordReader();
  bool open(const std::string& path, std::string* error);
  // False at end of file; sets *truncated if the last record was cut short.
  bool next(Record& r, bool* truncated = nullptr);

 private:
  std::FILE* f_ = nullptr;
};

std::uint64_t unix_now_us();

}  // namespace gnd

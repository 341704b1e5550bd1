// Telemetry recordings, the one format of every .tlm file: "QFSWTLM1" then, per packet, u64
// receive time (us, LE), u32 length (LE) and the bytes exactly as received. `gnd record`
// writes the Unix time a datagram arrived; a SIL run (`fsw --scenario --record`, `campaign
// --record`) writes the simulated time since the run's start. `gnd replay`, `gnd plot` and
// the console's replay read both (they pace and plot by differences of these times and by the
// packets' own timestamps).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace tlm_record {

struct Record {
  std::uint64_t rx_unix_us = 0;
  std::vector<std::uint8_t> bytes;
};

class Writer {
 public:
  ~Writer();
  bool open(const std::string& path, std::string* error);
  bool write(std::uint64_t rx_unix_us, const std::uint8_t* data, std::size_t len);
  void close();

 private:
  std::FILE* f_ = nullptr;
};

class Reader {
 public:
  ~Reader();
  bool open(const std::string& path, std::string* error);
  // The same reader over a recording already in memory (POSIX fmemopen): the bytes must stay
  // alive and unchanged until the reader is closed or destroyed. What the fuzzer and a caller
  // holding a received file use; next() behaves exactly as on a file.
  bool open_memory(const std::uint8_t* data, std::size_t size, std::string* error);
  void close();
  // False at end of file; sets *truncated if the last record was cut short.
  bool next(Record& r, bool* truncated = nullptr);

 private:
  bool check_magic(const std::string& name, std::string* error);
  std::FILE* f_ = nullptr;
};

std::uint64_t unix_now_us();

}  // namespace tlm_record

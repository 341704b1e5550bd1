#include "tlm_record.hpp"

#include <stdio.h>  // fmemopen (POSIX)

#include <cerrno>
#include <chrono>
#include <cstring>

namespace tlm_record {

namespace {
constexpr char kMagic[8] = {'Q', 'F', 'S', 'W', 'T', 'L', 'M', '1'};
constexpr std::uint32_t kMaxRecordBytes = 65536;
}  // namespace

std::uint64_t unix_now_us() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

Writer::~Writer() { close(); }

bool Writer::open(const std::string& path, std::string* error) {
  close();
  f_ = std::fopen(path.c_str(), "wb");
  if (f_ == nullptr || std::fwrite(kMagic, 1, sizeof kMagic, f_) != sizeof kMagic) {
    if (error) *error = "cannot write " + path + ": " + std::strerror(errno);
    close();
    return false;
  }
  return true;
}

bool Writer::write(std::uint64_t t, const std::uint8_t* data, std::size_t len) {
  if (f_ == nullptr || len > kMaxRecordBytes) return false;
  const std::uint32_t n = static_cast<std::uint32_t>(len);
  bool ok = std::fwrite(&t, sizeof t, 1, f_) == 1 && std::fwrite(&n, sizeof n, 1, f_) == 1;
  ok = ok && (len == 0 || std::fwrite(data, 1, len, f_) == len);
  return ok && std::fflush(f_) == 0;
}

void Writer::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

Reader::~Reader() { close(); }

void Reader::close() {
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
}

bool Reader::open(const std::string& path, std::string* error) {
  close();
  f_ = std::fopen(path.c_str(), "rb");
  if (f_ == nullptr) {
    if (error) *error = "cannot read " + path + ": " + std::strerror(errno);
    return false;
  }
  return check_magic(path, error);
}

bool Reader::open_memory(const std::uint8_t* data, std::size_t size, std::string* error) {
  close();
  // Shorter than the magic is not a recording; it also keeps fmemopen away from a zero size,
  // which POSIX lets it refuse.
  if (data == nullptr || size < sizeof kMagic) {
    if (error) *error = "the data is not a gnd recording (made by 'gnd record')";
    return false;
  }
  // Opened for reading only, so the stream never writes through the pointer.
  f_ = ::fmemopen(const_cast<std::uint8_t*>(data), size, "rb");
  if (f_ == nullptr) {
    if (error) *error = std::string("cannot read the recording in memory: ") + std::strerror(errno);
    return false;
  }
  return check_magic("the data", error);
}

bool Reader::check_magic(const std::string& name, std::string* error) {
  char magic[8];
  if (std::fread(magic, 1, sizeof magic, f_) != sizeof magic || std::memcmp(magic, kMagic, sizeof magic) != 0) {
    if (error) *error = name + " is not a gnd recording (made by 'gnd record')";
    close();
    return false;
  }
  return true;
}

bool Reader::next(Record& r, bool* truncated) {
  if (truncated) *truncated = false;
  if (f_ == nullptr) return false;
  std::uint32_t n = 0;
  if (std::fread(&r.rx_unix_us, sizeof r.rx_unix_us, 1, f_) != 1) return false;
  if (std::fread(&n, sizeof n, 1, f_) != 1 || n > kMaxRecordBytes) {
    if (truncated) *truncated = true;
    return false;
  }
  r.bytes.resize(n);
  if (n > 0 && std::fread(r.bytes.data(), 1, n, f_) != n) {
    if (truncated) *truncated = true;
    return false;
  }
  return true;
}

}  // namespace tlm_record

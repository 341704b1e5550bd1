#include "log_store.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace logger {

namespace {
constexpr char kTlmHeader[8] = {'Q', 'L', 'O', 'G', '1', '\n', 0, 0};
constexpr char kIndexHeader[] = "sequence,exposure_mid_us,exposure_us,file,x_m,y_m,z_m,qw,qx,qy,qz\n";
constexpr std::size_t kRecordHeader = 12;
constexpr std::size_t kIndexLineMax = 256;

bool mkdir_p(const char* path) {
  char tmp[512];
  const int n = std::snprintf(tmp, sizeof tmp, "%s", path);
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof tmp) return false;
  for (char* p = tmp + 1; *p != '\0'; ++p) {
    if (*p == '/') {
      *p = '\0';
      if (::mkdir(tmp, 0755) != 0 && errno != EEXIST) return false;
      *p = '/';
    }
  }
  return ::mkdir(tmp, 0755) == 0 || errno == EEXIST;
}

// Removes a segment folder (flat: index.csv and frame files), bounded by the segment size.
bool remove_flat_dir(const char* dir, std::uint32_t max_entries) {
  DIR* d = ::opendir(dir);
  if (d == nullptr) return errno == ENOENT;
  bool ok = true;
  std::uint32_t seen = 0;
  for (dirent* e = ::readdir(d); e != nullptr && seen < max_entries; e = ::readdir(d), ++seen) {
    if (std::strcmp(e->d_name, ".") == 0 || std::strcmp(e->d_name, "..") == 0) continue;
    char p[1024];
    const int n = std::snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
    if (n <= 0 || static_cast<std::size_t>(n) >= sizeof p || ::unlink(p) != 0) ok = false;
  }
  (void)::closedir(d);
  return ::rmdir(dir) == 0 && ok;
}
}  // namespace

LogStore::~LogStore() { close(); }

void LogStore::fail(const char* what) {
  (void)std::snprintf(error_, sizeof error_, "%s: %s", what, std::strerror(errno));
}

bool LogStore::open(const LogStoreConfig& cfg) {
  close();
  cfg_ = cfg;
  error_[0] = '\0';
  if (cfg_.root_dir == nullptr || cfg_.session == nullptr || cfg_.max_total_bytes == 0 ||
      cfg_.tlm_file_bytes < 1024 || cfg_.frames_per_segment == 0 || cfg_.max_units < 2) {
    (void)std::snprintf(error_, sizeof error_, "bad log store configuration");
    return false;
  }
  const int n = std::snprintf(session_dir_, sizeof session_dir_, "%s/%s", cfg_.root_dir, cfg_.session);
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof session_dir_) {
    (void)std::snprintf(error_, sizeof error_, "session path too long");
    return false;
  }
  if (!mkdir_p(session_dir_)) {
    fail("cannot create session directory");
    return false;
  }
  ring_.assign(cfg_.max_units, Unit{Kind::kTlmFile, 0, 0});
  ring_head_ = ring_count_ = 0;
  bytes_used_ = 0;
  tlm_index_ = seg_index_ = 0;
  open_ = true;
  return true;
}

void LogStore::close() {
  close_tlm_file();
  close_segment();
  open_ = false;
}

LogStore::Unit* LogStore::current(Kind k) {
  // The newest unit of kind k (the one being written), searched from the newest end.
  for (std::size_t i = 0; i < ring_count_; ++i) {
    Unit& u = ring_[(ring_head_ + ring_count_ - 1 - i) % ring_.size()];
    if (u.kind == k) return &u;
  }
  return nullptr;
}

void LogStore::account(Kind k, std::uint64_t bytes) {
  Unit* u = current(k);
  if (u != nullptr) u->bytes += bytes;
  bytes_used_ += bytes;
}

bool LogStore::is_live(const Unit& u) const {
  return (u.kind == Kind::kTlmFile && tlm_fd_ >= 0 && u.index == tlm_index_) ||
         (u.kind == Kind::kFrameSegment && seg_open_ && u.index == seg_index_);
}

bool LogStore::delete_oldest() {
  // The oldest unit that is not being written (at most two units are live).
  std::size_t pos = ring_count_;
  for (std::size_t i = 0; i < ring_count_ && i < 3; ++i) {
    if (!is_live(ring_[(ring_head_ + i) % ring_.size()])) {
      pos = i;
      break;
    }
  }
  if (pos == ring_count_) return false;
  const Unit u = ring_[(ring_head_ + pos) % ring_.size()];
  char p[600];
  bool ok = false;
  if (u.kind == Kind::kTlmFile) {
    (void)std::snprintf(p, sizeof p, "%s/tlm_%06u.qlog", session_dir_, u.index);
    ok = ::unlink(p) == 0 || errno == ENOENT;
  } else {
    (void)std::snprintf(p, sizeof p, "%s/frames_%06u", session_dir_, u.index);
    ok = remove_flat_dir(p, cfg_.frames_per_segment + 8);
  }
  if (!ok) ++counters_.write_errors;  // still drop it from the ring: retrying forever helps no one
  // Close the gap: shift the (at most two) live units in front of it up by one.
  for (std::size_t i = pos; i > 0; --i) {
    ring_[(ring_head_ + i) % ring_.size()] = ring_[(ring_head_ + i - 1) % ring_.size()];
  }
  ring_head_ = (ring_head_ + 1) % ring_.size();
  --ring_count_;
  bytes_used_ -= u.bytes;
  ++counters_.units_deleted;
  counters_.bytes_deleted += u.bytes;
  return true;
}

bool LogStore::make_room(std::uint64_t need) {
  for (std::uint32_t guard = 0; guard < cfg_.max_units && bytes_used_ + need > cfg_.max_total_bytes; ++guard) {
    if (!delete_oldest()) return false;
  }
  return bytes_used_ + need <= cfg_.max_total_bytes;
}

bool LogStore::push_unit(Kind k, std::uint32_t index) {
  if (ring_count_ == ring_.size() && !delete_oldest()) return false;
  ring_[(ring_head_ + ring_count_) % ring_.size()] = Unit{k, index, 0};
  ++ring_count_;
  return true;
}

bool LogStore::write_all(int fd, const void* data, std::size_t len) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  std::size_t done = 0;
  for (std::uint32_t tries = 0; done < len && tries < 64; ++tries) {
    const ssize_t n = ::write(fd, p + done, len - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write");
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return done == len;
}

void LogStore::close_tlm_file() {
  if (tlm_fd_ >= 0) {
    (void)::fdatasync(tlm_fd_);  // a finished file should survive a power cut
    (void)::close(tlm_fd_);
    tlm_fd_ = -1;
  }
}

bool LogStore::open_tlm_file() {
  close_tlm_file();
  ++tlm_index_;
  if (!make_room(sizeof kTlmHeader) || !push_unit(Kind::kTlmFile, tlm_index_)) return false;
  char p[600];
  (void)std::snprintf(p, sizeof p, "%s/tlm_%06u.qlog", session_dir_, tlm_index_);
  tlm_fd_ = ::open(p, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (tlm_fd_ < 0) {
    fail("open telemetry file");
    return false;
  }
  tlm_bytes_ = 0;
  if (!write_all(tlm_fd_, kTlmHeader, sizeof kTlmHeader)) return false;
  tlm_bytes_ = sizeof kTlmHeader;
  account(Kind::kTlmFile, sizeof kTlmHeader);
  return true;
}

bool LogStore::write_packet(std::uint64_t time_us, const void* packet, std::size_t len) {
  if (!open_) return false;
  const std::uint64_t rec = kRecordHeader + len;
  if (packet == nullptr || len == 0 || rec + sizeof kTlmHeader > cfg_.tlm_file_bytes ||
      rec > cfg_.max_total_bytes) {
    ++counters_.rejected_oversize;
    return false;
  }
  if (tlm_fd_ < 0 || tlm_bytes_ + rec > cfg_.tlm_file_bytes) {
    if (!open_tlm_file()) {
      ++counters_.write_errors;
      return false;
    }
  }
  if (!make_room(rec)) {
    ++counters_.write_errors;
    return false;
  }
  std::uint8_t hdr[kRecordHeader];
  const auto l32 = static_cast<std::uint32_t>(len);
  for (int i = 0; i < 4; ++i) hdr[i] = static_cast<std::uint8_t>(l32 >> (8 * i));
  for (int i = 0; i < 8; ++i) hdr[4 + i] = static_cast<std::uint8_t>(time_us >> (8 * i));
  if (!write_all(tlm_fd_, hdr, sizeof hdr) || !write_all(tlm_fd_, packet, len)) {
    ++counters_.write_errors;
    close_tlm_file();  // start a fresh file next time rather than append after a torn record
    return false;
  }
  tlm_bytes_ += rec;
  account(Kind::kTlmFile, rec);
  ++counters_.packets_written;
  return true;
}

void LogStore::close_segment() {
  if (index_fd_ >= 0) {
    (void)::fdatasync(index_fd_);
    (void)::close(index_fd_);
    index_fd_ = -1;
  }
  seg_open_ = false;
}

bool LogStore::open_segment() {
  close_segment();
  ++seg_index_;
  if (!make_room(sizeof kIndexHeader) || !push_unit(Kind::kFrameSegment, seg_index_)) return false;
  (void)std::snprintf(seg_dir_, sizeof seg_dir_, "%s/frames_%06u", session_dir_, seg_index_);
  if (::mkdir(seg_dir_, 0755) != 0 && errno != EEXIST) {
    fail("create frame segment");
    return false;
  }
  char p[700];
  (void)std::snprintf(p, sizeof p, "%s/index.csv", seg_dir_);
  index_fd_ = ::open(p, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (index_fd_ < 0) {
    fail("open frame index");
    return false;
  }
  seg_open_ = true;
  seg_frames_ = 0;
  if (!write_all(index_fd_, kIndexHeader, sizeof kIndexHeader - 1)) return false;
  account(Kind::kFrameSegment, sizeof kIndexHeader - 1);
  return true;
}

bool LogStore::write_frame(const std::uint8_t* pixels, std::uint16_t width, std::uint16_t height,
                           const fsw::dev::CameraFrameMeta& meta, const fsw::dev::PoseSample* pose) {
  if (!open_) return false;
  const std::uint64_t px = static_cast<std::uint64_t>(width) * height;
  char pgm_hdr[32];
  const int hn = std::snprintf(pgm_hdr, sizeof pgm_hdr, "P5\n%u %u\n255\n", width, height);
  const std::uint64_t need = px + static_cast<std::uint64_t>(hn) + kIndexLineMax;
  if (pixels == nullptr || px == 0 || hn <= 0 || need + sizeof kIndexHeader > cfg_.max_total_bytes) {
    ++counters_.rejected_oversize;
    return false;
  }
  if (!seg_open_ || seg_frames_ >= cfg_.frames_per_segment) {
    if (!open_segment()) {
      ++counters_.write_errors;
      close_segment();
      return false;
    }
  }
  if (!make_room(need)) {
    ++counters_.write_errors;
    return false;
  }
  char name[40];
  (void)std::snprintf(name, sizeof name, "frame_%08u.pgm", meta.sequence);
  char p[700];
  (void)std::snprintf(p, sizeof p, "%s/%s", seg_dir_, name);
  const int fd = ::open(p, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    fail("open frame file");
    ++counters_.write_errors;
    return false;
  }
  const bool ok = write_all(fd, pgm_hdr, static_cast<std::size_t>(hn)) && write_all(fd, pixels, px);
  (void)::close(fd);
  if (!ok) {
    (void)::unlink(p);
    ++counters_.write_errors;
    return false;
  }
  char line[kIndexLineMax];
  int ln = 0;
  if (pose != nullptr) {
    ln = std::snprintf(line, sizeof line, "%u,%llu,%u,%s,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f\n", meta.sequence,
                       static_cast<unsigned long long>(meta.exposure_mid_us), meta.exposure_us, name,
                       pose->position_m[0], pose->position_m[1], pose->position_m[2], pose->quat_wxyz[0],
                       pose->quat_wxyz[1], pose->quat_wxyz[2], pose->quat_wxyz[3]);
  } else {
    ln = std::snprintf(line, sizeof line, "%u,%llu,%u,%s\n", meta.sequence,
                       static_cast<unsigned long long>(meta.exposure_mid_us), meta.exposure_us, name);
  }
  if (ln <= 0 || static_cast<std::size_t>(ln) >= sizeof line || !write_all(index_fd_, line, static_cast<std::size_t>(ln))) {
    ++counters_.write_errors;
    return false;
  }
  account(Kind::kFrameSegment, px + static_cast<std::uint64_t>(hn) + static_cast<std::uint64_t>(ln));
  ++seg_frames_;
  ++counters_.frames_written;
  return true;
}

TlmLogReader::~TlmLogReader() {
  if (fd_ >= 0) (void)::close(fd_);
}

bool TlmLogReader::open(const char* path) {
  if (fd_ >= 0) (void)::close(fd_);
  fd_ = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) return false;
  char hdr[sizeof kTlmHeader];
  if (::read(fd_, hdr, sizeof hdr) != static_cast<ssize_t>(sizeof hdr) ||
      std::memcmp(hdr, kTlmHeader, sizeof hdr) != 0) {
    (void)::close(fd_);
    fd_ = -1;
    return false;
  }
  return true;
}

bool TlmLogReader::next(std::uint64_t& time_us, std::uint8_t* buf, std::size_t cap, std::size_t& len) {
  if (fd_ < 0) return false;
  std::uint8_t hdr[kRecordHeader];
  if (::read(fd_, hdr, sizeof hdr) != static_cast<ssize_t>(sizeof hdr)) return false;
  std::uint32_t l = 0;
  for (int i = 0; i < 4; ++i) l |= static_cast<std::uint32_t>(hdr[i]) << (8 * i);
  time_us = 0;
  for (int i = 0; i < 8; ++i) time_us |= static_cast<std::uint64_t>(hdr[4 + i]) << (8 * i);
  if (l > cap) return false;
  if (::read(fd_, buf, l) != static_cast<ssize_t>(l)) return false;
  len = l;
  return true;
}

}  // namespace logger

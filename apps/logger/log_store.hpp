// Bounded on-board recording: telemetry packets and camera frames in a ring of files.
//
// Layout under <root>/<session>/ (session = "run_<boot_id>" chosen by the app):
//   tlm_000001.qlog ...   telemetry files, each <= tlm_file_bytes. File header "QLOG1\n\0\0"
//                         (8 bytes), then records: u32 LE length, u64 LE time_us, packet bytes.
//   frames_000001/ ...    frame segments of <= frames_per_segment frames: index.csv plus
//                         frame_<seq>.pgm (binary P5). This is the folder plat::ReplayCamera
//                         and the vision tool play back.
// The total of both never exceeds max_total_bytes: before a write that would pass the cap,
// the oldest file or segment is deleted (counted). No heap after open(): paths are built in
// fixed buffers, the unit ring is allocated at open.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fsw/devices.hpp"

namespace logger {

struct LogStoreConfig {
  const char* root_dir = "/var/log/quadfsw";
  const char* session = "run";
  std::uint64_t max_total_bytes = 512ull << 20;
  std::uint32_t tlm_file_bytes = 4u << 20;
  std::uint32_t frames_per_segment = 100;
  std::uint32_t max_units = 1024;  // files + segments tracked in the ring
};

struct LogStoreCounters {
  std::uint32_t packets_written = 0;
  std::uint32_t frames_written = 0;
  std::uint32_t write_errors = 0;
  std::uint32_t units_deleted = 0;      // files/segments removed to stay under the cap
  std::uint32_t rejected_oversize = 0;  // record larger than a whole file or the cap
  std::uint64_t bytes_deleted = 0;
};

class LogStore {
 public:
  LogStore() = default;
  ~LogStore();
  LogStore(const LogStore&) = delete;
  LogStore& operator=(const LogStore&) = delete;

  // Creates <root>/<session>/. Returns false with a reason in error().
  bool open(const LogStoreConfig& cfg);
  void close();
  bool is_open() const { return open_; }

  bool write_packet(std::uint64_t time_us, const void* packet, std::size_t len);
  // pose may be null (written as empty pose columns).
  bool write_frame(const std::uint8_t* pixels, std::uint16_t width, std::uint16_t height,
                   const fsw::dev::CameraFrameMeta& meta, const fsw::dev::PoseSample* pose);

  std::uint64_t bytes_used() const { return bytes_used_; }
  const LogStoreCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = LogStoreCounters{}; }
  const char* session_dir() const { return session_dir_; }
  const char* error() const { return error_; }
  // Directory of the segment currently being written ("" if none).
  const char* current_segment_dir() const { return seg_open_ ? seg_dir_ : ""; }

 private:
  enum class Kind : std::uint8_t { kTlmFile, kFrameSegment };
  struct Unit {
    Kind kind;
    std::uint32_t index;
    std::uint64_t bytes;
  };

  bool make_room(std::uint64_t need);
  bool delete_oldest();
  bool is_live(const Unit& u) const;
  bool push_unit(Kind k, std::uint32_t index);
  Unit* current(Kind k);
  bool open_tlm_file();
  void close_tlm_file();
  bool open_segment();
  void close_segment();
  bool write_all(int fd, const void* data, std::size_t len);
  void account(Kind k, std::uint64_t bytes);
  void fail(const char* what);

  LogStoreConfig cfg_{};
  bool open_ = false;
  char session_dir_[512] = {0};
  char seg_dir_[600] = {0};
  char error_[160] = {0};
  std::vector<Unit> ring_;  // allocated in open()
  std::size_t ring_head_ = 0;   // oldest
  std::size_t ring_count_ = 0;
  std::uint64_t bytes_used_ = 0;

  int tlm_fd_ = -1;
  std::uint32_t tlm_index_ = 0;
  std::uint64_t tlm_bytes_ = 0;

  bool seg_open_ = false;
  int index_fd_ = -1;
  std::uint32_t seg_index_ = 0;
  std::uint32_t seg_frames_ = 0;

  LogStoreCounters counters_{};
};

// Reads back a telemetry file written by LogStore (for replay tools and tests).
class TlmLogReader {
 public:
  ~TlmLogReader();
  bool open(const char* path);  // false if missing or the header is wrong
  // Next record into buf. false at end of file or on a torn/oversize record.
  bool next(std::uint64_t& time_us, std::uint8_t* buf, std::size_t cap, std::size_t& len);

 private:
  int fd_ = -1;
};

}  // namespace logger

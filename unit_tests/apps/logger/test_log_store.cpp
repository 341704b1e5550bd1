#include <CppUTest/TestHarness.h>

#include <dirent.h>
#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "log_store.hpp"
#include "plat/camera.hpp"
#include "record_policy.hpp"

using namespace logger;

namespace {
std::string tmpdir() {
  char t[] = "/tmp/logger_ut_XXXXXX";
  const char* d = mkdtemp(t);
  return d ? d : "/tmp";
}
// Bytes of every regular file under dir (one level of subfolders), i.e. real disk use.
std::uint64_t du(const std::string& dir) {
  std::uint64_t total = 0;
  DIR* d = opendir(dir.c_str());
  if (!d) return 0;
  for (dirent* e = readdir(d); e; e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    const std::string p = dir + "/" + e->d_name;
    struct stat st{};
    if (stat(p.c_str(), &st) != 0) continue;
    if (S_ISDIR(st.st_mode)) total += du(p);
    else total += static_cast<std::uint64_t>(st.st_size);
  }
  closedir(d);
  return total;
}
bool exists(const std::string& p) {
  struct stat st{};
  return stat(p.c_str(), &st) == 0;
}
void rm(const std::string& d) { CHECK_EQUAL(0, std::system(("rm -rf '" + d + "'").c_str())); }
}  // namespace

TEST_GROUP(LogStore) {
  std::string root;
  void setup() override { root = tmpdir(); }
  void teardown() override { rm(root); }
};

TEST(LogStore, TelemetryRoundTripsThroughTheReader) {
  LogStore s;
  LogStoreConfig cfg;
  cfg.root_dir = root.c_str();
  cfg.session = "run_1";
  cfg.max_total_bytes = 1 << 20;
  cfg.tlm_file_bytes = 64 * 1024;
  CHECK_TEXT(s.open(cfg), s.error());
  const std::uint8_t pkt[10] = {0x08, 0x10, 0xC0, 0, 0, 3, 1, 2, 3, 4};
  CHECK(s.write_packet(123456, pkt, sizeof pkt));
  CHECK(s.write_packet(123457, pkt, 6));
  s.close();
  TlmLogReader r;
  CHECK(r.open((root + "/run_1/tlm_000001.qlog").c_str()));
  std::uint8_t buf[64];
  std::uint64_t t = 0;
  std::size_t n = 0;
  CHECK(r.next(t, buf, sizeof buf, n));
  CHECK_EQUAL(123456u, t);
  CHECK_EQUAL(10u, n);
  CHECK_EQUAL(0, std::memcmp(buf, pkt, 10));
  CHECK(r.next(t, buf, sizeof buf, n));
  CHECK_EQUAL(6u, n);
  CHECK_FALSE(r.next(t, buf, sizeof buf, n));
}

TEST(LogStore, DiskUseStaysUnderTheCapAndOldestGoesFirst) {
  LogStore s;
  LogStoreConfig cfg;
  cfg.root_dir = root.c_str();
  cfg.session = "cap";
  cfg.max_total_bytes = 40 * 1024;
  cfg.tlm_file_bytes = 4 * 1024;
  cfg.frames_per_segment = 4;
  CHECK(s.open(cfg));
  std::vector<std::uint8_t> pkt(200, 0xAB);
  std::vector<std::uint8_t> img(32 * 24, 7);
  fsw::dev::CameraFrameMeta meta{};
  fsw::dev::PoseSample pose{};
  for (std::uint32_t i = 0; i < 800; ++i) {
    CHECK(s.write_packet(i, pkt.data(), pkt.size()));
    if (i % 10 == 0) {
      meta.sequence = i;
      meta.exposure_mid_us = i * 1000;
      CHECK(s.write_frame(img.data(), 32, 24, meta, &pose));
    }
    CHECK(s.bytes_used() <= cfg.max_total_bytes);
  }
  CHECK(du(s.session_dir()) <= cfg.max_total_bytes);
  CHECK_EQUAL(du(s.session_dir()), s.bytes_used());  // accounting matches the disk
  CHECK(s.counters().units_deleted > 0);
  CHECK_EQUAL(800u, s.counters().packets_written);
  CHECK_EQUAL(0u, s.counters().write_errors);
  CHECK_FALSE(exists(root + "/cap/tlm_000001.qlog"));  // the oldest was removed
  CHECK_FALSE(exists(root + "/cap/frames_000001"));
}

TEST(LogStore, RecordedFramesPlayBackThroughReplayCamera) {
  LogStore s;
  LogStoreConfig cfg;
  cfg.root_dir = root.c_str();
  cfg.session = "frames";
  cfg.frames_per_segment = 10;
  CHECK(s.open(cfg));
  std::vector<std::uint8_t> img(16 * 8);
  for (std::uint32_t k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < img.size(); ++i) img[i] = static_cast<std::uint8_t>(i + k);
    fsw::dev::CameraFrameMeta meta{};
    meta.sequence = k + 1;
    meta.exposure_mid_us = 5000 + k;
    meta.exposure_us = 2000;
    fsw::dev::PoseSample pose{};
    pose.position_m[2] = 1.0 + k;
    CHECK(s.write_frame(img.data(), 16, 8, meta, &pose));
  }
  const std::string seg = s.current_segment_dir();
  s.close();
  plat::ManualClock clock;
  plat::ReplayCamera cam(clock);
  CHECK(cam.open(plat::ReplayConfig{seg, 16, 8, 10, false, false}) == fsw::dev::DevStatus::kOk);
  CHECK_EQUAL(3u, cam.frame_count());
  std::vector<std::uint8_t> out(16 * 8);
  fsw::dev::CameraFrameMeta m{};
  fsw::dev::PoseSample p{};
  CHECK(cam.grab(out.data(), out.size(), m) == fsw::dev::DevStatus::kOk);
  CHECK(cam.grab(out.data(), out.size(), m) == fsw::dev::DevStatus::kOk);
  CHECK_EQUAL(2u, m.sequence);
  CHECK_EQUAL(5001u, m.exposure_mid_us);
  CHECK_EQUAL(static_cast<std::uint8_t>(100 + 1), out[100]);
  CHECK(cam.last_pose(p));
  DOUBLES_EQUAL(2.0, p.position_m[2], 1e-6);
}

TEST(LogStore, BadConfigurationAndOversizeAreRejected) {
  LogStore s;
  LogStoreConfig cfg;
  cfg.root_dir = "/proc/definitely/not/writable";
  CHECK_FALSE(s.open(cfg));
  CHECK(std::strlen(s.error()) > 0);
  CHECK_FALSE(s.write_packet(0, "x", 1));
  cfg.root_dir = root.c_str();
  cfg.tlm_file_bytes = 2048;
  CHECK(s.open(cfg));
  std::vector<std::uint8_t> big(4096);
  CHECK_FALSE(s.write_packet(0, big.data(), big.size()));
  CHECK_EQUAL(1u, s.counters().rejected_oversize);
}

TEST_GROUP(RecordPolicy) {};

TEST(RecordPolicy, DecimatesPerIdAndIgnoresOthers) {
  RecordPolicy p;
  CHECK(p.add(0x0820, 1));
  CHECK(p.add(0x0840, 3));
  CHECK_FALSE(p.add(0x0850, 0));
  int kept = 0;
  for (int i = 0; i < 9; ++i) kept += p.should_record(0x0840) ? 1 : 0;
  CHECK_EQUAL(3, kept);
  CHECK(p.should_record(0x0820));
  CHECK(p.should_record(0x0820));
  CHECK_FALSE(p.should_record(0x0999));
  CHECK_EQUAL(1u, p.ignored());
  p.set_frame_every(2);
  CHECK(p.should_record_frame());
  CHECK_FALSE(p.should_record_frame());
  CHECK(p.should_record_frame());
}

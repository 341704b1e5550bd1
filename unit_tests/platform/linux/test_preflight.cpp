// fsw --preflight: each go/no-go rule from measured facts, and the probes that read files
// (sysfs governor tree, table manifest, log disk) on trees made here. The device facts come
// through the seams a board uses: SimGpioLine for the kill line, PoseSource and camera frame
// metadata for the links.
#include <CppUTest/TestHarness.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "fsw/table.hpp"
#include "preflight.hpp"

using namespace plat;
using fsw::dev::DevStatus;

namespace {
std::string make_temp_dir() {
  char tmpl[] = "/tmp/fsw_preflight_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d != nullptr ? std::string(d) : std::string();
}

void write_file(const std::string& path, const char* text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  CHECK(f != nullptr);
  std::fputs(text, f);
  std::fclose(f);
}

void make_cpu(const std::string& root, int cpu, const char* governor) {
  const std::string dir = root + "/cpu" + std::to_string(cpu);
  CHECK_EQUAL(0, mkdir(dir.c_str(), 0755));
  if (governor == nullptr) return;
  CHECK_EQUAL(0, mkdir((dir + "/cpufreq").c_str(), 0755));
  write_file(dir + "/cpufreq/scaling_governor", governor);
}

class FakePose final : public fsw::dev::PoseSource {
 public:
  DevStatus poll(fsw::dev::PoseSample& out) override {
    if (!has_new) return DevStatus::kNoData;
    has_new = false;
    out.time_us = time_us;
    return DevStatus::kOk;
  }
  bool has_new = false;
  std::uint64_t time_us = 0;
};

fsw::dev::CameraFrameMeta frame(std::uint32_t seq, std::uint64_t t_us) {
  fsw::dev::CameraFrameMeta m;
  m.sequence = seq;
  m.exposure_mid_us = t_us;
  return m;
}

// A report with every item GO except the ones a test sets afterwards.
void fill_all_go(PreflightReport& r) {
  for (std::size_t k = 0; k < PreflightReport::kCapacity; ++k) r.set(static_cast<PreflightItem>(k), true, "ok");
}
}  // namespace

TEST_GROUP(PreflightReport){};

TEST(PreflightReport, GoOnlyWhenEveryItemIsCheckedAndGo) {
  PreflightReport r;
  CHECK_FALSE(r.all_go());  // nothing checked is not a GO
  fill_all_go(r);
  CHECK(r.all_go());
  r.set(PreflightItem::kLogDisk, false, "full");
  CHECK_FALSE(r.all_go());
  CHECK_EQUAL(PreflightReport::kCapacity, r.size());  // replaced, not added
  r.set(PreflightItem::kLogDisk, true, "freed");
  CHECK(r.all_go());
}

TEST(PreflightReport, MissingItemPrintsNotChecked) {
  PreflightReport r;
  r.set(PreflightItem::kMemlock, true, "unlimited");
  char buf[4096] = {0};
  std::FILE* f = fmemopen(buf, sizeof(buf) - 1, "w");
  CHECK(f != nullptr);
  r.print(f);
  std::fclose(f);
  STRCMP_CONTAINS("memlock         GO    unlimited", buf);
  STRCMP_CONTAINS("camera          NO-GO not checked", buf);
  STRCMP_CONTAINS("preflight: NO-GO\n", buf);
}

TEST_GROUP(PreflightRules) {
  PreflightLimits lim;
  PreflightReport r;
  bool go(PreflightItem item) {
    const PreflightLine* l = r.find(item);
    CHECK(l != nullptr);
    return l->go;
  }
};

TEST(PreflightRules, RtPriorityNeedsTheFifoGrant) {
  RtFacts f;
  f.limit_known = true;
  f.rtprio_limit = 0;
  f.fifo_errno = 1;  // EPERM
  check_rt_priority(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kRtPriority));
  STRCMP_CONTAINS("LimitRTPRIO", r.find(PreflightItem::kRtPriority)->detail);
  f.fifo_probe_ok = true;
  check_rt_priority(f, lim, r);
  CHECK(go(PreflightItem::kRtPriority));
}

TEST(PreflightRules, MemlockNeedsTheLimitAndTheLock) {
  MemlockFacts f;
  f.limit_known = true;
  f.limit_bytes = 8ull << 20;  // Debian's default 8 MiB
  f.lock_probe_ok = true;
  check_memlock(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kMemlock));
  f.limit_bytes = lim.memlock_min_bytes;
  check_memlock(f, lim, r);
  CHECK(go(PreflightItem::kMemlock));
  f.lock_probe_ok = false;
  check_memlock(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kMemlock));
  f.unlimited = true;
  f.lock_probe_ok = true;
  check_memlock(f, lim, r);
  CHECK(go(PreflightItem::kMemlock));
}

TEST(PreflightRules, CameraNeedsNinetyPercentOfItsRate) {
  CameraFacts f;
  f.configured_rate_hz = 30.0;
  check_camera(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kCamera));  // not open
  f.open = true;
  for (std::uint32_t i = 0; i < 31; ++i) f.meter.add(frame(i, 1000000ull + i * 40000ull));  // 25 Hz
  DOUBLES_EQUAL(25.0, f.meter.rate_hz(), 1e-9);
  check_camera(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kCamera));
  CameraFacts g;
  g.open = true;
  g.configured_rate_hz = 30.0;
  for (std::uint32_t i = 0; i < 31; ++i) g.meter.add(frame(i, 1000000ull + i * 33333ull));
  check_camera(g, lim, r);
  CHECK(go(PreflightItem::kCamera));
}

TEST(PreflightRules, CameraMeterCountsSequenceGapsAndNeedsFrames) {
  CameraRateMeter m;
  DOUBLES_EQUAL(0.0, m.rate_hz(), 0.0);
  m.add(frame(10, 0));
  m.add(frame(11, 33333));
  m.add(frame(14, 133333));  // two frames lost
  CHECK_EQUAL(1u, m.sequence_gaps());
  CameraFacts f;
  f.open = true;
  f.configured_rate_hz = 30.0;
  f.meter = m;
  check_camera(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kCamera));  // 3 frames < camera_min_frames
}

TEST(PreflightRules, CanLinkAndMotorHeartbeat) {
  CanFacts f;
  f.open = false;
  f.open_errno = 97;  // EAFNOSUPPORT: no SocketCAN in this kernel
  check_can(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kCanLink));
  CHECK_FALSE(go(PreflightItem::kMotorHeartbeat));
  f.open = true;
  f.state = CanBusState::kOk;
  f.imu_samples = 200;
  f.now_us = 10000000;
  f.esc.valid = true;
  f.esc.time_us = f.now_us - 100000;  // 100 ms old
  f.esc.bus_voltage_v = 16.4f;
  check_can(f, lim, r);
  CHECK(go(PreflightItem::kCanLink));
  CHECK(go(PreflightItem::kMotorHeartbeat));
  f.esc.time_us = f.now_us - lim.esc_status_max_age_us - 1;  // stale heartbeat
  check_can(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kMotorHeartbeat));
  f.esc.time_us = f.now_us;
  f.esc.armed = true;  // ESCs armed before the flight software commanded it
  check_can(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kMotorHeartbeat));
  f.esc.armed = false;
  f.state = CanBusState::kBusOff;
  check_can(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kCanLink));
}

TEST(PreflightRules, KillLineMustReadAssertedThroughTheSeam) {
  check_kill_line(read_kill_line(nullptr, true, 2), r);
  CHECK_FALSE(go(PreflightItem::kKillLine));
  SimGpioLine closed(false, true);
  check_kill_line(read_kill_line(&closed, true, 2), r);
  CHECK_FALSE(go(PreflightItem::kKillLine));
  SimGpioLine released(true, false);
  check_kill_line(read_kill_line(&released, true, 0), r);
  CHECK_FALSE(go(PreflightItem::kKillLine));
  STRCMP_CONTAINS("RELEASED", r.find(PreflightItem::kKillLine)->detail);
  SimGpioLine killed(true, true);
  check_kill_line(read_kill_line(&killed, true, 0), r);
  CHECK(go(PreflightItem::kKillLine));
  check_kill_line(read_kill_line(&killed, false, 0), r);
  CHECK_FALSE(go(PreflightItem::kKillLine));  // no kill line configured
}

TEST(PreflightRules, PoseLinkAgeFromTheNewestSample) {
  FakePose src;
  PoseFacts f;
  f.open = true;
  poll_pose(src, f);
  f.now_us = 2000000;
  check_pose_link(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kPoseLink));  // nothing received
  src.has_new = true;
  src.time_us = 1990000;
  poll_pose(src, f);
  check_pose_link(f, lim, r);
  CHECK(go(PreflightItem::kPoseLink));  // 10 ms old
  f.now_us = 1990000 + lim.pose_max_age_us + 1;
  check_pose_link(f, lim, r);
  CHECK_FALSE(go(PreflightItem::kPoseLink));
}

TEST(PreflightRules, GovernorMustBePerformanceWhereThereIsOne) {
  GovernorFacts f;
  check_cpu_governor(f, r);
  CHECK_FALSE(go(PreflightItem::kCpuGovernor));  // no CPU seen at all
  f.cpus = 4;
  check_cpu_governor(f, r);
  CHECK(go(PreflightItem::kCpuGovernor));  // no cpufreq: fixed clock
  f.cpus_with_cpufreq = 4;
  f.cpus_not_performance = 1;
  f.first_bad_cpu = 2;
  std::snprintf(f.first_bad_governor, sizeof f.first_bad_governor, "ondemand");
  check_cpu_governor(f, r);
  CHECK_FALSE(go(PreflightItem::kCpuGovernor));
  STRCMP_CONTAINS("cpu2: ondemand", r.find(PreflightItem::kCpuGovernor)->detail);
}

TEST_GROUP(PreflightProbes) {
  std::string dir;
  void setup() override { dir = make_temp_dir(); CHECK(!dir.empty()); }
  void teardown() override {
    const std::string cmd = "rm -rf '" + dir + "'";
    CHECK_EQUAL(0, std::system(cmd.c_str()));
  }
};

TEST(PreflightProbes, GovernorTree) {
  make_cpu(dir, 0, "performance\n");
  make_cpu(dir, 1, "schedutil\n");
  make_cpu(dir, 2, "performance\n");
  make_cpu(dir, 4, "powersave\n");  // after a hole: not reached (cpu3 missing ends the walk)
  const GovernorFacts f = probe_cpu_governor(dir.c_str());
  CHECK_EQUAL(3u, f.cpus);
  CHECK_EQUAL(3u, f.cpus_with_cpufreq);
  CHECK_EQUAL(1u, f.cpus_not_performance);
  CHECK_EQUAL(1, f.first_bad_cpu);
  STRCMP_EQUAL("schedutil", f.first_bad_governor);
}

TEST(PreflightProbes, GovernorTreeWithoutCpufreq) {
  make_cpu(dir, 0, nullptr);
  make_cpu(dir, 1, nullptr);
  const GovernorFacts f = probe_cpu_governor(dir.c_str());
  CHECK_EQUAL(2u, f.cpus);
  CHECK_EQUAL(0u, f.cpus_with_cpufreq);
}

TEST(PreflightProbes, TableManifestMatchesMismatchesAndMissing) {
  write_file(dir + "/a.toml", "x = 1\n");
  write_file(dir + "/b.toml", "y = 2\n");
  char manifest[256];
  std::snprintf(manifest, sizeof manifest, "# approved\n%08x a.toml\n%08x b.toml\n", fsw::crc32("x = 1\n", 6),
                fsw::crc32("y = 2\n", 6));
  write_file(dir + "/tables.crc", manifest);
  TableCrcFacts f = probe_table_crcs(dir.c_str(), (dir + "/tables.crc").c_str());
  CHECK(f.manifest_found);
  CHECK_FALSE(f.manifest_malformed);
  CHECK_EQUAL(2u, f.files);
  CHECK_EQUAL(0u, f.mismatches + f.missing);
  PreflightReport r;
  check_table_crcs(f, r);
  CHECK(r.find(PreflightItem::kTableCrc)->go);

  write_file(dir + "/b.toml", "y = 3\n");  // edited after approval
  f = probe_table_crcs(dir.c_str(), (dir + "/tables.crc").c_str());
  CHECK_EQUAL(1u, f.mismatches);
  STRCMP_EQUAL("b.toml", f.first_bad);
  check_table_crcs(f, r);
  CHECK_FALSE(r.find(PreflightItem::kTableCrc)->go);

  CHECK_EQUAL(0, unlink((dir + "/a.toml").c_str()));
  f = probe_table_crcs(dir.c_str(), (dir + "/tables.crc").c_str());
  CHECK_EQUAL(1u, f.missing);
  STRCMP_EQUAL("a.toml", f.first_bad);
}

TEST(PreflightProbes, TableManifestKnownCrcAndBadInput) {
  // The IEEE CRC-32 of "123456789" is cbf43926 (the same value gzip stores): the manifest
  // written by the packaging script and this check agree on the polynomial and the seed.
  write_file(dir + "/check.toml", "123456789");
  write_file(dir + "/tables.crc", "cbf43926 check.toml\n");
  TableCrcFacts f = probe_table_crcs(dir.c_str(), (dir + "/tables.crc").c_str());
  CHECK_EQUAL(1u, f.files);
  CHECK_EQUAL(0u, f.mismatches);
  write_file(dir + "/tables.crc", "nothex!! check.toml\n");
  f = probe_table_crcs(dir.c_str(), (dir + "/tables.crc").c_str());
  CHECK(f.manifest_malformed);
  f = probe_table_crcs(dir.c_str(), (dir + "/absent.crc").c_str());
  CHECK_FALSE(f.manifest_found);
  PreflightReport r;
  check_table_crcs(f, r);
  CHECK_FALSE(r.find(PreflightItem::kTableCrc)->go);
}

TEST(PreflightProbes, LogDiskWalksUpToAnExistingDirectory) {
  const std::string root = dir + "/not/yet/created";
  DiskFacts f = probe_log_disk(root.c_str(), 0);
  CHECK(f.known);
  PreflightReport r;
  check_log_disk(f, r);
  CHECK(r.find(PreflightItem::kLogDisk)->go);
  f = probe_log_disk(root.c_str(), ~0ull);  // no disk has 16 EiB free
  check_log_disk(f, r);
  CHECK_FALSE(r.find(PreflightItem::kLogDisk)->go);
}

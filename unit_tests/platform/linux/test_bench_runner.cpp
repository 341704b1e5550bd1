// bench_sim's runner against the flight drivers in one process over loopback: pose, IMU and
// camera frames reach the flight side; ATT_CMD and ESC kill reach the world. Then the bench
// goes away and the flight side sees stale pose and a silent CAN bus.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstring>
#include <vector>

#include "bench_runner.hpp"
#include "driver_set.hpp"
#include "wait_until.hpp"

using namespace plat;
using fsw::dev::DevStatus;

namespace {
class FakeWorld final : public BenchWorld {
 public:
  struct Pose final : fsw::dev::PoseSource {
    std::uint64_t t = 0;
    std::uint32_t n = 0;
    bool fresh = false;
    DevStatus poll(fsw::dev::PoseSample& out) override {
      if (!fresh) return DevStatus::kNoData;
      fresh = false;
      out = fsw::dev::PoseSample{};
      out.time_us = t;
      out.frame_number = ++n;
      out.position_m[2] = 1.5;
      return DevStatus::kOk;
    }
  } pose_;
  struct Imu final : fsw::dev::ImuSource {
    bool fresh = false;
    std::size_t drain(fsw::dev::ImuSample* o, std::size_t cap) override {
      if (!fresh || cap == 0) return 0;
      fresh = false;
      o[0] = fsw::dev::ImuSample{};
      o[0].specific_force_mps2[2] = 9.81f;
      return 1;
    }
    std::uint32_t dropped_count() const override { return 0; }
  } imu_;
  struct Cam final : fsw::dev::CameraSource {
    std::uint32_t seq = 0;
    std::uint16_t width() const override { return 64; }
    std::uint16_t height() const override { return 48; }
    DevStatus grab(std::uint8_t* px, std::size_t cap, fsw::dev::CameraFrameMeta& m) override {
      if (seq >= 2) return DevStatus::kNoData;  // two frames are enough
      std::memset(px, 77, 64 * 48);
      m = fsw::dev::CameraFrameMeta{};
      m.sequence = ++seq;
      m.width = 64;
      m.height = 48;
      return DevStatus::kOk;
    }
  } cam_;
  struct Att final : fsw::dev::AttitudeSink {
    fsw::dev::AttitudeCommand last{};
    int n = 0;
    DevStatus send(const fsw::dev::AttitudeCommand& c) override {
      last = c;
      ++n;
      return DevStatus::kOk;
    }
  } att_;
  struct Motor final : fsw::dev::MotorSwitch {
    bool on = false;
    DevStatus arm() override { on = true; return DevStatus::kOk; }
    DevStatus cut() override { on = false; return DevStatus::kOk; }
    bool armed() const override { return on; }
  } motor_;
  void advance_to(std::uint64_t t_us) override {
    pose_.t = t_us;
    pose_.fresh = true;
    imu_.fresh = true;
  }
  fsw::dev::PoseSource& pose() override { return pose_; }
  fsw::dev::ImuSource& imu() override { return imu_; }
  fsw::dev::CameraSource* camera() override { return &cam_; }
  fsw::dev::AttitudeSink& attitude() override { return att_; }
  fsw::dev::MotorSwitch& motor() override { return motor_; }
  bool finished(std::uint64_t) override { return false; }
};

const char* kTable =
    "pose_port = 47180\npose_stale_after_us = 200000\ncan_transport = \"udp\"\ncan_fsw_port = 47181\n"
    "can_bench_port = 47182\ncan_silent_timeout_us = 200000\ncamera_port = 47183\ncamera_width = 64\n"
    "camera_height = 48\ngpio = \"sim\"\n";
}  // namespace

TEST_GROUP(BenchRunner) {};

TEST(BenchRunner, LinksCarryEverythingAndLossOfTheBenchIsDetected) {
  char path[] = "/tmp/bench_ut_XXXXXX";
  const int fd = mkstemp(path);
  CHECK(fd >= 0);
  CHECK(write(fd, kTable, std::strlen(kTable)) == static_cast<ssize_t>(std::strlen(kTable)));
  close(fd);
  DriverConfig cfg;
  std::string err;
  CHECK_TEXT(load_driver_config(path, cfg, err), err.c_str());
  unlink(path);
  // One manual clock for both sides: time moves only when the test says so, so a descheduled
  // test process on a loaded machine can neither open a stale episode nor silence the bus
  // while the bench is "running". Only delivery is real (loopback), and it is waited for.
  ManualClock clock;
  clock.set(1000000);
  DriverSet fsw_side(clock, DriverProfile::kBench);
  CHECK(fsw_side.open(cfg));
  CHECK(fsw_side.report().can_ok);
  fsw::DeviceSet dev = fsw_side.devices();

  FakeWorld world;
  BenchLinkConfig lc;
  lc.fsw_pose = Endpoint::loopback(47180);
  lc.fsw_can = Endpoint::loopback(47181);
  lc.bench_can_port = 47182;
  lc.fsw_camera = Endpoint::loopback(47183);
  BenchRunner bench(world, lc);
  CHECK(bench.open());

  fsw::dev::ImuSample imu[32];
  std::size_t imu_n = 0;
  fsw::dev::PoseSample pose{};
  int pose_ok = 0;
  int frames = 0;
  std::vector<std::uint8_t> px(64 * 48);
  fsw::dev::CameraFrameMeta meta{};
  fsw::dev::AttitudeCommand cmd{};
  cmd.collective_thrust_n = 11.8f;
  for (int i = 0; i < 30; ++i) {
    clock.advance(2000);
    bench.step(clock.now_us());
    // Every step sends a pose: wait for it (bounded) instead of sleeping a fixed time.
    if (test_support::wait_until([&] { return dev.pose->poll(pose) == DevStatus::kOk; })) ++pose_ok;
    imu_n += dev.imu->drain(imu, 32);
    if (bench.counters().camera_frames_sent > static_cast<std::uint32_t>(frames) &&
        test_support::wait_until([&] { return dev.down_camera->grab(px.data(), px.size(), meta) == DevStatus::kOk; })) {
      ++frames;
    }
    CHECK(dev.attitude->send(cmd) == DevStatus::kOk);
    if (i == 5) CHECK(dev.motor->arm() == DevStatus::kOk);
  }
  CHECK(dev.motor->cut() == DevStatus::kOk);
  // The bench reads the flight side's frames on its steps: step until the 30 commands, the
  // arm and the kill have all arrived (bounded), draining the flight side as it goes.
  (void)test_support::wait_until([&] {
    clock.advance(2000);
    bench.step(clock.now_us());
    (void)dev.pose->poll(pose);
    imu_n += dev.imu->drain(imu + 16, 16);
    return bench.counters().att_cmds >= 30 && bench.counters().kills >= 1;
  });
  CHECK_EQUAL(30, pose_ok);
  DOUBLES_EQUAL(1.5, pose.position_m[2], 1e-9);
  CHECK(imu_n > 20);
  DOUBLES_EQUAL(9.81, imu[0].specific_force_mps2[2], 0.002);
  CHECK_EQUAL(2, frames);  // the world renders two frames; both crossed the link
  CHECK_EQUAL(77, px[100]);
  CHECK_EQUAL(30, world.att_.n);
  DOUBLES_EQUAL(11.8, world.att_.last.collective_thrust_n, 0.05);
  CHECK_EQUAL(1u, bench.counters().arms);
  CHECK_EQUAL(1u, bench.counters().kills);
  CHECK_FALSE(world.motor_.on);
  CHECK(fsw_side.can_bus()->state() == CanBusState::kOk);
  CHECK_EQUAL(0u, fsw_side.pose()->counters().stale_events);

  // The bench stops: past the 200 ms stale bound the flight side reports stale pose and a
  // silent bus, exactly one episode.
  clock.advance(300000);
  CHECK(dev.pose->poll(pose) == DevStatus::kStale);
  (void)dev.imu->drain(imu, 32);
  CHECK(fsw_side.can_bus()->state() == CanBusState::kSilent);
  CHECK_EQUAL(1u, fsw_side.pose()->counters().stale_events);
}

TEST(BenchRunner, SocketCanBenchWithoutTheInterfaceFailsToOpen) {
  FakeWorld world;
  BenchLinkConfig lc;
  lc.socketcan = true;
  lc.can_interface = "vcan9";  // this kernel has no CAN at all
  BenchRunner bench(world, lc);
  CHECK_FALSE(bench.open());
}

// The bench's scheduled link cut ([[faults]] link_loss on the bench): while cut, nothing of
// pose, IMU or camera reaches the flight side (it calls the pose stale and the IMU gone), the
// flight side's commands still reach the world; after the restore fresh samples flow again.
TEST(BenchRunner, ACutLinkSendsNothingAndARestoredOneCarriesFreshSamples) {
  const char* table =
      "pose_port = 47190\npose_stale_after_us = 200000\ncan_transport = \"udp\"\ncan_fsw_port = 47191\n"
      "can_bench_port = 47192\ncan_silent_timeout_us = 200000\ncamera_port = 47193\ncamera_width = 64\n"
      "camera_height = 48\ngpio = \"sim\"\n";
  char path[] = "/tmp/bench_ut_XXXXXX";
  const int fd = mkstemp(path);
  CHECK(fd >= 0);
  CHECK(write(fd, table, std::strlen(table)) == static_cast<ssize_t>(std::strlen(table)));
  close(fd);
  DriverConfig cfg;
  std::string err;
  CHECK_TEXT(load_driver_config(path, cfg, err), err.c_str());
  unlink(path);
  ManualClock clock;
  clock.set(1000000);
  DriverSet fsw_side(clock, DriverProfile::kBench);
  CHECK(fsw_side.open(cfg));
  fsw::DeviceSet dev = fsw_side.devices();
  FakeWorld world;
  BenchLinkConfig lc;
  lc.fsw_pose = Endpoint::loopback(47190);
  lc.fsw_can = Endpoint::loopback(47191);
  lc.bench_can_port = 47192;
  lc.fsw_camera = Endpoint::loopback(47193);
  BenchRunner bench(world, lc);
  CHECK(bench.open());
  fsw::dev::PoseSample pose{};
  fsw::dev::ImuSample imu[32];
  clock.advance(2000);
  bench.step(clock.now_us());
  CHECK(test_support::wait_until([&] { return dev.pose->poll(pose) == DevStatus::kOk; }));

  BenchLinkCut cut;
  cut.pose = cut.imu = cut.camera = true;
  bench.set_link_cut(cut);
  const std::uint32_t pose_before = bench.counters().pose_sent;
  const std::uint32_t imu_before = bench.counters().imu_frames_sent;
  const std::uint32_t cam_before = bench.counters().camera_frames_sent;
  fsw::dev::AttitudeCommand cmd{};
  cmd.collective_thrust_n = 10.0f;
  CHECK(dev.attitude->send(cmd) == DevStatus::kOk);
  // 150 steps of 2 ms (0.3 s, past the 200 ms bounds) with the link cut; the command still
  // reaches the world (the bench reads fsw's frames whatever is cut).
  std::size_t imu_during_cut = 0;
  for (int i = 0; i < 150; ++i) {
    clock.advance(2000);
    bench.step(clock.now_us());
    const std::size_t n = dev.imu->drain(imu, 32);
    if (i >= 10) imu_during_cut += n;  // frames sent before the cut may still be in flight
  }
  (void)test_support::wait_until([&] {
    bench.step(clock.now_us());
    return world.att_.n >= 1;
  });
  CHECK_EQUAL(1, world.att_.n);
  CHECK_EQUAL(pose_before, bench.counters().pose_sent);
  CHECK_EQUAL(imu_before, bench.counters().imu_frames_sent);
  CHECK_EQUAL(cam_before, bench.counters().camera_frames_sent);
  CHECK(bench.counters().pose_withheld >= 150);
  CHECK(bench.counters().imu_samples_withheld >= 150);
  CHECK(bench.counters().camera_frames_withheld >= 1);
  CHECK_EQUAL(1u, bench.counters().link_cuts);
  CHECK_EQUAL(0u, imu_during_cut);
  CHECK(dev.pose->poll(pose) == DevStatus::kStale);

  bench.set_link_cut(BenchLinkCut{});
  CHECK_EQUAL(1u, bench.counters().link_restores);
  const std::uint64_t restored_us = clock.now_us();
  clock.advance(2000);
  bench.step(clock.now_us());
  CHECK(test_support::wait_until([&] { return dev.pose->poll(pose) == DevStatus::kOk; }));
  CHECK(pose.time_us > restored_us);  // a fresh sample, not one held back during the cut
  CHECK(bench.counters().pose_sent > pose_before);
}

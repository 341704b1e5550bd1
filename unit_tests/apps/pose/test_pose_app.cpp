// pose app shell: a table activated from the ground (EXEC.TABLE_LOAD/ACTIVATE stage it and
// release it; the app swaps it in at the start of its next cycle) changes the gates the
// vehicle state is judged by, keeps the state it has, and an invalid table never reaches it.
#include <CppUTest/TestHarness.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"
#include "fsw/table.hpp"
#include "pose_app.hpp"

namespace {
std::string tmpdir() {
  char t[] = "/tmp/pose_app_XXXXXX";
  const char* d = mkdtemp(t);
  return d ? d : "/tmp";
}

std::string table_text(long stale_us, double max_speed_mps) {
  return "stale_timeout_us = " + std::to_string(stale_us) + "\nmax_speed_mps = " + std::to_string(max_speed_mps) +
         "\njump_margin_m = 0.05\nmax_rate_radps = 10.0\njump_margin_rad = 0.1\nreacquire_count = 5\n"
         "velocity_tau_s = 0.03\nquat_norm_tol = 0.05\nhk_period_us = 1000000\n";
}

// A mocap stream the test feeds by hand: one sample per call of give().
struct Source final : fsw::dev::PoseSource {
  bool fresh = false;
  fsw::dev::PoseSample s{};
  void give(std::uint64_t t_us, double x_m) {
    s = fsw::dev::PoseSample{};
    s.time_us = t_us;
    s.frame_number = static_cast<std::uint32_t>(t_us / 10000);
    s.position_m[0] = x_m;
    s.position_m[2] = 1.0;
    fresh = true;
  }
  fsw::dev::DevStatus poll(fsw::dev::PoseSample& out) override {
    if (!fresh) return fsw::dev::DevStatus::kNoData;
    fresh = false;
    out = s;
    return fsw::dev::DevStatus::kOk;
  }
};

struct Rig {
  std::string dir = tmpdir();
  fsw::LockstepClock clock{0};
  std::unique_ptr<fsw::SoftwareBus> sb{new fsw::SoftwareBus()};
  std::unique_ptr<fsw::EventService> events;
  fsw::EventCapture capture;
  fsw::AppContext ctx;
  Source src;
  fsw::TableRegistry tables;
  std::unique_ptr<fsw::TableRegistrationScope> scope{new fsw::TableRegistrationScope(tables, "pose")};
  pose::PoseApp app;
  fsw::Table* table = nullptr;

  Rig() {
    scope.reset();
    fsw::EventConfig ec;
    ec.console = false;
    ec.burst = 100;
    events.reset(new fsw::EventService(sb.get(), &clock, ec));
    events->add_sink(&capture);
    ctx.sb = sb.get();
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.tables_dir = dir.c_str();
    ctx.devices.pose = &src;
    std::ofstream(dir + "/pose.toml") << table_text(50000, 6.0);
    app.attach(ctx);
    CHECK(app.init(ctx) == fsw::Status::kOk);
    CHECK_EQUAL(1u, tables.size());
    table = tables.table_at(0);
  }
  ~Rig() { CHECK_EQUAL(0, std::system(("rm -rf '" + dir + "'").c_str())); }

  // One 100 Hz cycle at t_us, with a sample taken then (or none).
  void cycle(std::uint64_t t_us, bool sample, double x_m = 0.0) {
    clock.advance_to(t_us);
    if (sample) src.give(t_us, x_m);
    app.cycle(t_us);
  }
  fsw::TableStatus ground_load(const std::string& text) {
    std::ofstream(dir + "/ground.toml") << text;
    const fsw::TableStatus st = table->stage((dir + "/ground.toml").c_str(), events.get(), "pose");
    if (st == fsw::TableStatus::kOk) CHECK_TRUE(table->request_activate());
    return st;
  }
};
}  // namespace

TEST_GROUP(PoseApp) {};

TEST(PoseApp, GroundTableTakesEffectAtTheNextCycleAndKeepsTheState) {
  Rig r;
  std::uint64_t t = 0;
  for (int i = 0; i < 10; ++i) r.cycle(t += 10000, true);
  CHECK_TRUE(r.app.monitor().state().valid);
  const std::uint32_t accepted = r.app.monitor().counters().accepted;
  const std::uint32_t crc0 = r.table->crc();

  // Longer stale bound from the ground: a 100 ms mocap gap no longer makes the state stale.
  CHECK(r.ground_load(table_text(200000, 6.0)) == fsw::TableStatus::kOk);
  CHECK_TRUE(r.table->pending());
  r.cycle(t += 10000, true);
  CHECK_FALSE(r.table->pending());
  CHECK(r.table->crc() != crc0);
  CHECK_EQUAL(200000u, r.app.params().stale_timeout_us);
  CHECK_TRUE(r.capture.contains("table activated"));
  CHECK_EQUAL(1u, r.capture.count_id(fsw::kEvtTableActivated, "pose"));
  CHECK_TRUE(r.app.monitor().state().valid);                         // not re-seeded
  CHECK_EQUAL(accepted + 1, r.app.monitor().counters().accepted);  // counters kept
  for (int i = 0; i < 10; ++i) r.cycle(t += 10000, false);           // 100 ms without a sample
  CHECK_TRUE(r.app.monitor().state().valid);
  CHECK_EQUAL(0u, r.capture.count_id(pose::kEvPoseStale, "pose"));

  // Back to 50 ms: the same gap is stale again, with its event.
  r.cycle(t += 10000, true);
  CHECK(r.ground_load(table_text(50000, 6.0)) == fsw::TableStatus::kOk);
  for (int i = 0; i < 10; ++i) r.cycle(t += 10000, false);
  CHECK_FALSE(r.app.monitor().state().valid);
  CHECK_EQUAL(1u, r.capture.count_id(pose::kEvPoseStale, "pose"));
}

TEST(PoseApp, ANewJumpGateJudgesTheNextSample) {
  Rig r;
  std::uint64_t t = 0;
  for (int i = 0; i < 5; ++i) r.cycle(t += 10000, true, 0.0);
  // 0.2 m in 10 ms: beyond the 6 m/s gate (0.06 m + 0.05 m margin).
  r.cycle(t += 10000, true, 0.20);
  CHECK_EQUAL(1u, r.app.monitor().counters().rejected_jump);
  CHECK(r.ground_load(table_text(50000, 20.0)) == fsw::TableStatus::kOk);
  // 0.3 m from the last accepted sample in 20 ms: outside 6 m/s (0.17 m), inside 20 m/s (0.45 m).
  r.cycle(t += 10000, true, 0.30);
  CHECK_EQUAL(1u, r.app.monitor().counters().rejected_jump);
  DOUBLES_EQUAL(0.3, r.app.monitor().state().position_m[0], 1e-9);
}

TEST(PoseApp, AnInvalidGroundTableIsRefusedAndTheActiveOneStays) {
  Rig r;
  const std::uint32_t crc0 = r.table->crc();
  // Breaks the cross rule (stale bound under two 100 Hz samples) and a range.
  CHECK(r.ground_load(table_text(10000, 6.0)) == fsw::TableStatus::kRuleFailed);
  CHECK(r.ground_load(table_text(50000, 99.0)) == fsw::TableStatus::kOutOfRange);
  CHECK_FALSE(r.table->pending());
  CHECK_EQUAL(2u, r.table->reject_count());
  r.cycle(10000, true);
  CHECK_EQUAL(crc0, r.table->crc());
  CHECK_EQUAL(50000u, r.app.params().stale_timeout_us);
  CHECK_EQUAL(0u, r.capture.count_id(fsw::kEvtTableActivated, "pose"));
  CHECK_TRUE(r.capture.contains("stale_timeout_us"));
}

// ---- the onboard sources ------------------------------------------------------------------

namespace {

constexpr double kG_mps2 = 9.80665;

// Counts polls: in the onboard mode nobody may read the mocap stream.
struct CountingPose final : fsw::dev::PoseSource {
  int polls = 0;
  fsw::dev::PoseSample s{};
  bool fresh = false;
  fsw::dev::DevStatus poll(fsw::dev::PoseSample& out) override {
    ++polls;
    if (!fresh) return fsw::dev::DevStatus::kNoData;
    fresh = false;
    out = s;
    return fsw::dev::DevStatus::kOk;
  }
};

// A vehicle standing still at height_m over the floor: 1 kHz IMU, 50 Hz range and baro.
struct StillWorld final : fsw::dev::ImuSource, fsw::dev::RangeSource, fsw::dev::BaroSource {
  double height_m = 0.05;
  std::uint64_t produced_us = 0, now_us = 0;
  bool imu_alive = true;
  std::size_t drain(fsw::dev::ImuSample* out, std::size_t cap) override {
    std::size_t n = 0;
    while (produced_us + 1000 <= now_us && n < cap) {
      produced_us += 1000;
      if (!imu_alive) continue;
      fsw::dev::ImuSample& s = out[n++];
      s = fsw::dev::ImuSample{};
      s.time_us = produced_us;
      s.has_gyro = true;
      s.specific_force_mps2[2] = static_cast<float>(kG_mps2);
    }
    return n;
  }
  std::uint32_t dropped_count() const override { return 0; }
  std::uint64_t last_range_us = 0, last_baro_us = 0;
  fsw::dev::DevStatus poll(fsw::dev::RangeSample& out) override {
    if (now_us < last_range_us + 20000) return fsw::dev::DevStatus::kNoData;
    last_range_us = now_us - now_us % 20000;
    out.time_us = last_range_us;
    out.in_range = true;
    out.range_m = static_cast<float>(height_m);
    return fsw::dev::DevStatus::kOk;
  }
  fsw::dev::DevStatus poll(fsw::dev::BaroSample& out) override {
    if (now_us < last_baro_us + 20000) return fsw::dev::DevStatus::kNoData;
    last_baro_us = now_us - now_us % 20000;
    out.time_us = last_baro_us;
    out.altitude_m = static_cast<float>(250.0 + height_m);
    return fsw::dev::DevStatus::kOk;
  }
};

struct OnboardRig {
  std::string dir = tmpdir();
  fsw::LockstepClock clock{0};
  std::unique_ptr<fsw::SoftwareBus> sb{new fsw::SoftwareBus()};
  std::unique_ptr<fsw::EventService> events;
  fsw::EventCapture capture;
  fsw::AppContext ctx;
  CountingPose mocap;
  StillWorld world;
  fsw::TableRegistry tables;
  std::unique_ptr<fsw::TableRegistrationScope> scope{new fsw::TableRegistrationScope(tables, "pose")};
  pose::PoseApp app;
  fsw::PipeId pipe = fsw::kInvalidPipe;
  pose::VehicleStatePkt last_state{};
  pose::PoseNavPkt last_nav{};
  int states = 0, navs = 0;

  explicit OnboardRig(const std::string& extra, bool with_devices = true) {
    scope.reset();
    fsw::EventConfig ec;
    ec.console = false;
    ec.burst = 100;
    events.reset(new fsw::EventService(sb.get(), &clock, ec));
    events->add_sink(&capture);
    ctx.sb = sb.get();
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.tables_dir = dir.c_str();
    ctx.devices.pose = &mocap;
    if (with_devices) {
      ctx.devices.nav_imu = &world;
      ctx.devices.range = &world;
      ctx.devices.baro = &world;
    }
    std::ofstream(dir + "/pose.toml") << "source = \"onboard\"\n" << extra;
    CHECK(sb->create_pipe("test", 64, pipe) == fsw::SbStatus::kOk);
    CHECK(sb->subscribe(pipe, pose::kPoseStateMid, 64) == fsw::SbStatus::kOk);
    CHECK(sb->subscribe(pipe, pose::kPoseNavMid, 64) == fsw::SbStatus::kOk);
    app.attach(ctx);
    CHECK(app.init(ctx) == fsw::Status::kOk);
  }
  ~OnboardRig() { CHECK_EQUAL(0, std::system(("rm -rf '" + dir + "'").c_str())); }

  void run_until(std::uint64_t end_us) {
    for (std::uint64_t t = world.now_us + 10000; t <= end_us; t += 10000) {
      clock.advance_to(t);
      world.now_us = t;
      app.cycle(t);
      drain();
    }
  }
  void drain() {
    std::uint8_t buf[1024];
    std::size_t len = 0;
    while (sb->receive(pipe, buf, sizeof buf, len) == fsw::SbStatus::kOk) {
      const fsw::MsgId mid = fsw::get_msg_id(buf);
      if (mid == pose::kPoseStateMid && len == sizeof last_state) {
        std::memcpy(&last_state, buf, len);
        ++states;
      } else if (mid == pose::kPoseNavMid && len == sizeof last_nav) {
        std::memcpy(&last_nav, buf, len);
        ++navs;
      }
    }
  }
  bool flag(std::uint32_t bit) const { return (last_state.flags & bit) != 0; }
};

}  // namespace

TEST_GROUP(PoseAppOnboard) {};

TEST(PoseAppOnboard, NoMocapSampleIsReadAndTheHeightComesFromTheRangeSensor) {
  OnboardRig r("max_horizontal_sigma_m = 5.0\n");
  r.world.height_m = 0.8;
  r.run_until(2000000);
  CHECK_EQUAL(0, r.mocap.polls);
  CHECK(r.states > 100);
  CHECK(r.flag(pose::kFlagOnboard));
  CHECK(r.flag(pose::kFlagValid));
  DOUBLES_EQUAL(0.8, r.last_state.position_m[2], 0.005);
  DOUBLES_EQUAL(1.0, r.last_state.quat_wxyz[0], 1e-3);
  // The health packet at 10 Hz, with every stream used and none rejected once levelled.
  CHECK(r.navs >= 19 && r.navs <= 21);
  CHECK(r.last_nav.status & pose::kNavVerticalValid);
  CHECK(r.last_nav.range_used > 80);  // 50 Hz for 2 s, less the levelling time
  CHECK(r.last_nav.baro_used > 80);
  CHECK(r.last_nav.imu_used > 1800);
  CHECK_EQUAL(0u, r.last_nav.imu_rejected);
  DOUBLES_EQUAL(250.0, r.last_nav.baro_bias_m, 0.01);
  CHECK(r.last_nav.range_age_us <= 20000);
}

TEST(PoseAppOnboard, WithoutAHorizontalSourceTheDriftBoundEndsTheValidity) {
  OnboardRig r("");  // the default bound: 0.1 m horizontal sigma
  r.run_until(1000000);
  CHECK(r.flag(pose::kFlagValid));
  r.run_until(60000000);
  CHECK_FALSE(r.flag(pose::kFlagValid));  // autonomy and control take their pose-loss path
  CHECK(r.flag(pose::kFlagDriftBound));
  CHECK_EQUAL(1u, r.capture.count_id(pose::kEvPoseDriftBound, "pose"));
  CHECK(r.last_nav.status & pose::kNavVerticalValid);  // the height is still good
  CHECK_FALSE(r.last_nav.status & pose::kNavHorizontalValid);
}

TEST(PoseAppOnboard, ASilentImuMakesTheStateStaleAndInvalid) {
  OnboardRig r("max_horizontal_sigma_m = 5.0\n");
  r.run_until(1000000);
  CHECK(r.flag(pose::kFlagValid));
  r.world.imu_alive = false;
  r.run_until(1200000);
  CHECK_FALSE(r.flag(pose::kFlagValid));
  CHECK(r.flag(pose::kFlagStale));
  CHECK(r.capture.count_id(pose::kEvPoseNavDevice, "pose") >= 1);
}

TEST(PoseAppOnboard, MissingDevicesAreReportedAndTheStateNeverValid) {
  OnboardRig r("max_horizontal_sigma_m = 5.0\n", false);
  r.run_until(1000000);
  CHECK_EQUAL(1u, r.capture.count_id(pose::kEvPoseNavDevice, "pose"));
  CHECK_FALSE(r.flag(pose::kFlagValid));
  CHECK_EQUAL(0, r.mocap.polls);
}

TEST(PoseAppOnboard, AnUnknownSourceIsRefused) {
  const std::string dir = tmpdir();
  fsw::Table t(pose::kPoseTableSchema);
  std::ofstream(dir + "/pose.toml") << "source = \"gps_rtk\"\n";
  const fsw::TableStatus st = t.load((dir + "/pose.toml").c_str(), nullptr, "pose");
  CHECK_EQUAL(static_cast<int>(fsw::TableStatus::kRuleFailed), static_cast<int>(st));
  CHECK_EQUAL(0, std::system(("rm -rf '" + dir + "'").c_str()));
}

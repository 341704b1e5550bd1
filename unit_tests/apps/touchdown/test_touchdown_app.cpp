// touchdown app shell on a real bus: arming from AUTONOMY.STATUS, motor cut on contact,
// nothing when disarmed, command length checks.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "app_bus_rig.hpp"
#include "msg/autonomy_msgs.hpp"
#include "msg/pose_msgs.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"
#include "fsw/table.hpp"
#include "touchdown_app.hpp"

namespace {
class FakeImu : public fsw::dev::ImuSource {
 public:
  fsw::dev::ImuSample q[256];
  std::size_t n = 0;
  void push(std::uint64_t t_us, float fz) {
    if (n < 256) {
      q[n] = fsw::dev::ImuSample{};
      q[n].time_us = t_us;
      q[n].specific_force_mps2[2] = fz;
      ++n;
    }
  }
  std::size_t drain(fsw::dev::ImuSample* out, std::size_t cap) override {
    const std::size_t k = n < cap ? n : cap;
    for (std::size_t i = 0; i < k; ++i) out[i] = q[i];
    n = 0;
    return k;
  }
  std::uint32_t dropped_count() const override { return 0; }
};
class FakeMotor : public fsw::dev::MotorSwitch {
 public:
  bool on = true;
  int cuts = 0;
  fsw::dev::DevStatus arm() override { on = true; return fsw::dev::DevStatus::kOk; }
  fsw::dev::DevStatus cut() override { on = false; ++cuts; return fsw::dev::DevStatus::kOk; }
  bool armed() const override { return on; }
};
}  // namespace

TEST_GROUP_BASE(TouchdownApp, test_support::AppBusRig) {
  FakeImu imu;
  FakeMotor motor;
  fsw::TableRegistry tables;
  touchdown::TouchdownApp* app = nullptr;
  fsw::PipeId out_pipe = fsw::kInvalidPipe;
  std::uint64_t t_us = 0;

  void setup() override {
    open_bus();
    ctx.tables_dir = "tables";
    ctx.devices.imu = &imu;
    ctx.devices.motor = &motor;
    {
      fsw::TableRegistrationScope scope(tables, "touchdown");  // as the executive does
      app = new touchdown::TouchdownApp();
    }
    app->attach(ctx);
    CHECK(app->init(ctx) == fsw::Status::kOk);
    sb->create_pipe("T_OUT", 8, out_pipe);
    sb->subscribe_latest(out_pipe, touchdown::kTouchdownStatusMid);
  }
  void teardown() override {
    delete app;
    close_bus();
  }
  void publish_arming(bool armed, double setpoint_z_m = 0.0) {
    autonomy::AutonomyStatusPkt s{};
    fsw::init_tlm(s, autonomy::kAutonomyStatusMid);
    s.flags = autonomy::kStMotorsEnabled | (armed ? autonomy::kStTouchdownArmed : 0);
    s.setpoint_m[2] = setpoint_z_m;
    sb->publish(&s, sizeof s);
  }
  void publish_pose(double z_m) {
    pose::VehicleStatePkt p{};
    fsw::init_tlm(p, pose::kPoseStateMid);
    p.time_us = t_us;
    p.position_m[2] = z_m;
    p.flags = pose::kFlagValid | pose::kFlagVelocityValid;
    sb->publish(&p, sizeof p);
  }
  // One 200 Hz cycle with no IMU sample.
  void silent_cycle() {
    t_us += 5000;
    clock.advance_to(t_us);
    app->cycle(t_us);
  }
  // One 200 Hz cycle with five 1 kHz samples of body-z specific force fz.
  void cycle(float fz) {
    for (int i = 0; i < 5; ++i) {
      t_us += 1000;
      imu.push(t_us, fz);
    }
    clock.advance_to(t_us);
    app->cycle(t_us);
  }
  touchdown::TouchdownStatusPkt status() {
    touchdown::TouchdownStatusPkt p{};
    std::size_t len = 0;
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    if (sb->receive(out_pipe, buf, sizeof buf, len) == fsw::SbStatus::kOk) std::memcpy(&p, buf, sizeof p);
    return p;
  }
};

TEST(TouchdownApp, ContactWhileArmedCutsMotorsWithinOneCycle) {
  publish_arming(true);
  for (int k = 0; k < 20; ++k) cycle(1.5f);  // final drop: low thrust
  CHECK(motor.on);
  cycle(25.0f);  // contact impulse
  cycle(12.0f);
  CHECK_FALSE(motor.on);
  CHECK_EQUAL(1, motor.cuts);
  const auto st = status();
  CHECK_EQUAL(1, st.fired);
  CHECK_EQUAL(1, st.motor_cut);
  CHECK(cap.count_id(touchdown::kEvTdDetected) == 1);
}

TEST(TouchdownApp, SameImpulseWhileDisarmedDoesNothing) {
  publish_arming(false);
  for (int k = 0; k < 20; ++k) cycle(1.5f);
  cycle(25.0f);
  cycle(12.0f);
  CHECK(motor.on);
  CHECK_EQUAL(0, status().fired);
}

TEST(TouchdownApp, SilentImuWhileArmedRaisesEvent) {
  publish_arming(true);
  for (int k = 0; k < 6; ++k) {
    t_us += 5000;
    clock.advance_to(t_us);
    app->cycle(t_us);
  }
  CHECK(cap.count_id(touchdown::kEvTdNoImu) >= 1);
}

TEST(TouchdownApp, ShortCommandRejectedNoopCounted) {
  touchdown::TouchdownNoArgCmd c{};
  fsw::init_cmd(c, touchdown::kTouchdownCmdMid, touchdown::kFcNoop);
  CHECK(app->dispatch_command(&c, sizeof c));
  CHECK_EQUAL(1, app->cmd_count());
  CHECK_FALSE(app->dispatch_command(&c, 5));  // shorter than a command header
  CHECK_EQUAL(1, app->cmd_error_count());
}

// A ground-activated table waits while the monitor is armed (mid-descent) and is taken at the
// first disarmed cycle.
TEST(TouchdownApp, GroundTableActivationWaitsUntilDisarmed) {
  const int idx = tables.find("touchdown");
  CHECK(idx >= 0);
  fsw::Table* t = tables.table_at(static_cast<std::size_t>(idx));
  const std::uint32_t crc_before = t->crc();
  char path[] = "/tmp/td_table_XXXXXX.toml";
  const int fd = mkstemps(path, 5);
  CHECK(fd >= 0);
  std::FILE* f = fdopen(fd, "w");
  std::fputs("impulse_mps2 = 7.0\njerk_mps3 = 900.0\njerk_window = 3\npersistence = 4\n"
             "baseline_tau_s = 0.15\nmin_armed_samples = 10\nmax_dt_s = 0.02\nimu_silent_cycles = 4\n"
             "hk_period_us = 1000000\n", f);
  std::fclose(f);
  publish_arming(true);
  cycle(9.8f);  // armed from here on
  CHECK(t->stage(path) == fsw::TableStatus::kOk);
  CHECK_TRUE(t->request_activate());
  for (int k = 0; k < 5; ++k) cycle(9.8f);
  CHECK_EQUAL(crc_before, t->crc());  // armed: not swapped under the descent
  publish_arming(false);
  cycle(9.8f);  // disarms this cycle
  cycle(9.8f);  // first disarmed cycle: safe point
  CHECK(t->crc() != crc_before);
  CHECK_TRUE(cap.contains("table activated"));
  std::remove(path);
}

TEST(TouchdownApp, WithTheImuSilentAVehicleHeldUpWhileCommandedBelowIsCutByPose) {
  int cycles = 0;
  touchdown::TouchdownStatusPkt st{};
  while (motor.on && cycles < 1000) {
    publish_arming(true, -0.3);  // final descent: commanded below the platform top
    publish_pose(0.19);          // resting on it
    silent_cycle();
    st = status();
    ++cycles;
  }
  CHECK_FALSE(motor.on);
  CHECK_EQUAL(1, st.imu_silent);
  CHECK_EQUAL(1, st.fired);
  CHECK(cycles >= 200 && cycles <= 210);  // 1 s still (pose_contact_still_s) after the IMU went silent
  CHECK(cap.count_id(touchdown::kEvTdPoseContact) == 1);
  // Reported as fired until disarmed (autonomy reads it at 20 Hz).
  for (int k = 0; k < 10; ++k) {
    publish_arming(true, -0.3);
    silent_cycle();
    CHECK_EQUAL(1, status().fired);
  }
}

TEST(TouchdownApp, WithTheImuSilentAHoverAtTheSetpointIsNeverCut) {
  for (int k = 0; k < 1000; ++k) {
    publish_arming(true, 1.0);
    publish_pose(1.0);
    silent_cycle();
  }
  CHECK(motor.on);
  CHECK_EQUAL(0, status().fired);
}

TEST(TouchdownApp, AContactWhoseImpulseWasMissedIsStillCutByPose) {
  int cycles = 0;
  while (motor.on && cycles < 1000) {
    publish_arming(true, -0.3);
    publish_pose(0.19);
    cycle(9.8f);  // resting, IMU live, no impulse (e.g. clipped by a saturated accelerometer)
    ++cycles;
  }
  CHECK_FALSE(motor.on);
  CHECK(cycles >= 200 && cycles <= 202);
  CHECK_EQUAL(0, status().imu_silent);
  CHECK(cap.contains("contact seen by pose (no impulse seen)"));
}

TEST(TouchdownApp, AnImpulseDetectionLeavesThePoseBackupOut) {
  publish_arming(true, -0.3);
  for (int k = 0; k < 20; ++k) cycle(1.5f);
  cycle(25.0f);
  cycle(12.0f);
  CHECK_FALSE(motor.on);
  for (int k = 0; k < 400; ++k) {
    publish_arming(true, -0.3);
    publish_pose(0.19);
    cycle(9.8f);
  }
  CHECK_EQUAL(1, motor.cuts);
  CHECK(cap.count_id(touchdown::kEvTdPoseContact) == 0);
  CHECK(cap.count_id(touchdown::kEvTdDetected) == 1);
}

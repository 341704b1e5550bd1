// The control app shell on the standard base: a ground table that changes ki while the
// integrator carries a steady offset is taken bumplessly (the integral is rescaled).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "msg/autonomy_msgs.hpp"
#include "msg/pose_msgs.hpp"
#include "control_app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"

namespace {
struct Rig {
  fsw::SoftwareBus sb;
  fsw::LockstepClock clock{0};
  std::unique_ptr<fsw::EventService> events;
  fsw::EventCapture capture;
  fsw::AppContext ctx;
  control::ControlApp app;
  fsw::PipeId out = fsw::kInvalidPipe;
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];

  Rig() {
    fsw::EventConfig cfg;
    cfg.console = false;
    events.reset(new fsw::EventService(&sb, &clock, cfg));
    events->add_sink(&capture);
    ctx.sb = &sb;
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.tables_dir = "tables";
    app.attach(ctx);
    CHECK(fsw::Status::kOk == app.init(ctx));
    CHECK(fsw::SbStatus::kOk == sb.create_pipe("TEST_OUT", 4, out));
    CHECK(fsw::SbStatus::kOk == sb.subscribe_latest(out, control::kControlOutputMid));
  }
  // The vehicle held 0.1 m short of the setpoint in x (e.g. against a steady push), hovering.
  void cycle(std::uint64_t t_us) {
    pose::VehicleStatePkt p{};
    fsw::init_tlm(p, pose::kPoseStateMid);
    p.time_us = t_us;
    p.position_m[0] = -0.1;
    p.position_m[2] = 1.0;
    p.quat_wxyz[0] = 1.0;
    p.flags = pose::kFlagValid | pose::kFlagVelocityValid;
    CHECK(fsw::SbStatus::kOk == sb.publish(&p, sizeof p));
    autonomy::AutonomyStatusPkt s{};
    fsw::init_tlm(s, autonomy::kAutonomyStatusMid);
    s.flags = autonomy::kStMotorsEnabled | autonomy::kStControlActive;
    s.setpoint_m[2] = 1.0;
    CHECK(fsw::SbStatus::kOk == sb.publish(&s, sizeof s));
    clock.advance_to(t_us);
    app.cycle(t_us);
  }
  double integrator_x() {
    std::size_t len = 0;
    control::ControlOutputPkt o{};
    if (sb.receive(out, rx, sizeof rx, len) == fsw::SbStatus::kOk && len == sizeof o) std::memcpy(&o, rx, sizeof o);
    CHECK_EQUAL(static_cast<unsigned>(control::OutputMode::kPosition), o.mode);
    return o.integrator_mps2[0];
  }
};
}  // namespace

TEST_GROUP(ControlApp) {};

TEST(ControlApp, AGroundTableDoublingKiKeepsTheIntegratorsPush) {
  Rig r;
  std::uint64_t t = 0;
  for (int k = 0; k < 400; ++k) r.cycle(t += 10000);  // 4 s: the slew settles, the integral builds
  const double before = r.integrator_x();
  CHECK(before > 0.1);
  DOUBLES_EQUAL(0.6, r.app.params().ki_xy, 0);
  // EXEC.TABLE_LOAD + TABLE_ACTIVATE of a table that differs only in ki_xy.
  const char* file = "/tmp/control_app_test_ki.toml";
  std::FILE* f = std::fopen(file, "w");
  CHECK(f != nullptr);
  std::fputs("ki_xy = 1.2\n", f);
  std::fclose(f);
  fsw::Table& table = const_cast<fsw::Table&>(r.app.table());
  CHECK(fsw::TableStatus::kOk == table.stage(file, r.events.get(), "control"));
  CHECK_TRUE(table.request_activate());
  std::remove(file);
  r.cycle(t += 10000);
  DOUBLES_EQUAL(1.2, r.app.params().ki_xy, 0);
  CHECK_EQUAL(1u, r.capture.count_id(fsw::kEvtTableActivated, "control"));
  // One cycle of integration at the new gain on top of the same push, not twice the push.
  const double after = r.integrator_x();
  DOUBLES_EQUAL(before, after, 0.02 * before);
}

// ---- blind descent: pose lost or stale, autonomy silent ----
namespace {
class FakeMotor final : public fsw::dev::MotorSwitch {
 public:
  fsw::dev::DevStatus arm() override {
    armed_ = true;
    ++arms;
    return fsw::dev::DevStatus::kOk;
  }
  fsw::dev::DevStatus cut() override {
    armed_ = false;
    ++cuts;
    return fsw::dev::DevStatus::kOk;
  }
  bool armed() const override { return armed_; }
  int arms = 0, cuts = 0;

 private:
  bool armed_ = false;
};

class FakeSink final : public fsw::dev::AttitudeSink {
 public:
  fsw::dev::DevStatus send(const fsw::dev::AttitudeCommand&) override { return refuse ? fsw::dev::DevStatus::kError : fsw::dev::DevStatus::kOk; }
  bool refuse = false;
};

struct Flight {
  fsw::SoftwareBus sb;
  fsw::LockstepClock clock{0};
  std::unique_ptr<fsw::EventService> events;
  fsw::EventCapture capture;
  fsw::AppContext ctx;
  FakeMotor motor;
  FakeSink sink;
  control::ControlApp app;
  fsw::PipeId out = fsw::kInvalidPipe;
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::uint64_t t_us = 0;
  control::ControlOutputPkt last{};

  Flight() {
    fsw::EventConfig cfg;
    cfg.console = false;
    events.reset(new fsw::EventService(&sb, &clock, cfg));
    events->add_sink(&capture);
    ctx.sb = &sb;
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.tables_dir = "tables";
    ctx.devices.motor = &motor;
    ctx.devices.attitude = &sink;
    app.attach(ctx);
    CHECK(fsw::Status::kOk == app.init(ctx));
    CHECK(fsw::SbStatus::kOk == sb.create_pipe("TEST_OUT", 4, out));
    CHECK(fsw::SbStatus::kOk == sb.subscribe_latest(out, control::kControlOutputMid));
  }
  void pose(double z_m, bool valid) {
    pose::VehicleStatePkt p{};
    fsw::init_tlm(p, pose::kPoseStateMid);
    p.time_us = t_us;
    p.position_m[2] = z_m;
    p.quat_wxyz[0] = 1.0;
    p.flags = valid ? (pose::kFlagValid | pose::kFlagVelocityValid) : pose::kFlagStale;
    CHECK(fsw::SbStatus::kOk == sb.publish(&p, sizeof p));
  }
  void status(std::uint32_t flags) {
    autonomy::AutonomyStatusPkt s{};
    fsw::init_tlm(s, autonomy::kAutonomyStatusMid);
    s.flags = flags;
    s.setpoint_m[2] = 1.5;
    CHECK(fsw::SbStatus::kOk == sb.publish(&s, sizeof s));
  }
  // One 100 Hz cycle; what the test gives is published first (nothing = nothing arrives).
  control::OutputMode cycle() {
    t_us += 10000;
    clock.advance_to(t_us);
    app.cycle(t_us);
    std::size_t len = 0;
    if (sb.receive(out, rx, sizeof rx, len) == fsw::SbStatus::kOk && len == sizeof last) std::memcpy(&last, rx, sizeof last);
    return static_cast<control::OutputMode>(last.mode);
  }
  static constexpr std::uint32_t kFlying = autonomy::kStMotorsEnabled | autonomy::kStControlActive;
  // Armed on the ground at z = 0, then 3 s hovering at 1.5 m.
  void take_off() {
    const int arms = motor.arms;
    pose(0.0, true);
    status(kFlying);
    CHECK(control::OutputMode::kPosition == cycle());
    CHECK_EQUAL(arms + 1, motor.arms);
    for (int k = 0; k < 300; ++k) {
      pose(1.5, true);
      status(kFlying);
      cycle();
    }
  }
};
}  // namespace

TEST_GROUP(ControlBlindDescent) {};

TEST(ControlBlindDescent, PoseInvalidDescendsBlindAndCutsAtTheStatedBound) {
  Flight f;
  f.take_off();
  const std::size_t before = f.capture.count_id(control::kEvCtlBlind, "control");
  // Pose goes invalid; autonomy (not yet past its own timeout) still says "position".
  int blind_cycles = 0;
  control::OutputMode m = control::OutputMode::kPosition;
  for (int k = 0; k < 2000 && m != control::OutputMode::kCut; ++k) {
    f.pose(1.5, false);
    f.status(Flight::kFlying);
    m = f.cycle();
    if (m == control::OutputMode::kBlind) {
      ++blind_cycles;
      CHECK(f.last.thrust_n < f.app.controller().hover_thrust_n());
      DOUBLES_EQUAL(0.0, f.last.roll_rad, 0);
      DOUBLES_EQUAL(0.0, f.last.pitch_rad, 0);
    }
  }
  CHECK_EQUAL(before + 1, f.capture.count_id(control::kEvCtlBlind, "control"));
  CHECK_TRUE(f.capture.contains("blind descent (pose not valid): cut within 5.6 s = 1.50 m above take-off / 0.50 m/s"));
  // Bound: 1.5 m / 0.5 m/s + entry (0.5 m/s at 0.08 g = 0.64 s) + 2 s margin = 5.64 s.
  const double bound_s = 1.5 / 0.5 + 0.5 / (0.08 * 9.80665) + 2.0;
  DOUBLES_EQUAL(bound_s, f.app.blind().bound_s(), 1e-9);
  CHECK(control::OutputMode::kCut == m);
  CHECK(std::abs(blind_cycles - static_cast<int>(bound_s * 100)) <= 1);
  CHECK_FALSE(f.motor.armed());
  CHECK_EQUAL(1, f.motor.cuts);
  CHECK_EQUAL(1u, f.capture.count_id(control::kEvCtlBlindCut, "control"));
  // Autonomy still says "motors on": the cut holds.
  for (int k = 0; k < 50; ++k) {
    f.status(Flight::kFlying);
    CHECK(control::OutputMode::kCut == f.cycle());
  }
  CHECK_FALSE(f.motor.armed());
  CHECK_EQUAL(0, f.last.thrust_n);
}

TEST(ControlBlindDescent, AStoppedPoseStreamIsCaughtByControlsOwnAgeCheck) {
  Flight f;
  f.take_off();
  // Autonomy keeps commanding, the pose app's last (valid) state is all there is.
  int position_cycles = 0;
  control::OutputMode m = control::OutputMode::kPosition;
  for (int k = 0; k < 100 && m == control::OutputMode::kPosition; ++k) {
    f.status(Flight::kFlying);
    m = f.cycle();
    if (m == control::OutputMode::kPosition) ++position_cycles;
  }
  CHECK(control::OutputMode::kBlind == m);
  CHECK(position_cycles <= 10);  // pose_timeout_us = 100 ms
  CHECK_EQUAL(1u, f.capture.count_id(control::kEvCtlStale, "control"));
  CHECK_TRUE(f.capture.contains("blind descent (pose state stale)"));
}

TEST(ControlBlindDescent, PoseBackBeforeTheBoundResumesPositionControlWithoutACut) {
  Flight f;
  f.take_off();
  for (int k = 0; k < 100; ++k) {
    f.pose(1.5, false);
    f.status(Flight::kFlying);
    CHECK(control::OutputMode::kBlind == f.cycle());
  }
  f.pose(1.4, true);
  f.status(Flight::kFlying);
  CHECK(control::OutputMode::kPosition == f.cycle());
  CHECK_EQUAL(1u, f.capture.count_id(control::kEvCtlBlindEnd, "control"));
  CHECK_TRUE(f.motor.armed());
  CHECK_EQUAL(0, f.motor.cuts);
}

TEST(ControlBlindDescent, SilentAutonomyWithGoodPoseStillEndsInACut) {
  Flight f;
  f.take_off();
  control::OutputMode m = control::OutputMode::kPosition;
  int k = 0;
  for (; k < 2000 && m != control::OutputMode::kCut; ++k) {
    f.pose(1.5, true);
    m = f.cycle();
  }
  CHECK(control::OutputMode::kCut == m);
  CHECK_TRUE(f.capture.contains("blind descent (autonomy status stale)"));
  CHECK_FALSE(f.motor.armed());
  CHECK(k < 20 + 600);  // setpoint timeout 0.2 s + bound 5.6 s
}

TEST(ControlBlindDescent, AfterACutANewTakeoffArmsAgainOnceAutonomyTurnedTheMotorsOff) {
  Flight f;
  f.take_off();
  for (int k = 0; k < 2000 && f.cycle() != control::OutputMode::kCut; ++k) {
    f.pose(1.5, false);
    f.status(Flight::kFlying);
  }
  CHECK_FALSE(f.motor.armed());
  f.pose(0.0, true);
  f.status(0);  // autonomy: motors off (landed)
  CHECK(control::OutputMode::kOff == f.cycle());
  f.take_off();
  CHECK_EQUAL(2, f.motor.arms);
  CHECK_TRUE(f.motor.armed());
}

TEST(ControlBlindDescent, AnInnerLoopRefusingCommandsIsCutAfterTheStatedCycles) {
  Flight f;
  f.take_off();
  f.sink.refuse = true;
  int cycles = 0;
  while (f.motor.armed() && cycles < 100) {
    f.pose(1.5, true);
    f.status(Flight::kFlying);
    f.cycle();
    ++cycles;
  }
  CHECK_EQUAL(20, cycles);  // sink_error_cut_cycles
  CHECK_EQUAL(1u, f.capture.count_id(control::kEvCtlLinkCut, "control"));
  CHECK_TRUE(f.capture.contains("inner loop refused 20 commands in a row"));
  f.pose(1.5, true);
  f.status(Flight::kFlying);
  CHECK(control::OutputMode::kCut == f.cycle());
}

// A step of the clock (the mission clock is CLOCK_MONOTONIC, but the age checks must not
// depend on that): back 2 s, the states that keep arriving are older than the last one yet
// fresh, so position control goes on; forward 5 s, the last state is stale for at most one
// cycle until the next one arrives. Neither ends in a cut, neither is fooled for long.
TEST(ControlBlindDescent, AClockStepBackOrForwardIsNotTakenForAStaleOrFreshPose) {
  Flight f;
  f.take_off();
  f.t_us -= 2000000;
  int blind = 0;
  for (int k = 0; k < 100; ++k) {
    f.pose(1.5, true);
    f.status(Flight::kFlying);
    if (f.cycle() != control::OutputMode::kPosition) ++blind;
  }
  CHECK(blind <= 1);
  CHECK(control::OutputMode::kPosition == f.cycle());
  f.t_us += 5000000;
  blind = 0;
  for (int k = 0; k < 100; ++k) {
    f.pose(1.5, true);
    f.status(Flight::kFlying);
    if (f.cycle() != control::OutputMode::kPosition) ++blind;
  }
  CHECK(blind <= 1);
  // Back 2 s again with no new state after it: the last state's age counts from the step,
  // so the age check still fires within its 100 ms, not 2 s later.
  f.t_us -= 2000000;
  int position_cycles = 0;
  control::OutputMode m = control::OutputMode::kPosition;
  for (int k = 0; k < 50 && m == control::OutputMode::kPosition; ++k) {
    f.status(Flight::kFlying);
    m = f.cycle();
    if (m == control::OutputMode::kPosition) ++position_cycles;
  }
  CHECK(control::OutputMode::kBlind == m);
  CHECK(position_cycles <= 11);
  CHECK_TRUE(f.motor.armed());
  CHECK_EQUAL(0, f.motor.cuts);
}

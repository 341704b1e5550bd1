// autonomy app shell on a real bus: commands, refusal counting, status publication.
#include <CppUTest/TestHarness.h>

#include <cstring>

#include "app_bus_rig.hpp"
#include "apps/pose/pose_msgs.hpp"
#include "autonomy_app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"

using namespace autonomy;

TEST_GROUP_BASE(AutonomyApp, test_support::AppBusRig) {
  AutonomyApp* app = nullptr;
  fsw::PipeId out = fsw::kInvalidPipe;
  std::uint64_t t_us = 0;

  void setup() override {
    open_bus();
    ctx.tables_dir = "tables";
    app = new AutonomyApp();
    app->attach(ctx);
    CHECK(app->init(ctx) == fsw::Status::kOk);
    sb->create_pipe("T_OUT", 8, out);
    sb->subscribe_latest(out, kAutonomyStatusMid);
  }
  void teardown() override {
    delete app;
    close_bus();
  }
  void pose(double z, bool valid) {
    pose::VehicleStatePkt p{};
    fsw::init_tlm(p, pose::kPoseStateMid);
    p.position_m[2] = z;
    p.quat_wxyz[0] = 1;
    p.flags = valid ? (pose::kFlagValid | pose::kFlagVelocityValid) : pose::kFlagStale;
    sb->publish(&p, sizeof p);
  }
  void send(std::uint8_t fc) {
    AutonomyNoArgCmd c{};
    fsw::init_cmd(c, kAutonomyCmdMid, fc);
    sb->publish(&c, sizeof c);
  }
  AutonomyStatusPkt step() {
    t_us += 50000;
    clock.advance_to(t_us);
    app->cycle(t_us);
    AutonomyStatusPkt s{};
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    std::size_t len = 0;
    if (sb->receive(out, buf, sizeof buf, len) == fsw::SbStatus::kOk) std::memcpy(&s, buf, sizeof s);
    return s;
  }
};

TEST(AutonomyApp, TakeoffCommandArmsMotorsAndClimbs) {
  pose(0.0, true);
  step();
  send(kFcTakeoff);
  const AutonomyStatusPkt s = step();
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), s.mode);
  CHECK(s.flags & kStMotorsEnabled);
  CHECK(s.flags & kStControlActive);
  CHECK_FALSE(s.flags & kStTouchdownArmed);
  DOUBLES_EQUAL(1.5, s.setpoint_m[2], 1e-9);  // tables/autonomy.toml takeoff_alt_m
  CHECK(cap.contains("idle -> takeoff"));
}

TEST(AutonomyApp, StartRefusedInIdleIsCountedAsError) {
  pose(0.0, true);
  step();
  send(kFcStart);
  const AutonomyStatusPkt s = step();
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), s.mode);
  CHECK_EQUAL(1, app->cmd_error_count());
  CHECK(cap.count_id(kEvCmdRejected) == 1);
}

TEST(AutonomyApp, TakeoffWithoutValidPoseRefused) {
  pose(0.0, false);
  step();
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), step().mode);
}

TEST(AutonomyApp, MalformedCommandsRejectedBeforeDispatch) {
  AutonomyNoArgCmd c{};
  fsw::init_cmd(c, kAutonomyCmdMid, kFcNoop);
  CHECK(app->dispatch_command(&c, sizeof c));
  CHECK_EQUAL(1, app->cmd_count());
  CHECK_FALSE(app->dispatch_command(&c, 4));
  fsw::init_cmd(c, kAutonomyCmdMid, 42);  // unknown function code
  CHECK_FALSE(app->dispatch_command(&c, sizeof c));
  fsw::init_cmd(c, kAutonomyCmdMid, kFcTakeoff);
  reinterpret_cast<std::uint8_t*>(&c)[7] ^= 0x5A;  // corrupt the checksum
  CHECK_FALSE(app->dispatch_command(&c, sizeof c));
  CHECK_EQUAL(3, app->cmd_error_count());
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), static_cast<int>(app->state_machine().mode()));
}

// autonomy app shell on a real bus: commands, refusal counting, status publication.
#include <CppUTest/TestHarness.h>

#include <cstring>

#include "autonomy_shell_rig.hpp"

using namespace autonomy;

TEST_GROUP_BASE(AutonomyApp, test_support::AutonomyShellRig) {
  void setup() override { open_autonomy(); }
  void teardown() override { close_autonomy(); }
  void pose(double z, bool valid) { AutonomyShellRig::pose(0.0, 0.0, z, valid); }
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

// The base handles commands before step(): a command still acts on the pose published before
// this cycle, not on the previous cycle's.
TEST(AutonomyApp, TakeoffInTheCycleOfTheFirstValidPoseIsTaken) {
  pose(0.0, false);
  step();
  AutonomyShellRig::pose(0.4, -0.3, 0.0, true);
  send(kFcTakeoff);
  const AutonomyStatusPkt s = step();
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), s.mode);
  DOUBLES_EQUAL(0.4, s.setpoint_m[0], 1e-9);
  DOUBLES_EQUAL(-0.3, s.setpoint_m[1], 1e-9);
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
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), static_cast<int>(app->mission_core().mode()));
}

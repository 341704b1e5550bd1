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

// AUTONOMY.SELECT_TARGET carries a position: its length is checked before dispatch, and the
// mission's refusal (the flight table here has choose_target on) counts as a command error.
TEST(AutonomyApp, SelectTargetIsLengthCheckedAndTakenBeforeRefinement) {
  SelectTargetCmd c{};
  fsw::init_cmd(c, kAutonomyCmdMid, kFcSelectTarget);
  c.x_m = 1.5;
  c.y_m = -0.5;
  fsw::set_checksum(&c, sizeof c);
  CHECK_FALSE(app->dispatch_command(&c, sizeof(AutonomyNoArgCmd)));
  CHECK_EQUAL(1, app->cmd_error_count());
  const bool taken = app->dispatch_command(&c, sizeof c);
  CHECK_EQUAL(app->mission_core().landing().choosing(), taken);
  CHECK_EQUAL(app->mission_core().landing().choosing(), app->mission_core().landing().target_named());
}

// ---- pre-flight gates: the rejection event names what is missing; a retry is taken once
// the cause has cleared ----
namespace {
const char* last_rejection(const fsw::EventCapture& cap) {
  for (std::size_t i = cap.count(); i-- > 0;) {
    if (cap.at(i).event_id == kEvCmdRejected) return cap.at(i).text;
  }
  return "";
}
}  // namespace

TEST(AutonomyApp, TakeoffWithoutCameraRefusedWithTheReasonThenTakenOnceItIsBack) {
  camera_present = false;
  pose(0.0, true);
  step();
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), step().mode);
  CHECK_EQUAL(1, app->cmd_error_count());
  STRCMP_CONTAINS("takeoff refused: no camera", last_rejection(cap));
  STRCMP_CONTAINS("[0x1850 fc 2 seq", last_rejection(cap));  // tagged: gnd cmd prints it as its verdict
  camera_present = true;
  step();
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), step().mode);
}

TEST(AutonomyApp, TakeoffRefusedForEachMissingNeedWithItsOwnReason) {
  pose(0.0, true);
  step();
  imu_live = false;
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), step().mode);
  STRCMP_CONTAINS("takeoff refused: IMU silent", last_rejection(cap));
  imu_live = true;
  motor_link = false;
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), step().mode);
  STRCMP_CONTAINS("takeoff refused: no motor link", last_rejection(cap));
  motor_link = true;
  pose(0.0, false);
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kIdle), step().mode);
  STRCMP_CONTAINS("takeoff refused: no valid pose", last_rejection(cap));
  CHECK_EQUAL(3, app->cmd_error_count());
}

TEST(AutonomyApp, StartRefusedInHoldWhenTheCameraIsGone) {
  pose(0.0, true);
  step();
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), step().mode);
  for (int k = 0; k < 10; ++k) {
    pose(1.5, true);
    step();
  }
  pose(1.5, true);
  CHECK_EQUAL(static_cast<int>(Mode::kHold), step().mode);
  camera_present = false;
  pose(1.5, true);
  send(kFcStart);
  CHECK_EQUAL(static_cast<int>(Mode::kHold), step().mode);
  STRCMP_CONTAINS("start refused: no camera", last_rejection(cap));
}

TEST(AutonomyApp, ControlsBlindDescentCutEndsTheFlightInMotorsOff) {
  pose(0.0, true);
  step();
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), step().mode);
  control_mode = control::OutputMode::kCut;
  const AutonomyStatusPkt s = step();
  CHECK_EQUAL(static_cast<int>(Mode::kMotorsOff), s.mode);
  CHECK_FALSE(s.flags & kStMotorsEnabled);
  CHECK_EQUAL(static_cast<int>(Outcome::kEmergency), s.outcome);
  CHECK(cap.contains("motors cut by control"));
}

// autonomy tells vision when it needs waypoints (VISION.SET_ACTIVE): processing in detection
// and refinement only, idle everywhere else; one command per change, with an event.
#include <CppUTest/TestHarness.h>

#include <cstring>

#include "msg/vision_msgs.hpp"
#include "autonomy_shell_rig.hpp"

using namespace autonomy;

TEST_GROUP(VisionNeeded){};

TEST(VisionNeeded, OnlyDetectionAndRefinementConsumeWaypoints) {
  for (int m = 0; m <= static_cast<int>(Mode::kIngressDone); ++m) {
    const Mode mode = static_cast<Mode>(m);
    CHECK_EQUAL(mode == Mode::kDetection || mode == Mode::kRefinement, vision_needed(mode));
  }
}

TEST(VisionNeeded, CommandIsAWellFormedSetActive) {
  alignas(8) std::uint8_t buf[64];
  CHECK_EQUAL(0u, build_vision_active_cmd(true, buf, 4));  // too small: nothing built
  const std::size_t n = build_vision_active_cmd(true, buf, sizeof buf);
  CHECK_EQUAL(sizeof(vision::SetActiveCmd), n);
  CHECK_EQUAL(vision::kCmdMid, fsw::get_msg_id(buf));
  CHECK_EQUAL(vision::kFcSetActive, fsw::get_function_code(buf));
  CHECK(fsw::checksum_valid(buf, n));
  vision::SetActiveCmd c;
  std::memcpy(&c, buf, sizeof c);
  CHECK_EQUAL(1, c.active);
  (void)build_vision_active_cmd(false, buf, sizeof buf);
  std::memcpy(&c, buf, sizeof c);
  CHECK_EQUAL(0, c.active);
}

TEST_GROUP_BASE(AutonomyVisionActivity, test_support::AutonomyShellRig) {
  fsw::PipeId vis = fsw::kInvalidPipe;

  void setup() override {
    open_autonomy();
    sb->create_pipe("T_VIS", 8, vis);
    sb->subscribe(vis, vision::kCmdMid, 8);
  }
  void teardown() override { close_autonomy(); }
  // SET_ACTIVE values sent since the last call, oldest first, as a string ("0", "01", ...).
  std::string sent() {
    std::string s;
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    std::size_t len = 0;
    while (sb->receive(vis, buf, sizeof buf, len) == fsw::SbStatus::kOk) {
      if (len != sizeof(vision::SetActiveCmd) || fsw::get_function_code(buf) != vision::kFcSetActive) continue;
      vision::SetActiveCmd c;
      std::memcpy(&c, buf, sizeof c);
      s += static_cast<char>('0' + c.active);
    }
    return s;
  }
};

TEST(AutonomyVisionActivity, IdleOnTheGroundAndInTakeoffProcessingFromTheStartOfDetection) {
  pose(0, 0, 0);
  step();
  CHECK_EQUAL(std::string("0"), sent());  // idle mode: vision idled at once
  CHECK(cap.contains("vision idled in idle"));
  send(kFcTakeoff);
  pose(0, 0, 0);
  step();
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), static_cast<int>(app->mission_core().mode()));
  for (int i = 0; i < 40 && app->mission_core().mode() != Mode::kHold; ++i) {
    pose(0, 0, 1.5);  // tables/autonomy.toml takeoff_alt_m
    step();
  }
  CHECK_EQUAL(static_cast<int>(Mode::kHold), static_cast<int>(app->mission_core().mode()));
  CHECK_EQUAL(std::string(""), sent());  // no change, no command
  send(kFcStart);
  pose(0, 0, 1.5);
  step();
  CHECK_EQUAL(static_cast<int>(Mode::kDetection), static_cast<int>(app->mission_core().mode()));
  CHECK_EQUAL(std::string("1"), sent());
  CHECK(cap.contains("vision processing in detection"));
  // Operator hold: no waypoints needed, vision idles again.
  send(kFcHold);
  pose(0, 0, 1.5);
  step();
  CHECK_EQUAL(static_cast<int>(Mode::kHold), static_cast<int>(app->mission_core().mode()));
  CHECK_EQUAL(std::string("0"), sent());
}

// Faults on a schedule: the [[faults]] section loads and rejects bad lists by key, the
// schedule starts and ends them on time or on a phase, and the world's devices show them.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <string>
#include <vector>

#include "faults.hpp"
#include "scenario.hpp"
#include "sim_devices.hpp"
#include "world.hpp"

using fsw::dev::DevStatus;

namespace {
std::string base_toml() {
  return R"(
[scenario]
name = "t"
[scene]
floor = { kind = "carpet", texel_m = 0.003, size_px = 256 }
[[scene.boxes]]
name = "platform"
size_m = [0.432, 0.279, 0.109]
center_xy_m = [1.5, 0.5]
top = { kind = "paper", size_px = 256 }
side = { kind = "paper", size_px = 256 }
[mission]
kind = "landing"
target_box = "platform"
)";
}
sim::FaultSpec at_time(sim::FaultKind k, double at_s, double duration_s) {
  sim::FaultSpec f;
  f.kind = k;
  f.at_s = at_s;
  f.duration_s = duration_s;
  return f;
}
}  // namespace

TEST_GROUP(FaultSection){};

TEST(FaultSection, ListLoadsWithTriggersAndParameters) {
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_string(base_toml() + R"(
[[faults]]
kind = "link_loss"
at_phase = "refinement"
[[faults]]
kind = "pose_jump"
at_s = 12.5
duration_s = 0.4
jump_m = -0.8
)", sc);
  CHECK_TEXT(e.ok, e.text().c_str());
  CHECK_EQUAL(2u, sc.faults.size());
  CHECK(sc.faults[0].kind == sim::FaultKind::kLinkLoss);
  STRCMP_EQUAL("refinement", sc.faults[0].at_phase.c_str());
  DOUBLES_EQUAL(0.0, sc.faults[0].duration_s, 0);
  CHECK(sc.faults[1].kind == sim::FaultKind::kPoseJump);
  DOUBLES_EQUAL(12.5, sc.faults[1].at_s, 0);
  DOUBLES_EQUAL(-0.8, sc.faults[1].jump_m, 0);
}

TEST(FaultSection, BadFaultsNameTheKey) {
  sim::Scenario sc;
  sim::ScenarioError e = sim::load_scenario_string(base_toml() + "[[faults]]\nkind = \"gremlins\"\nat_s = 1\n", sc);
  CHECK_FALSE(e.ok);
  STRCMP_EQUAL("faults[0].kind", e.key.c_str());
  e = sim::load_scenario_string(base_toml() + "[[faults]]\nkind = \"imu_loss\"\n", sc);
  CHECK_FALSE(e.ok);  // no trigger
  STRCMP_EQUAL("faults[0]", e.key.c_str());
  e = sim::load_scenario_string(base_toml() + "[[faults]]\nkind = \"imu_loss\"\nat_s = 2\nat_phase = \"hold\"\n", sc);
  CHECK_FALSE(e.ok);  // two triggers
  e = sim::load_scenario_string(base_toml() + "[[faults]]\nkind = \"imu_loss\"\nat_phase = \"cruise\"\n", sc);
  CHECK_FALSE(e.ok);
  STRCMP_EQUAL("faults[0].at_phase", e.key.c_str());
  e = sim::load_scenario_string(base_toml() + "[[faults]]\nkind = \"frames_late\"\nat_s = 1\nlate_ms = 0\n", sc);
  CHECK_FALSE(e.ok);
  STRCMP_EQUAL("faults[0].late_ms", e.key.c_str());
}

TEST_GROUP(FaultSchedule){};

TEST(FaultSchedule, TimedFaultStartsAndEndsOnTime) {
  sim::FaultSchedule s;
  s.configure({at_time(sim::FaultKind::kImuLoss, 2.0, 0.5)});
  s.update(1999000);
  CHECK_FALSE(s.active(sim::FaultKind::kImuLoss));
  s.update(2000000);
  CHECK_TRUE(s.active(sim::FaultKind::kImuLoss));
  CHECK_FALSE(s.active(sim::FaultKind::kPoseLoss));
  s.update(2499000);
  CHECK_TRUE(s.active(sim::FaultKind::kImuLoss));
  s.update(2500000);
  CHECK_FALSE(s.active(sim::FaultKind::kImuLoss));
  CHECK_EQUAL(1u, s.record().triggered);
  CHECK_EQUAL(2000000u, s.record().first_start_us);
}

TEST(FaultSchedule, PhaseFaultStartsOnTheFirstEntryOnlyAndDurationZeroIsForEver) {
  sim::FaultSpec f;
  f.kind = sim::FaultKind::kCameraStall;
  f.at_phase = "detection";
  sim::FaultSchedule s;
  s.configure({f});
  s.note_phase("hold", 1000);
  CHECK_FALSE(s.active(sim::FaultKind::kCameraStall));
  s.note_phase("detection", 5000000);
  CHECK_TRUE(s.active(sim::FaultKind::kCameraStall));
  s.update(900000000);
  CHECK_TRUE(s.active(sim::FaultKind::kCameraStall));
  s.note_phase("detection", 900000001);
  CHECK_EQUAL(1u, s.record().triggered);
}

TEST_GROUP(FaultDevices) {
  sim::Scenario sc;
  sim::World w;
  void start(const std::vector<sim::FaultSpec>& faults) {
    CHECK_TRUE(sim::load_scenario_string(base_toml(), sc).ok);
    sc.faults = faults;
    std::string err;
    CHECK_TEXT(w.init(sc, &err, false), err.c_str());
  }
};

TEST(FaultDevices, LinkLossSilencesPoseAndImuThenBothReturn) {
  start({at_time(sim::FaultKind::kLinkLoss, 0.1, 0.2)});
  fsw::dev::PoseSample p;
  fsw::dev::ImuSample imu[64];
  w.advance_to(50000);
  CHECK(w.poll_pose(p) == DevStatus::kOk);
  CHECK(w.drain_imu(imu, 64) > 0);
  for (std::uint64_t t = 110000; t < 300000; t += 10000) {
    w.advance_to(t);
    CHECK(w.poll_pose(p) == DevStatus::kNoData);
    CHECK_EQUAL(0u, w.drain_imu(imu, 64));
  }
  w.advance_to(320000);
  CHECK(w.poll_pose(p) == DevStatus::kOk);
  CHECK(w.drain_imu(imu, 64) > 0);
}

TEST(FaultDevices, PoseJumpOffsetsXAndSaturationClipsTheAccelerometer) {
  sim::FaultSpec sat = at_time(sim::FaultKind::kAccelSaturation, 0.1, 0.0);
  sat.saturation_mps2 = 5.0;
  start({at_time(sim::FaultKind::kPoseJump, 0.1, 0.0), sat});
  fsw::dev::PoseSample before, after;
  fsw::dev::ImuSample imu[64];
  w.advance_to(50000);
  CHECK(w.poll_pose(before) == DevStatus::kOk);
  CHECK(w.drain_imu(imu, 64) > 0);
  CHECK(imu[0].specific_force_mps2[2] > 9.0);  // at rest: +g on body z
  w.advance_to(200000);
  CHECK(w.poll_pose(after) == DevStatus::kOk);
  DOUBLES_EQUAL(before.position_m[0] + 0.5, after.position_m[0], 0.01);
  const std::size_t n = w.drain_imu(imu, 64);
  CHECK(n > 0);
  for (std::size_t i = 0; i < n; ++i) DOUBLES_EQUAL(5.0, imu[i].specific_force_mps2[2], 1e-6);  // +g clipped
}

TEST(FaultDevices, AttitudeLinkLossRefusesCommands) {
  start({at_time(sim::FaultKind::kAttitudeLinkLoss, 0.1, 0.0)});
  fsw::dev::AttitudeCommand c;
  c.collective_thrust_n = 5.0f;
  CHECK(w.command_attitude(c) == DevStatus::kOk);
  w.advance_to(150000);
  CHECK(w.command_attitude(c) == DevStatus::kError);
}

TEST(FaultDevices, CutOfAnArmedVehicleRecordsTheFeetClearance) {
  start({});
  CHECK(w.arm() == DevStatus::kOk);
  CHECK(w.cut() == DevStatus::kOk);
  CHECK_EQUAL(1u, w.armed_cuts());
  DOUBLES_EQUAL(0.0, w.max_cut_clearance_m(), 0.01);  // on the floor
  CHECK(w.cut() == DevStatus::kOk);                    // already cut: not counted again
  CHECK_EQUAL(1u, w.armed_cuts());
}

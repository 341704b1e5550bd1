// Mission core alone, flying a fake mission: pose loss, phase timeouts, the waypoint screens'
// reasons counted in housekeeping and the vision-loss clock they keep alive or not, and the
// hand-over of the post-refinement modes to the mission.
#include <CppUTest/TestHarness.h>

#include <cstring>

#include "mission_core.hpp"

using namespace autonomy;

namespace {

class FakeMission final : public Mission {
 public:
  explicit FakeMission(MissionCore& core) : Mission(core) {}
  WaypointUse verdict = WaypointUse::kUse;
  int used = 0, vision_losses = 0, runs = 0, plans = 0;

  double heading_rad() const override { return 0.3; }
  double search_speed_mps() const override { return 0; }
  bool ramped_legs() const override { return false; }
  void on_takeoff() override {}
  void on_start() override {}
  WaypointUse screen(const VisionWaypoint&, Mode) override { return verdict; }
  void before_use(Mode) override {}
  void on_used(const VisionWaypoint&) override { ++used; }
  void on_detected(const AutonomyInput&) override {}
  std::uint32_t plan_vantage(const AutonomyInput& in) override {
    ++plans;
    set_sp(in.position_m[0] + 0.1, in.position_m[1], in.position_m[2], out().yaw_rad);
    return 0;
  }
  void on_vision_loss(const AutonomyInput&) override { ++vision_losses; }
  void fly_leg(const AutonomyInput&) override {}
  void final_estimate(double[3]) const override {}
  void begin_approach(const AutonomyInput& in) override { enter(Mode::kApproach, in, "fake approach"); }
  void run(const AutonomyInput&) override { ++runs; }
  double opening_width_m() const override { return 0; }
  double opening_height_m() const override { return 0; }
};

class CoreWithFake : public MissionCore {
 public:
  explicit CoreWithFake(const AutonomyConfig& c) : MissionCore(c), fake(*this) { use_mission(fake); }
  FakeMission fake;
};

AutonomyConfig core_cfg() {
  AutonomyConfig c;
  c.common.search_count = 1;
  c.common.search_m[0][0] = 1.0;
  c.common.search_m[0][2] = 1.5;
  c.common.refine.n_min = 3;
  c.common.refine_dwell_s = 0.5;
  c.common.max_per_vantage = 100;
  c.common.detection_timeout_s = 10;
  c.common.refinement_timeout_s = 20;
  c.common.vision_loss_timeout_s = 1.0;
  c.common.pose_loss_timeout_s = 0.3;
  return c;
}

// The vehicle is where the core puts the setpoint (a perfect position loop), 20 Hz ticks.
struct Rig {
  CoreWithFake core;
  double p[3] = {0, 0, 0};
  bool pose_ok = true;
  bool touch = false;
  std::uint64_t t_us = 0;
  explicit Rig(const AutonomyConfig& c) : core(c) {}
  AutonomyInput in() const {
    AutonomyInput i;
    i.ready = all_ready();
    i.now_us = t_us;
    i.pose_valid = pose_ok;
    for (int k = 0; k < 3; ++k) i.position_m[k] = p[k];
    i.touchdown_detected = touch;
    return i;
  }
  void tick() {
    core.tick(in());
    if (core.output().control_active) std::memcpy(p, core.output().setpoint_m, sizeof p);
    t_us += 50000;
  }
  void run_s(double s) {
    for (int k = 0; k < static_cast<int>(s * 20 + 0.5); ++k) tick();
  }
  void waypoint(double x = 1.0, double y = 0.0, double z = 0.2) {
    VisionWaypoint w;
    w.time_us = t_us;
    w.position_m[0] = x;
    w.position_m[1] = y;
    w.position_m[2] = z;
    core.on_waypoint(w, t_us);
  }
  void to_refinement() {
    CHECK(core.command(Command::kTakeoff, in()));
    run_s(0.2);
    CHECK(core.mode() == Mode::kHold);
    CHECK(core.command(Command::kStart, in()));
    run_s(0.2);
    CHECK(core.mode() == Mode::kDetection);
    waypoint();
    tick();
    CHECK(core.mode() == Mode::kRefinement);
  }
  // Ticks until the mode changes (at most max_s); the time it took.
  double until_mode_changes(double max_s) {
    const Mode m = core.mode();
    int k = 0;
    for (; k < static_cast<int>(max_s * 20) && core.mode() == m; ++k) tick();
    return k * 0.05;
  }
  bool saw_event(std::uint16_t id) {
    AutonomyEvent e;
    bool seen = false;
    while (core.pop_event(e)) seen = seen || e.id == id;
    return seen;
  }
};

}  // namespace

TEST_GROUP(MissionCoreWithFakeMission) {};

TEST(MissionCoreWithFakeMission, StartHoldsTheMissionsHeadingAndDetectionFindsTheTarget) {
  Rig r(core_cfg());
  r.to_refinement();
  DOUBLES_EQUAL(0.3, r.core.output().yaw_rad, 1e-12);
  CHECK_EQUAL(1, r.core.fake.used);
  CHECK_EQUAL(1, r.core.fake.plans);  // the first vantage point is the mission's
}

TEST(MissionCoreWithFakeMission, ShortPoseLossHoldsTheSetpointThenEmergencyLandAfterTheTimeout) {
  Rig r(core_cfg());
  r.to_refinement();
  const double sp_x = r.core.output().setpoint_m[0];
  r.pose_ok = false;
  r.run_s(0.2);  // below pose_loss_timeout_s
  CHECK(r.core.mode() == Mode::kRefinement);
  DOUBLES_EQUAL(sp_x, r.core.output().setpoint_m[0], 1e-12);
  r.run_s(0.2);
  CHECK(r.core.mode() == Mode::kEmergencyLand);
  CHECK(r.core.output().blind_descent);
  CHECK(r.core.output().touchdown_armed);
  CHECK_FALSE(r.core.output().control_active);
  CHECK(r.core.outcome() == Outcome::kEmergency);
  CHECK(r.saw_event(kEvPoseLost));
  r.pose_ok = true;
  r.tick();
  CHECK(r.core.mode() == Mode::kHold);  // pose back before contact
}

TEST(MissionCoreWithFakeMission, PoseLossOnTheGroundIsNoEmergency) {
  Rig r(core_cfg());
  r.pose_ok = false;
  r.run_s(1.0);
  CHECK(r.core.mode() == Mode::kIdle);
  CHECK(r.core.outcome() == Outcome::kNone);
  CHECK_FALSE(r.core.command(Command::kTakeoff, r.in()));  // no takeoff without a pose
}

TEST(MissionCoreWithFakeMission, DetectionTimeoutHoldsWithNoTarget) {
  Rig r(core_cfg());
  CHECK(r.core.command(Command::kTakeoff, r.in()));
  r.run_s(0.2);
  CHECK(r.core.command(Command::kStart, r.in()));
  r.run_s(10.2);
  CHECK(r.core.mode() == Mode::kHold);
  CHECK(r.core.outcome() == Outcome::kNoTarget);
}

TEST(MissionCoreWithFakeMission, RefinementTimeoutAbortsAtLeastToTheSafeAltitude) {
  AutonomyConfig c = core_cfg();
  c.common.vision_loss_timeout_s = 100;  // the phase timeout decides, not a vision loss
  c.common.takeoff_alt_m = 0.5;
  c.common.search_m[0][2] = 0.5;
  Rig r(c);
  r.to_refinement();
  DOUBLES_EQUAL(20.0, r.until_mode_changes(30), 0.11);
  CHECK(r.core.mode() == Mode::kAbort);
  CHECK(r.core.outcome() == Outcome::kTimeout);
  DOUBLES_EQUAL(c.common.safe_alt_m, r.core.output().setpoint_m[2], 1e-9);
  r.tick();
  r.tick();
  CHECK(r.core.mode() == Mode::kHold);  // climb done
}

TEST(MissionCoreWithFakeMission, ScreenedWaypointsAreCountedByReasonAndOnlyALiveReasonStopsTheLossClock) {
  Rig r(core_cfg());
  r.to_refinement();
  r.core.fake.verdict = WaypointUse::kFast;  // vision sees the target, the mission does not use it
  for (int k = 0; k < 60; ++k) {
    r.waypoint();
    r.tick();
  }
  CHECK(r.core.mode() == Mode::kRefinement);
  CHECK_EQUAL(0, r.core.fake.vision_losses);
  CHECK_EQUAL(60u, r.core.waypoints_fast());
  CHECK_EQUAL(60u, r.core.waypoints_ignored());
  CHECK_EQUAL(1, r.core.fake.used);
  r.core.fake.verdict = WaypointUse::kOutOfRange;  // not the target: the loss clock runs
  for (int k = 0; k < 24; ++k) {
    r.waypoint();
    r.tick();
  }
  CHECK_EQUAL(24u, r.core.waypoints_out_of_range());
  CHECK_EQUAL(1, r.core.fake.vision_losses);  // strike 1: the mission was told, a new vantage point
  CHECK(r.core.mode() == Mode::kRefinement);
  for (int k = 0; k < 24 && r.core.mode() == Mode::kRefinement; ++k) {
    r.waypoint();
    r.tick();
  }
  CHECK(r.core.mode() == Mode::kAbort);  // strike 2
  CHECK(r.core.outcome() == Outcome::kAborted);
  r.core.reset_counters();
  CHECK_EQUAL(0u, r.core.waypoints_ignored());
  CHECK(r.core.mode() == Mode::kAbort);  // counters only
}

TEST(MissionCoreWithFakeMission, TheMissionFliesItsModesAndTheCoreCutsTheMotorsAtContact) {
  Rig r(core_cfg());
  r.to_refinement();
  r.waypoint();
  r.tick();
  r.waypoint();
  r.tick();  // three equal waypoints: converged
  CHECK(r.core.mode() == Mode::kApproach);
  double fin[3];
  CHECK(r.core.final_estimate(fin));
  DOUBLES_EQUAL(0.2, fin[2], 1e-9);
  r.run_s(0.5);
  CHECK_EQUAL(10, r.core.fake.runs);
  CHECK(r.core.output().touchdown_armed);
  r.touch = true;
  r.tick();  // touchdown, then motors off in the same tick
  CHECK(r.core.mode() == Mode::kMotorsOff);
  CHECK(r.core.outcome() == Outcome::kLanded);
  CHECK(r.saw_event(kEvEarlyContact));
  CHECK_FALSE(r.core.output().motors_enabled);
}

TEST_GROUP(MissionCoreVisionRate) {};

TEST(MissionCoreVisionRate, AVantageLegTakesWaypointsSpacedInTimeAtAnyVisionRate) {
  // 30 frames a second or 3: within one vantage leg the statistics take a waypoint only
  // vantage_sample_spacing_s after the one before, so a fast vision adds no correlated copies.
  for (int rate_hz : {3, 30}) {
    AutonomyConfig c = core_cfg();
    c.common.refine.n_min = 50;  // stay in refinement
    c.common.refine_dwell_s = 5.0;  // one leg for the whole test
    c.common.max_per_vantage = 100;
    c.common.vantage_sample_spacing_s = 0.3;
    Rig r(c);
    r.to_refinement();
    const std::uint32_t n0 = r.core.stats().n();
    const std::uint64_t frame_us = 1000000u / static_cast<std::uint64_t>(rate_hz);
    for (std::uint64_t t = 0; t < 1500000; t += frame_us) {  // 1.5 s of frames
      VisionWaypoint w;
      w.time_us = r.t_us + t;
      w.position_m[0] = 1.0;
      w.position_m[2] = 0.2;
      r.core.on_waypoint(w, r.t_us + t);
    }
    const std::uint32_t taken = r.core.stats().n() - n0;
    // 0, 0.3, 0.6, 0.9, 1.2 s at 30 Hz; every third-of-a-second frame at 3 Hz (0.33 s apart).
    CHECK_TEXT(taken == 5, (std::to_string(rate_hz) + " Hz took " + std::to_string(taken)).c_str());
  }
}

TEST(MissionCoreVisionRate, TheSearchSpeedFollowsTheMeasuredFramePeriod) {
  AutonomyConfig c = core_cfg();
  c.common.search_travel_per_frame_m = 0.25;
  c.common.vision_period_assumed_s = 0.5;
  Rig r(c);
  DOUBLES_EQUAL(0.5, r.core.search_speed_mps(), 1e-9);  // nothing measured: the assumed 2 Hz
  for (int k = 0; k < 10; ++k) r.core.on_vision_frame(1000000u + 100000u * static_cast<std::uint64_t>(k));
  DOUBLES_EQUAL(2.5, r.core.search_speed_mps(), 1e-9);  // 10 Hz: 0.25 m a frame
  // A pause (vision idled) is not a frame period; 2 Hz after it.
  for (int k = 0; k < 10; ++k) r.core.on_vision_frame(20000000u + 500000u * static_cast<std::uint64_t>(k));
  DOUBLES_EQUAL(0.5, r.core.search_speed_mps(), 1e-9);
}

TEST(MissionCoreVisionRate, ASightingTurnsTheSearchTowardItOnceThenThePatternResumes) {
  AutonomyConfig c = core_cfg();
  c.common.search_count = 2;
  c.common.search_m[0][0] = 3.0;  // a long first leg along x
  c.common.search_m[1][0] = 0.0;
  c.common.search_m[0][2] = c.common.search_m[1][2] = 1.5;
  c.common.sighting_separation_m = 0.5;
  c.common.detection_timeout_s = 60;
  Rig r(c);
  CHECK(r.core.command(Command::kTakeoff, r.in()));
  r.run_s(0.2);
  CHECK(r.core.command(Command::kStart, r.in()));
  r.run_s(0.2);
  CHECK(r.core.mode() == Mode::kDetection);
  VisionWaypoint s;
  s.valid = false;
  s.sighting = true;
  s.time_us = r.t_us;
  s.position_m[0] = 0.5;
  s.position_m[1] = 1.0;  // off the search line
  r.core.on_sighting(s, r.t_us);
  CHECK(r.core.sighting_detour());
  CHECK(r.saw_event(kEvSighting));
  r.run_s(10);
  // Flown over (the rig's vehicle is on its setpoint), then back to the pattern.
  CHECK_FALSE(r.core.sighting_detour());
  CHECK_EQUAL(1u, r.core.sightings_flown());
  s.time_us = r.t_us;
  s.position_m[0] = 0.6;  // the same place seen again: not a second detour
  r.core.on_sighting(s, r.t_us);
  CHECK_FALSE(r.core.sighting_detour());
  CHECK(r.core.mode() == Mode::kDetection);
}

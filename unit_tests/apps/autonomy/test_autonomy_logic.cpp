// Autonomy: waypoint statistics, refinement draws, and the mission state machine flown
// against a kinematic vehicle (position follows the setpoint at bounded speed).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>

#include "mission_core.hpp"

using namespace autonomy;

namespace {
AutonomyConfig landing_cfg() {
  AutonomyConfig c;
  c.common.mission = MissionKind::kLanding;
  c.common.search_count = 4;
  const double pts[4][3] = {{0, 0, 1.5}, {2, 0, 1.5}, {2, 2, 1.5}, {0, 2, 1.5}};
  std::memcpy(c.common.search_m, pts, sizeof(pts));
  c.common.refine.n_min = 8;
  c.common.refine.eps_horz_m = 0.01;
  c.common.refine.eps_vert_m = 0.02;
  c.common.detection_timeout_s = 30;
  c.common.refine_dwell_s = 0.2;
  return c;
}

struct Sim {
  MissionCore sm;
  double p[3] = {0, 0, 0};
  double yaw = 0;
  bool pose_ok = true;
  bool touch = false;
  std::uint64_t t_us = 0;
  double target[3] = {1.5, 1.2, 0.219};
  double wp_noise = 0.01;
  bool vision_on = true;
  bool vision_needs_proximity = true;
  Rng noise{99};
  std::uint32_t transitions = 0;
  bool has_size = false;
  double width = 0.6, height = 0.6;

  explicit Sim(const AutonomyConfig& c) : sm(c) {}
  AutonomyInput in() const {
    AutonomyInput i;
    i.ready = all_ready();
    i.now_us = t_us;
    i.pose_valid = pose_ok;
    for (int k = 0; k < 3; ++k) i.position_m[k] = p[k];
    i.yaw_rad = yaw;
    i.touchdown_detected = touch;
    return i;
  }
  void step_vehicle(double dt) {
    const AutonomyOutput& o = sm.output();
    if (!o.motors_enabled) return;
    if (o.blind_descent) {
      p[2] = std::fmax(0.0, p[2] - 0.3 * dt);
      return;
    }
    const double vmax = 1.0;
    double d[3], n = 0;
    for (int k = 0; k < 3; ++k) {
      d[k] = o.setpoint_m[k] - p[k];
      n += d[k] * d[k];
    }
    n = std::sqrt(n);
    const double step = std::fmin(n, vmax * dt);
    for (int k = 0; k < 3; ++k) p[k] += n > 1e-12 ? d[k] / n * step : 0;
    if (p[2] < target[2] && std::fabs(p[0] - target[0]) < 0.2 && std::fabs(p[1] - target[1]) < 0.2) {
      p[2] = target[2];
      if (o.touchdown_armed) touch = true;
    }
    yaw = o.yaw_rad;
  }
  // Run at 20 Hz for up to seconds, with a waypoint every 4th tick when the target is in view.
  void run(double seconds) {
    const int n = static_cast<int>(seconds * 20);
    for (int k = 0; k < n; ++k) {
      t_us += 50000;
      step_vehicle(0.05);
      const double dx = p[0] - target[0], dy = p[1] - target[1];
      const bool in_view = !vision_needs_proximity || std::sqrt(dx * dx + dy * dy) < 1.0;
      if (vision_on && in_view && k % 4 == 0) {
        VisionWaypoint w;
        w.time_us = t_us - 20000;
        w.ref_time_us = w.time_us - 500000;  // ingress: the pair's reference frame (steady-velocity check)
        for (int i = 0; i < 3; ++i) w.position_m[i] = target[i] + wp_noise * noise.normal();
        w.has_size = has_size;
        w.width_m = width + 0.005 * noise.normal();
        w.height_m = height + 0.005 * noise.normal();
        sm.on_waypoint(w, t_us);
      }
      sm.tick(in());
      AutonomyEvent e;
      while (sm.pop_event(e)) transitions += (e.id == kEvTransition);
      if (sm.mode() == Mode::kMotorsOff) return;
    }
  }
  bool cmd(Command c) { return sm.command(c, in()); }
  void fly_to_hold() {
    CHECK(cmd(Command::kTakeoff));
    run(6);
    CHECK(sm.mode() == Mode::kHold);
  }
};
}  // namespace

TEST_GROUP(WaypointStats) {};

TEST(WaypointStats, MeanAndCovarianceMatchClosedForm) {
  WaypointStats st;
  RefineConfig cfg;
  cfg.gate_m = 100;
  const double pts[4][3] = {{1, 2, 0}, {3, 2, 1}, {1, 4, 0}, {3, 4, 1}};
  for (auto& p : pts) CHECK(st.add(p, cfg));
  DOUBLES_EQUAL(2.0, st.mean()[0], 1e-12);
  DOUBLES_EQUAL(3.0, st.mean()[1], 1e-12);
  DOUBLES_EQUAL(4.0 / 3.0, st.cov(0, 0), 1e-12);  // sum of squares 4, n-1 = 3
  DOUBLES_EQUAL(0.0, st.cov(0, 1), 1e-12);
  DOUBLES_EQUAL(2.0 / 3.0, st.cov(0, 2), 1e-12);
}

TEST(WaypointStats, StoppingRuleNeedsNminAndSmallChange) {
  WaypointStats st;
  RefineConfig cfg;
  cfg.n_min = 5;
  cfg.eps_horz_m = 0.01;
  cfg.eps_vert_m = 0.01;
  const double p[3] = {1, 1, 0.2};
  for (int k = 0; k < 4; ++k) st.add(p, cfg);
  CHECK_FALSE(st.converged(cfg));  // n < n_min
  st.add(p, cfg);
  CHECK(st.converged(cfg));
  const double far[3] = {1.3, 1, 0.2};  // moves the mean by 0.05 m
  st.add(far, cfg);
  CHECK_FALSE(st.converged(cfg));
}

TEST(WaypointStats, OutlierGatedAfterGateMinN) {
  WaypointStats st;
  RefineConfig cfg;
  cfg.gate_m = 0.3;
  const double p[3] = {0, 0, 0};
  const double out[3] = {2, 0, 0};
  CHECK(st.add(p, cfg));
  CHECK(st.add(p, cfg));
  CHECK(st.add(p, cfg));
  CHECK_FALSE(st.add(out, cfg));
  CHECK_EQUAL(1u, st.rejected());
  DOUBLES_EQUAL(0.0, st.mean()[0], 1e-12);
}

TEST(WaypointStats, VantageDrawsStayInsideCutoffAndAreSeeded) {
  WaypointStats st;
  RefineConfig cfg;
  cfg.cutoff_m = 0.3;
  cfg.min_sigma_m = 0.25;
  const double p[3] = {1, -1, 0};
  st.add(p, cfg);
  Rng a(7), b(7);
  double sumx = 0;
  for (int k = 0; k < 500; ++k) {
    double xa[2], xb[2];
    draw_vantage_xy(st, cfg, a, xa);
    draw_vantage_xy(st, cfg, b, xb);
    CHECK(std::hypot(xa[0] - 1, xa[1] + 1) <= 0.3 + 1e-12);
    DOUBLES_EQUAL(xa[0], xb[0], 0);
    sumx += xa[0] - 1;
  }
  DOUBLES_EQUAL(0.0, sumx / 500, 0.03);  // centred on the mean
}

TEST_GROUP(MissionCore) {};

TEST(MissionCore, ConfigValidationNamesTheRule) {
  AutonomyConfig c = landing_cfg();
  const char* why = nullptr;
  CHECK(MissionCore::config_valid(c, &why));
  c.landing.threshold_height_m = 2.0;
  CHECK_FALSE(MissionCore::config_valid(c, &why));
  CHECK(std::strstr(why, "threshold_height_m") != nullptr);
  c = landing_cfg();
  c.common.search_count = 0;
  CHECK_FALSE(MissionCore::config_valid(c, &why));
}

TEST(MissionCore, FullLandingSequence) {
  Sim s(landing_cfg());
  CHECK(s.sm.mode() == Mode::kIdle);
  CHECK_FALSE(s.sm.output().motors_enabled);
  s.fly_to_hold();
  DOUBLES_EQUAL(1.5, s.p[2], 0.11);
  CHECK(s.cmd(Command::kStart));
  CHECK(s.sm.mode() == Mode::kDetection);
  s.run(120);
  CHECK(s.sm.mode() == Mode::kMotorsOff);
  CHECK(s.sm.outcome() == Outcome::kLanded);
  double est[3];
  CHECK(s.sm.final_estimate(est));
  CHECK(std::hypot(est[0] - s.target[0], est[1] - s.target[1]) < 0.02);
  CHECK(s.sm.stats().n() >= 8);
  CHECK(std::hypot(s.p[0] - s.target[0], s.p[1] - s.target[1]) < 0.06);
  CHECK(s.transitions >= 7);  // takeoff, hold, detection, refinement, approach, final, touchdown, off
  CHECK_FALSE(s.sm.output().motors_enabled);
}

// Armed wherever the gear can meet the platform (approach and final descent: a wrong height
// estimate puts the contact in approach), never in takeoff, search or refinement.
TEST(MissionCore, TouchdownMonitorArmedOnlyOverThePlatform) {
  Sim s(landing_cfg());
  s.fly_to_hold();
  s.cmd(Command::kStart);
  bool armed_elsewhere = false, armed_in_final = false, armed_in_approach = false, saw_approach = false;
  for (int k = 0; k < 2400 && s.sm.mode() != Mode::kMotorsOff; ++k) {
    s.run(0.05);
    const bool armed = s.sm.output().touchdown_armed;
    if (s.sm.mode() == Mode::kFinalDescent) armed_in_final |= armed;
    else if (s.sm.mode() == Mode::kApproach) { saw_approach = true; armed_in_approach |= armed; }
    else if (s.sm.mode() != Mode::kTouchdown) armed_elsewhere |= armed;
  }
  CHECK(saw_approach);
  CHECK(armed_in_approach);
  CHECK(armed_in_final);
  CHECK_FALSE(armed_elsewhere);
}

namespace {
// Runs the sim into approach and returns the tick input with the vehicle at threshold height
// over the estimate, offset laterally by off_m along x.
AutonomyInput hold_at_threshold(Sim& s, double off_m) {
  s.fly_to_hold();
  s.cmd(Command::kStart);
  for (int k = 0; k < 2400 && s.sm.mode() != Mode::kApproach; ++k) s.run(0.05);
  CHECK(s.sm.mode() == Mode::kApproach);
  double est[3];
  CHECK(s.sm.final_estimate(est));
  AutonomyInput in = s.in();
  in.position_m[0] = est[0] + off_m;
  in.position_m[1] = est[1];
  in.position_m[2] = est[2] + 0.25;
  return in;
}
}  // namespace

// landing_c (21.6 x 27.9 cm top, gear 15 cm square) crashed: the drop started 18 mm off the
// estimate, inside radial_tol_m but past the 12 mm the gear has to the edge. The drop now
// needs the offset inside drop_radial_tol_m, held for drop_settle_s.
TEST(MissionCore, FinalDropWaitsForSettledSmallOffset) {
  AutonomyConfig c = landing_cfg();
  c.landing.radial_tol_m = 0.03;
  c.landing.threshold_height_m = 0.25;
  c.landing.drop_radial_tol_m = 0.008;
  c.landing.drop_settle_s = 0.5;
  Sim s(c);
  AutonomyInput in = hold_at_threshold(s, 0.018);  // inside radial_tol_m, outside the drop tolerance
  for (int k = 0; k < 60; ++k) {
    in.now_us += 50000;
    s.sm.tick(in);
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  double est[3];
  s.sm.final_estimate(est);
  in.position_m[0] = est[0] + 0.004;
  int ticks_to_drop = 0;
  for (; ticks_to_drop < 40 && s.sm.mode() == Mode::kApproach; ++ticks_to_drop) {
    in.now_us += 50000;
    s.sm.tick(in);
  }
  CHECK(s.sm.mode() == Mode::kFinalDescent);
  CHECK(ticks_to_drop >= 10);  // 0.5 s at 20 Hz
  CHECK(ticks_to_drop <= 12);
}

// A contact in approach (height estimate too low) must end with the motors cut and the
// outcome landed, never a vehicle pushing on the platform with the monitor disarmed.
TEST(MissionCore, ContactInApproachCutsMotors) {
  Sim s(landing_cfg());
  AutonomyInput in = hold_at_threshold(s, 0.0);
  in.position_m[2] += 0.3;  // well above the threshold: still descending in approach
  in.now_us += 50000;
  s.sm.tick(in);
  CHECK(s.sm.mode() == Mode::kApproach);
  CHECK(s.sm.output().touchdown_armed);
  AutonomyEvent e;
  while (s.sm.pop_event(e)) {
  }
  in.touchdown_detected = true;
  in.now_us += 50000;
  s.sm.tick(in);
  CHECK(s.sm.mode() == Mode::kMotorsOff);  // touchdown -> motors off in the same tick
  CHECK_FALSE(s.sm.output().motors_enabled);
  CHECK_FALSE(s.sm.output().touchdown_armed);
  CHECK(s.sm.outcome() == Outcome::kLanded);
  bool early = false, touchdown = false;
  while (s.sm.pop_event(e)) {
    early |= (e.id == kEvEarlyContact);
    touchdown |= (e.id == kEvTransition && std::strstr(e.text, "touchdown detected") != nullptr);
  }
  CHECK(early);
  CHECK(touchdown);
}

TEST(MissionCore, DescendsOnlyInsideRadialTolerance) {
  Sim s(landing_cfg());
  s.fly_to_hold();
  s.cmd(Command::kStart);
  for (int k = 0; k < 2400 && s.sm.mode() != Mode::kApproach; ++k) s.run(0.05);
  CHECK(s.sm.mode() == Mode::kApproach);
  // Freeze the vehicle 0.3 m off the estimate laterally: the altitude setpoint must not drop.
  s.p[0] += 0.3;
  AutonomyInput in = s.in();
  const double z0 = s.sm.output().setpoint_m[2];
  for (int k = 0; k < 40; ++k) {
    in.now_us += 50000;
    s.sm.tick(in);
  }
  DOUBLES_EQUAL(z0, s.sm.output().setpoint_m[2], 1e-12);
}

TEST(MissionCore, CommandsRejectedInWrongModeWithEvent) {
  Sim s(landing_cfg());
  CHECK_FALSE(s.cmd(Command::kStart));
  CHECK_FALSE(s.cmd(Command::kAbort));
  AutonomyEvent e;
  CHECK(s.sm.pop_event(e));
  CHECK_EQUAL(kEvCmdRejected, e.id);
  s.pose_ok = false;
  CHECK_FALSE(s.cmd(Command::kTakeoff));  // no takeoff without pose
}

TEST(MissionCore, DetectionTimeoutEndsInNoTargetHold) {
  AutonomyConfig c = landing_cfg();
  c.common.detection_timeout_s = 10;
  Sim s(c);
  s.vision_on = false;
  s.fly_to_hold();
  s.cmd(Command::kStart);
  s.run(12);
  CHECK(s.sm.mode() == Mode::kHold);
  CHECK(s.sm.outcome() == Outcome::kNoTarget);
  CHECK(s.sm.output().motors_enabled);
}

// Every ignored waypoint is counted by its reason (AUTONOMY.HK), and RESET_COUNTERS zeroes
// the counts without touching the flight.
TEST(MissionCore, IgnoredWaypointsAreCountedByReasonAndResetKeepsTheFlight) {
  Sim s(landing_cfg());
  s.vision_on = false;
  s.fly_to_hold();
  VisionWaypoint w;
  for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i];
  w.time_us = s.t_us;
  s.sm.on_waypoint(w, s.t_us);  // in hold: the estimate is frozen
  CHECK(s.cmd(Command::kStart));
  s.run(0.5);
  CHECK(s.sm.mode() == Mode::kDetection);
  w.time_us = s.t_us - 3000000;  // 3 s old: waypoint_max_age_s is 1 s
  s.sm.on_waypoint(w, s.t_us);
  CHECK_EQUAL(2u, s.sm.waypoints_ignored());
  CHECK_EQUAL(1u, s.sm.waypoints_too_old());
  CHECK(s.sm.stats().n() == 0);
  s.sm.reset_counters();
  CHECK_EQUAL(0u, s.sm.waypoints_ignored());
  CHECK_EQUAL(0u, s.sm.waypoints_too_old());
  CHECK(s.sm.mode() == Mode::kDetection);
}

TEST(MissionCore, PoseLossGivesEmergencyLandWithMonitorArmed) {
  Sim s(landing_cfg());
  s.fly_to_hold();
  s.cmd(Command::kStart);
  s.run(1);
  s.pose_ok = false;
  s.run(0.2);
  CHECK(s.sm.mode() == Mode::kDetection);  // within the pose-loss timeout: keep going
  s.run(0.3);
  CHECK(s.sm.mode() == Mode::kEmergencyLand);
  CHECK(s.sm.output().blind_descent);
  CHECK(s.sm.output().touchdown_armed);
  s.touch = true;
  s.run(0.2);
  CHECK(s.sm.mode() == Mode::kMotorsOff);
  CHECK(s.sm.outcome() == Outcome::kEmergency);
}

TEST(MissionCore, PoseRegainedDuringEmergencyHolds) {
  Sim s(landing_cfg());
  s.fly_to_hold();
  s.pose_ok = false;
  s.run(0.5);
  CHECK(s.sm.mode() == Mode::kEmergencyLand);
  s.pose_ok = true;
  s.run(0.1);
  CHECK(s.sm.mode() == Mode::kHold);
}

TEST(MissionCore, VisionLossReturnsThenAborts) {
  AutonomyConfig c = landing_cfg();
  c.common.refine.n_min = 1000;  // never converges
  c.common.vision_loss_timeout_s = 2;
  Sim s(c);
  s.fly_to_hold();
  s.cmd(Command::kStart);
  for (int k = 0; k < 2400 && s.sm.mode() != Mode::kRefinement; ++k) s.run(0.05);
  CHECK(s.sm.mode() == Mode::kRefinement);
  s.vision_on = false;
  s.run(2.5);
  CHECK(s.sm.mode() == Mode::kRefinement);  // first strike: back over the mean
  const double z_before = s.p[2];
  s.run(2.0);
  // Second strike: abort (climb), which completes into a hold within this window.
  CHECK(s.sm.mode() == Mode::kAbort || s.sm.mode() == Mode::kHold);
  CHECK(s.sm.outcome() == Outcome::kAborted);
  CHECK(s.p[2] > z_before + 0.2);
}

TEST(MissionCore, OperatorAbortClimbsThenHolds) {
  Sim s(landing_cfg());
  s.fly_to_hold();
  s.cmd(Command::kStart);
  s.run(2);
  const double z0 = s.p[2];
  CHECK(s.cmd(Command::kAbort));
  CHECK(s.sm.mode() == Mode::kAbort);
  DOUBLES_EQUAL(z0 + 0.5, s.sm.output().setpoint_m[2], 1e-9);
  s.run(3);
  CHECK(s.sm.mode() == Mode::kHold);
  CHECK(s.sm.outcome() == Outcome::kAborted);
}

TEST(MissionCore, LandHereArmsMonitorAndLands) {
  Sim s(landing_cfg());
  s.fly_to_hold();
  s.target[0] = s.p[0];
  s.target[1] = s.p[1];
  CHECK(s.cmd(Command::kLandHere));
  CHECK(s.sm.output().touchdown_armed);
  s.run(20);
  CHECK(s.sm.mode() == Mode::kMotorsOff);
}

TEST(MissionCore, SameSeedSameVantageSequence) {
  Sim a(landing_cfg()), b(landing_cfg());
  for (Sim* s : {&a, &b}) {
    s->fly_to_hold();
    s->cmd(Command::kStart);
    s->run(30);
  }
  DOUBLES_EQUAL(a.p[0], b.p[0], 0);
  DOUBLES_EQUAL(a.sm.stats().mean()[1], b.sm.stats().mean()[1], 0);
}

namespace {
AutonomyConfig ingress_cfg() {
  AutonomyConfig c = landing_cfg();
  c.common.mission = MissionKind::kIngress;
  c.ingress.ingress_yaw_rad = M_PI / 2;  // wall ahead along +y
  c.common.search_count = 2;
  const double pts[2][3] = {{-1, 0, 1.2}, {3, 0, 1.2}};
  std::memcpy(c.common.search_m, pts, sizeof(pts));
  return c;
}
}  // namespace

TEST(MissionCore, IngressFlyThroughWhenOpeningFits) {
  Sim s(ingress_cfg());
  s.target[0] = 1.0;
  s.target[1] = 1.5;
  s.target[2] = 1.2;
  s.has_size = true;
  s.vision_needs_proximity = false;
  s.fly_to_hold();
  s.cmd(Command::kStart);
  s.run(120);
  CHECK(s.sm.outcome() == Outcome::kPassed);
  CHECK(s.sm.mode() == Mode::kIngressDone);
  CHECK(s.p[1] > s.target[1] + ingress_cfg().ingress.beyond_m - 0.1);  // beyond the wall plane
  DOUBLES_EQUAL(s.target[0], s.p[0], 0.12);
  DOUBLES_EQUAL(0.6, s.sm.ingress().width().mean(), 0.01);
}

TEST(MissionCore, IngressRefusesOpeningTooSmall) {
  Sim s(ingress_cfg());
  s.target[1] = 1.5;
  s.target[2] = 1.2;
  s.has_size = true;
  s.width = 0.40;  // vehicle 0.45 + 2 x 0.05
  s.vision_needs_proximity = false;
  s.fly_to_hold();
  s.cmd(Command::kStart);
  s.run(60);
  CHECK(s.sm.outcome() == Outcome::kRefused);
  CHECK(s.sm.mode() == Mode::kHold);
  CHECK(s.p[1] < 1.0);  // never went near the wall plane
}

TEST(MissionCore, IngressPlainWallIsNoTarget) {
  AutonomyConfig c = ingress_cfg();
  c.common.detection_timeout_s = 8;
  Sim s(c);
  s.vision_on = false;
  s.fly_to_hold();
  s.cmd(Command::kStart);
  s.run(10);
  CHECK(s.sm.outcome() == Outcome::kNoTarget);
}

// Views from aside cut the top and pull the aim toward the camera: with max_view_offset_m the
// refinement uses only waypoints seen from near above them, and the search line's (far)
// detection waypoint only seeds the first vantage point.
TEST(MissionCore, RefinementUsesOnlyNearViewsAndDropsTheDetectionSeed) {
  AutonomyConfig c = landing_cfg();
  c.landing.max_view_offset_m = 0.15;
  c.common.refine.cutoff_m = 0.2;  // tables/autonomy.toml: vantage points near the mean
  c.common.refine.max_sigma_m = 0.15;
  Sim s(c);
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  // Detection from 0.9 m aside: the waypoint is off by 0.3 m (as a cut view gives).
  const double far_wp[3] = {s.target[0] - 0.3, s.target[1], s.target[2]};
  for (int k = 0; k < 200 && s.sm.mode() == Mode::kDetection; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    const double d = std::hypot(s.p[0] - s.target[0], s.p[1] - s.target[1]);
    if (d < 1.0) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      for (int i = 0; i < 3; ++i) w.position_m[i] = far_wp[i];
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kRefinement);
  // In refinement, views from aside are biased toward the vehicle; near views are unbiased.
  s.vision_on = false;
  std::uint32_t aside_before = s.sm.waypoints_aside();
  for (int k = 0; k < 2400 && s.sm.mode() == Mode::kRefinement; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    if (k % 4 == 0) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      const double dx = s.p[0] - s.target[0], dy = s.p[1] - s.target[1];
      const bool aside = std::hypot(dx, dy) > 0.3;  // vision_eval --track: cut views beyond ~0.3 m
      for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i] + 0.003 * s.noise.normal();
      if (aside) { w.position_m[0] += 0.5 * dx; w.position_m[1] += 0.5 * dy; }
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  double est[3];
  CHECK(s.sm.final_estimate(est));
  // Neither the 0.3 m detection seed nor the views from aside moved the estimate much (without
  // the gate: 91 mm; the gate sees the vehicle a tick late at this kinematic 1 m/s, ~20 mm).
  const double err = std::hypot(est[0] - s.target[0], est[1] - s.target[1]);
  CHECK_TEXT(err < 0.03, ("estimate error " + std::to_string(err)).c_str());
  CHECK(s.sm.waypoints_aside() > aside_before);
}

// Views that tracked features over only part of the top give a shorter footprint and an aim
// point off the top's centre by up to half of what is missing. Here every view from the -x side
// of the top sees 0.31 of its 0.44 m and aims 0.065 m off; the others see it whole. With
// max_fragment_bias_m the refinement leaves those views out, and the waypoints taken before
// the top's size was known are dropped once it is: the estimate stays on the centre.
namespace {
double landing_error_with_fragments(double max_fragment_bias_m, std::uint32_t& fragments_ignored) {
  AutonomyConfig c = landing_cfg();
  c.landing.max_fragment_bias_m = max_fragment_bias_m;
  c.common.refine.n_min = 24;  // tables/autonomy.toml: the whole top's views agree over seconds
  Sim s(c);
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  s.vision_on = false;
  for (int k = 0; k < 4000 && s.sm.mode() != Mode::kApproach; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    const double dx = s.p[0] - s.target[0], dy = s.p[1] - s.target[1];
    if (k % 4 == 0 && std::hypot(dx, dy) < 1.0) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i] + 0.002 * s.noise.normal();
      const bool part = dx < 0;
      w.footprint_long_m = (part ? 0.31 : 0.44) + 0.003 * s.noise.normal();
      w.footprint_short_m = 0.27 + 0.003 * s.noise.normal();
      if (part) w.position_m[0] -= 0.065;
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  double est[3] = {0, 0, 0};
  CHECK(s.sm.final_estimate(est));
  fragments_ignored = s.sm.waypoints_fragment();
  return std::hypot(est[0] - s.target[0], est[1] - s.target[1]);
}
}  // namespace

TEST(MissionCore, ViewsOfPartOfTheTopAreLeftOutOfTheEstimate) {
  std::uint32_t ignored_on = 0, ignored_off = 0;
  const double err_on_m = landing_error_with_fragments(0.02, ignored_on);
  const double err_off_m = landing_error_with_fragments(0.0, ignored_off);
  CHECK_TEXT(err_on_m < 0.01, ("estimate error with the fragment gate " + std::to_string(err_on_m)).c_str());
  CHECK_TEXT(err_off_m > 0.015, ("estimate error without it " + std::to_string(err_off_m)).c_str());
  CHECK(ignored_on > 0);
  CHECK_EQUAL(0u, ignored_off);
}

// Platform c leaves the 0.15 m gear 33 mm to each edge when squared and 2 mm at 45 degrees:
// the approach turns to the nearest heading square to the top's sides (yaw modulo pi/2) and
// the drop waits for it.
TEST(MissionCore, ApproachSquaresTheGearToThePlatformBeforeTheDrop) {
  AutonomyConfig c = landing_cfg();
  c.landing.align_gear_yaw = true;
  c.landing.yaw_tol_rad = 0.03;
  Sim s(c);
  // The vehicle's yaw lags the setpoint (the kinematic sim copies it each step): hold it at
  // the start heading to see the drop wait.
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  const double plat_yaw = 70.0 * M_PI / 180.0;  // landing_c's yaw; same top as -20 or 160 deg
  for (int k = 0; k < 4000 && s.sm.mode() != Mode::kApproach; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    if (k % 4 == 0 && std::hypot(s.p[0] - s.target[0], s.p[1] - s.target[1]) < 1.0) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i] + 0.002 * s.noise.normal();
      w.has_platform_yaw = true;
      // The footprint reports its first side in [0, pi/2): 70 deg, or 160 deg seen as 70.
      w.platform_yaw_rad = std::fmod(plat_yaw + 0.01 * s.noise.normal() + (k % 8 == 0 ? M_PI / 2 : 0.0), M_PI / 2);
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  // From heading 0 the nearest square heading is -20 deg (not +70).
  DOUBLES_EQUAL(-20.0 * M_PI / 180.0, s.sm.output().yaw_rad, 0.01);
  double g = 0;
  CHECK(s.sm.landing().gear_yaw(0.0, g));
  DOUBLES_EQUAL(-20.0 * M_PI / 180.0, g, 0.01);
  CHECK(s.sm.landing().gear_yaw(M_PI / 2, g));
  DOUBLES_EQUAL(70.0 * M_PI / 180.0, g, 0.01);
  // Over the estimate and low enough, but still at heading 0: no drop.
  for (int k = 0; k < 400; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    s.yaw = 0.0;
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  // Turned: the drop follows.
  for (int k = 0; k < 400 && s.sm.mode() == Mode::kApproach; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kFinalDescent || s.sm.mode() == Mode::kTouchdown || s.sm.mode() == Mode::kMotorsOff);
}

// A few waypoints from pairs with a wrong baseline are 5-10 cm off in depth: the final height
// is the median of the accepted waypoints, not their mean.
TEST(MissionCore, FinalHeightIsTheMedianOfTheWaypoints) {
  Sim s(landing_cfg());
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  int k = 0;
  for (; k < 4000 && s.sm.mode() != Mode::kApproach; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    if (k % 4 == 0 && std::hypot(s.p[0] - s.target[0], s.p[1] - s.target[1]) < 1.0) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i] + 0.001 * s.noise.normal();
      if ((k / 4) % 4 == 1) w.position_m[2] -= 0.08;  // one in four from a bad baseline
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  double est[3];
  CHECK(s.sm.final_estimate(est));
  // The mean would sit ~20 mm low.
  DOUBLES_EQUAL(s.target[2], est[2], 0.005);
}

// A setpoint that jumps to each vantage point makes the position loop accelerate to 0.3-0.6
// m/s and tilt, and views taken so were 60-90 mm off on platforms a/b. With refine_speed_mps
// the setpoint moves along each leg at that speed, from the vehicle (not the search point it
// was flying to) to the first vantage point and then end to end.
TEST(MissionCore, LandingRefinementFliesLegsAtTheRefineSpeed) {
  AutonomyConfig c = landing_cfg();
  c.landing.refine_speed_mps = 0.1;
  c.common.refine_dwell_s = 0.0;
  c.common.refine.cutoff_m = 0.2;
  c.common.refine.min_sigma_m = 0.12;
  c.common.refine.max_sigma_m = 0.15;
  Sim s(c);
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  for (int k = 0; k < 2000 && s.sm.mode() == Mode::kDetection; ++k) s.run(0.05);
  CHECK(s.sm.mode() == Mode::kRefinement);
  // The first refinement setpoint is where the vehicle is, not the search point ahead.
  double prev[3] = {s.sm.output().setpoint_m[0], s.sm.output().setpoint_m[1], s.sm.output().setpoint_m[2]};
  DOUBLES_EQUAL(0.0, std::hypot(prev[0] - s.p[0], prev[1] - s.p[1]), 0.06);
  double max_step_m = 0, path_m = 0;
  std::uint64_t t0_us = s.t_us;
  for (int k = 0; k < 4000 && s.sm.mode() == Mode::kRefinement; ++k) {
    s.run(0.05);
    if (s.sm.mode() != Mode::kRefinement) break;
    const double* sp = s.sm.output().setpoint_m;
    const double step = std::sqrt((sp[0] - prev[0]) * (sp[0] - prev[0]) + (sp[1] - prev[1]) * (sp[1] - prev[1]) +
                                  (sp[2] - prev[2]) * (sp[2] - prev[2]));
    max_step_m = std::fmax(max_step_m, step);
    path_m += step;
    for (int i = 0; i < 3; ++i) prev[i] = sp[i];
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  // 0.1 m/s x 50 ms per tick (a jump is 0.1-0.3 m).
  CHECK_TEXT(max_step_m <= 0.1 * 0.05 + 1e-9, ("largest setpoint step " + std::to_string(max_step_m)).c_str());
  // ... and it still travels between vantage points (not parked on the mean).
  const double refine_s = static_cast<double>(s.t_us - t0_us) * 1e-6;
  CHECK_TEXT(path_m > 0.5 * 0.1 * refine_s, ("path " + std::to_string(path_m)).c_str());
  double est[3];
  CHECK(s.sm.final_estimate(est));
  CHECK(std::hypot(est[0] - s.target[0], est[1] - s.target[1]) < 0.02);
}

namespace {
// Refinement in which the vehicle first moves fast (0.5 m/s) with every view 0.1 m off, then
// slowly (0.05 m/s) with true views; returns the final lateral estimate error.
double fast_then_slow_refinement(double max_speed_mps, std::uint32_t* fast_out) {
  AutonomyConfig c = landing_cfg();
  c.landing.landing_max_speed_mps = max_speed_mps;
  c.common.max_per_vantage = 1000;  // the vehicle here does not follow the vantage points
  Sim s(c);
  s.wp_noise = 0.002;
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  for (int k = 0; k < 2000 && s.sm.mode() == Mode::kDetection; ++k) s.run(0.05);
  CHECK(s.sm.mode() == Mode::kRefinement);
  s.p[0] = s.target[0] - 0.3;
  s.p[1] = s.target[1];
  for (int k = 0; k < 800 && s.sm.mode() == Mode::kRefinement; ++k) {
    const bool fast = k < 60;
    s.p[0] += (fast ? 0.5 : 0.05) * 0.05 * (k % 40 < 20 ? 1 : -1);
    s.t_us += 50000;
    VisionWaypoint w;
    w.time_us = s.t_us - 20000;
    w.ref_time_us = w.time_us - 500000;
    for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i] + 0.002 * s.noise.normal();
    if (fast) w.position_m[0] += 0.1;
    s.sm.on_waypoint(w, s.t_us);
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  *fast_out = s.sm.waypoints_fast();
  double est[3];
  CHECK(s.sm.final_estimate(est));
  return std::hypot(est[0] - s.target[0], est[1] - s.target[1]);
}
}  // namespace

// Views taken while the vehicle moves fast (the deceleration from the search line, a gust)
// are 60-100 mm off on platforms a/b: with landing_max_speed_mps they are not used.
TEST(MissionCore, LandingRefinementIgnoresViewsTakenAtSpeed) {
  std::uint32_t fast = 0;
  const double err_gated = fast_then_slow_refinement(0.2, &fast);
  CHECK(fast > 40);
  CHECK_TEXT(err_gated < 0.01, ("gated estimate error " + std::to_string(err_gated)).c_str());
  const double err_open = fast_then_slow_refinement(0.0, &fast);
  CHECK_EQUAL(0u, fast);
  CHECK_TEXT(err_open > 0.03, ("ungated estimate error " + std::to_string(err_open)).c_str());
}

TEST(MissionCore, LandingSpeedGateMustLieAboveTheRefineSpeed) {
  AutonomyConfig c = landing_cfg();
  c.landing.refine_speed_mps = 0.1;
  c.landing.landing_max_speed_mps = 0.1;
  const char* why = nullptr;
  CHECK_FALSE(MissionCore::config_valid(c, &why));
  STRCMP_CONTAINS("landing_max_speed_mps", why);
  c.landing.landing_max_speed_mps = 0.2;
  CHECK(MissionCore::config_valid(c, &why));
  // A negative speed is refused by the table schema (test_autonomy_schema_ranges.cpp).
}

namespace {
// Refinement where one waypoint in four is 80 mm off in x (a top cut by the frame); returns the
// final lateral estimate error.
double lateral_error_with_outliers(bool median_xy) {
  AutonomyConfig c = landing_cfg();
  c.landing.median_xy = median_xy;
  c.common.refine.eps_horz_m = 0.03;  // converge while the outliers still weigh in the mean
  Sim s(c);
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  for (int k = 0; k < 4000 && s.sm.mode() != Mode::kApproach; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    if (k % 4 == 0 && std::hypot(s.p[0] - s.target[0], s.p[1] - s.target[1]) < 1.0) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i] + 0.001 * s.noise.normal();
      if ((k / 4) % 4 == 1) w.position_m[0] += 0.08;
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  double est[3];
  CHECK(s.sm.final_estimate(est));
  // The approach flies to the final estimate.
  DOUBLES_EQUAL(est[0], s.sm.output().setpoint_m[0], 1e-9);
  return std::hypot(est[0] - s.target[0], est[1] - s.target[1]);
}
}  // namespace

TEST(MissionCore, WithMedianXyTheFinalLateralEstimateIsTheMedianOfTheWaypoints) {
  const double err_median = lateral_error_with_outliers(true);
  CHECK_TEXT(err_median < 0.004, ("median estimate error " + std::to_string(err_median)).c_str());
  // The mean carries a quarter of the 80 mm.
  const double err_mean = lateral_error_with_outliers(false);
  CHECK_TEXT(err_mean > 0.012, ("mean estimate error " + std::to_string(err_mean)).c_str());
}

namespace {
// Landing refinement from a detection seed `seed_off_m` to the side of the true centre, with a
// vision that gives the true centre only from within `view_range_m` of it (farther aside the top
// is cut by the frame border: no waypoint, as vision's at_edge). Returns the mode refinement
// ended in (or kRefinement if it had not ended after 60 s) and the first vantage point;
// seed_ring_m is the seed ring's radius (seed_ring_radius_m, 0: off).
Mode refine_from_offset_seed(std::uint64_t rng_seed, double seed_off_m, double view_range_m, double seed_ring_m,
                             double first_vantage_out[2]) {
  AutonomyConfig c = landing_cfg();
  c.landing.seed_ring_radius_m = seed_ring_m;
  c.common.rng_seed = rng_seed;
  c.landing.refine_speed_mps = 0.1;
  c.common.refine_dwell_s = 0.0;
  c.common.refine.cutoff_m = 0.2;  // tables/autonomy.toml
  c.common.refine.min_sigma_m = 0.12;
  c.common.refine.max_sigma_m = 0.15;
  c.landing.max_view_offset_m = 0.2;
  c.common.max_per_vantage = 2;
  c.common.vision_loss_timeout_s = 6.0;
  Sim s(c);
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  const double seed_wp[3] = {s.target[0] - seed_off_m, s.target[1], s.target[2]};
  for (int k = 0; k < 1200 && s.sm.mode() == Mode::kDetection; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    if (k % 4 == 0 && std::hypot(s.p[0] - s.target[0], s.p[1] - s.target[1]) < 1.0) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      for (int i = 0; i < 3; ++i) w.position_m[i] = seed_wp[i];
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kRefinement);
  first_vantage_out[0] = first_vantage_out[1] = 1e9;
  bool first_leg = true;
  double prev_sp[2] = {s.sm.output().setpoint_m[0], s.sm.output().setpoint_m[1]}, prev_step[2] = {0, 0};
  for (int k = 0; k < 1200 && s.sm.mode() == Mode::kRefinement; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    if (k % 2 == 0 && std::hypot(s.p[0] - s.target[0], s.p[1] - s.target[1]) < view_range_m) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i] + 0.002 * s.noise.normal();
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
    const double* sp = s.sm.output().setpoint_m;
    const double step[2] = {sp[0] - prev_sp[0], sp[1] - prev_sp[1]};
    // The first leg ends where the setpoint turns onto the next leg (dwell 0: it never stops).
    const double turn = step[0] * prev_step[1] - step[1] * prev_step[0];
    const double along = step[0] * prev_step[0] + step[1] * prev_step[1];
    if (first_leg && k > 2 && (std::fabs(turn) > 0.2 * std::fabs(along) || along < 0)) {
      first_vantage_out[0] = prev_sp[0];
      first_vantage_out[1] = prev_sp[1];
      first_leg = false;
    }
    prev_sp[0] = sp[0];
    prev_sp[1] = sp[1];
    prev_step[0] = step[0];
    prev_step[1] = step[1];
  }
  return s.sm.mode();
}
}  // namespace

// Seed 64 b_run10 (platform b, 43 x 28 cm at 1.3 m): the detection seed was 0.21 m off, the
// draws around it all stayed 0.17-0.2 m from the top along the image's short side, every view
// was at_edge, and the second vision loss aborted with one waypoint. With the seed ring the
// vantage points after the first loss go round the seed at 0.15 m, one of them within the
// range from which the top is whole in the view, and refinement converges on the top.
TEST(MissionCore, AfterAVisionLossOnTheSeedTheRingAroundItFindsTheTop) {
  const double seed_off_m = 0.21, view_range_m = 0.12;
  double first[2];
  std::uint32_t converged_ring = 0, converged_draws = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    converged_ring += (refine_from_offset_seed(seed, seed_off_m, view_range_m, 0.15, first) == Mode::kApproach);
    converged_draws += (refine_from_offset_seed(seed, seed_off_m, view_range_m, 0.0, first) == Mode::kApproach);
  }
  CHECK_EQUAL(8u, converged_ring);
  CHECK_TEXT(converged_draws < 8u, ("without the ring converged " + std::to_string(converged_draws)).c_str());
}

// The ring is only for a seed that vision never confirmed: a flight whose near views are in
// flies the same with and without it (nothing to search for).
TEST(MissionCore, TheSeedRingDoesNotChangeAFlightThatSeesTheTop) {
  double a[2], b[2];
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Mode ma = refine_from_offset_seed(seed, 0.05, 1.0, 0.0, a);
    const Mode mb = refine_from_offset_seed(seed, 0.05, 1.0, 0.15, b);
    CHECK(ma == Mode::kApproach);
    CHECK(mb == ma);
    DOUBLES_EQUAL(a[0], b[0], 1e-12);
    DOUBLES_EQUAL(a[1], b[1], 1e-12);
  }
}

namespace {
// Refinement where 60 % of the views give the platform's true yaw (47.6 deg, +-1 deg) and the
// rest one of three wrong directions (62, 65, 5 deg), as vision's footprint yaw on seed 3
// run 5; returns the squared gear heading's error against the true yaw, modulo 90 deg.
double gear_yaw_error_deg(bool robust) {
  AutonomyConfig c = landing_cfg();
  c.landing.align_gear_yaw = true;
  c.landing.gear_yaw_robust = robust;
  Sim s(c);
  s.fly_to_hold();
  CHECK(s.cmd(Command::kStart));
  const double true_deg = 47.6, wrong_deg[3] = {62.0, 65.0, 5.0};
  int view = 0;
  for (int k = 0; k < 4000 && s.sm.mode() != Mode::kApproach; ++k) {
    s.t_us += 50000;
    s.step_vehicle(0.05);
    if (k % 4 == 0 && std::hypot(s.p[0] - s.target[0], s.p[1] - s.target[1]) < 1.0) {
      VisionWaypoint w;
      w.time_us = s.t_us - 20000;
      for (int i = 0; i < 3; ++i) w.position_m[i] = s.target[i] + 0.002 * s.noise.normal();
      w.has_platform_yaw = true;
      const double deg = view % 5 < 3 ? true_deg + s.noise.normal() : wrong_deg[view % 3];
      w.platform_yaw_rad = deg * M_PI / 180.0;
      ++view;
      s.sm.on_waypoint(w, s.t_us);
    }
    s.sm.tick(s.in());
  }
  CHECK(s.sm.mode() == Mode::kApproach);
  double g = 0;
  CHECK(s.sm.landing().gear_yaw(0.0, g));
  return std::fabs(std::remainder(g * 180.0 / M_PI - true_deg, 90.0));
}
}  // namespace

// Platform c leaves the gear 33 mm to each edge when squared; 17 deg off (the circular mean of
// seed 3 run 5's multi-modal view yaws) with an 11 mm estimate error put a foot over the edge.
TEST(MissionCore, GearYawIsTheRobustCentreOfTheViewYaws) {
  const double err_robust = gear_yaw_error_deg(true);
  CHECK_TEXT(err_robust < 1.0, ("robust yaw error deg " + std::to_string(err_robust)).c_str());
  const double err_mean = gear_yaw_error_deg(false);
  CHECK_TEXT(err_mean > 3.0, ("mean yaw error deg " + std::to_string(err_mean)).c_str());
}

namespace {
// At the threshold height the vehicle swings about the estimate along x as in gusts, x(t) =
// bias + 12 mm sin(2 pi t / 2 s): never inside 8 mm for 0.5 s on end (0.46 s per crossing
// with no bias). Returns the seconds to the drop (-1: none in 20 s) and, at the drop, the
// present and predicted (0.25 s ahead) offsets.
double seconds_to_drop_in_gusts(double relax_after_s, double bias_m, double* off_at_drop_m, double* pred_at_drop_m) {
  AutonomyConfig c = landing_cfg();
  c.landing.radial_tol_m = 0.03;
  c.landing.drop_radial_tol_m = 0.008;
  c.landing.drop_settle_s = 0.5;
  c.landing.drop_relax_after_s = relax_after_s;
  c.landing.drop_gust_tol_m = 0.015;
  c.landing.drop_predict_s = 0.25;
  c.landing.approach_timeout_s = 60;
  Sim s(c);
  AutonomyInput in = hold_at_threshold(s, 0.0);
  double est[3];
  CHECK(s.sm.final_estimate(est));
  const std::uint64_t t0_us = in.now_us;
  for (int k = 0; k < 400; ++k) {  // 20 s at 20 Hz
    in.now_us += 50000;
    const double t_s = static_cast<double>(in.now_us - t0_us) * 1e-6;
    const double w = 2.0 * M_PI / 2.0;
    in.position_m[0] = est[0] + bias_m + 0.012 * std::sin(w * t_s);
    s.sm.tick(in);
    if (s.sm.mode() == Mode::kFinalDescent) {
      *off_at_drop_m = std::fabs(in.position_m[0] - est[0]);
      *pred_at_drop_m = std::fabs(in.position_m[0] + 0.012 * w * std::cos(w * t_s) * 0.25 - est[0]);
      return t_s;
    }
    CHECK(s.sm.mode() == Mode::kApproach);
  }
  return -1.0;
}
}  // namespace

// Gusty seed 21: the position loop holds the vehicle 20-25 mm from the estimate at p50 and the
// strict rule (inside 8 mm for 0.5 s) is never met: 4-7 of 20 runs timed out in approach. After
// drop_relax_after_s a gust lull will do: mean offset over 0.5 s inside 8 mm, present and
// predicted offset inside 15 mm. A steady 20 mm push (mean off) still never drops.
TEST(MissionCore, InGustsTheDropWaitsForALullAfterABoundedWait) {
  double off = 0, pred = 0;
  CHECK_EQUAL(-1.0, seconds_to_drop_in_gusts(0.0, 0.0, &off, &pred));  // strict only: never
  const double t_drop_s = seconds_to_drop_in_gusts(8.0, 0.0, &off, &pred);
  CHECK_TEXT(t_drop_s >= 8.0 && t_drop_s <= 12.0, ("drop after " + std::to_string(t_drop_s)).c_str());
  CHECK(off <= 0.015);
  CHECK(pred <= 0.015 + 1e-3);  // the predictor's velocity is a 0.2 s difference
  CHECK_EQUAL(-1.0, seconds_to_drop_in_gusts(8.0, 0.020, &off, &pred));  // held off: never
}

// Autonomy, ingress mission: the refinement sweep along the wall (alternating sides, bounded
// offset and speed, so the forward camera always has a baseline across its axis and keeps the
// opening in view), the median opening size used by the fit check, and the fly-through.
// Flown against a kinematic vehicle that follows the setpoint at bounded speed.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "ingress_test_config.hpp"
#include "mission_core.hpp"

using namespace autonomy;

namespace {

// Wall along world x at y = 3, camera facing +y (yaw 90 deg); opening centre (0.4, 3, 1.2).
AutonomyConfig cfg() {
  AutonomyConfig c = ingress_test_config();
  c.common.search_count = 2;
  const double pts[2][3] = {{-1.0, 1.5, 1.2}, {2.0, 1.5, 1.2}};
  std::memcpy(c.common.search_m, pts, sizeof(pts));
  c.ingress.sweep_min_m = 0.12;
  c.ingress.sweep_max_m = 0.25;
  c.ingress.sweep_speed_mps = 0.25;
  return c;
}

struct Flight {
  MissionCore sm;
  double p[3] = {0, 0, 0};
  std::uint64_t t_us = 0;
  double opening[3] = {0.4, 3.0, 1.2};
  double width = 0.6, height = 0.6;
  int wide_every = 0;  // every n-th waypoint measures the room's edge: width 1.07 m
  // One edge on the room behind the opening: in 3 of every 10 views the bottom edge, in 3
  // others the top edge, is this far inside the opening (the box shrinks from that side).
  double shrink_m = 0;
  int n_wp = 0;
  bool vision_on = true;
  // Vision's ingress reference rule: no result while the camera moves mostly along its axis
  // (towards the wall: here +y) rather than across it (baseline along > 0.5 x across).
  bool axial_blind = false;
  // The vehicle flies this far above its setpoint (SIL: it rises 5-12 cm at the sweep's
  // reversals), so it arrives at a vantage point still off it in height.
  double z_bias_m = 0;
  int vision_lost_events = 0;
  double ref_age_s = 0.5;  // the pair's reference frame this much older than its current frame
  // The wall faces this far from the heading hint (rad, about the opening's centre); every
  // waypoint then carries the wall's normal. 0 with has_normal false: no normal measured.
  double wall_off_rad = 0;
  bool has_normal = false;
  double normal_err_rad = 0;  // the reported normal turned this far from the true one
  // Views taken from more than 0.15 m above or below the opening's centre read its height this
  // much low and its centre half of it low (the room behind seen past the sill).
  double off_level_height_err_m = 0;
  double first_view_z_err_m = 0;  // the views in detection read the centre this far off
  // Pass log: the vehicle's along-wall and vertical offset from the opening's centre where it
  // first crossed the wall plane, and the transit's setpoint yaw.
  bool crossed = false;
  double cross_along_m = 0, cross_vert_m = 0, transit_yaw_rad = 0, prev_ahead_m = 0;
  double facing_rad() const { return M_PI / 2 + wall_off_rad; }
  // Vehicle distance in front of the wall (along its facing direction) and along it.
  double ahead_m() const {
    return std::cos(facing_rad()) * (opening[0] - p[0]) + std::sin(facing_rad()) * (opening[1] - p[1]);
  }
  double along_m() const {
    return -std::sin(facing_rad()) * (p[0] - opening[0]) + std::cos(facing_rad()) * (p[1] - opening[1]);
  }
  // Pose latency model: a pair whose two exposures saw different velocities has its wall depth
  // off by this much per m/s of velocity change (towards the camera).
  double depth_err_per_dv_m = 0.0;
  std::vector<double> v_t, v_x, v_y;  // vehicle velocity log (x along the wall)
  // Refinement log: setpoint positions and times.
  std::vector<double> sp_x, sp_y, sp_z, sp_t;
  // Detection log: setpoint and vehicle along the search line.
  std::vector<double> det_sp_x, det_t, det_p_x;
  explicit Flight(const AutonomyConfig& c) : sm(c) {}
  AutonomyInput in() const {
    AutonomyInput i;
    i.ready = all_ready();
    i.now_us = t_us;
    i.pose_valid = true;
    for (int k = 0; k < 3; ++k) i.position_m[k] = p[k];
    i.yaw_rad = sm.output().yaw_rad;
    return i;
  }
  void step(double dt) {
    const AutonomyOutput& o = sm.output();
    if (!o.motors_enabled) return;
    double d[3], n = 0;
    for (int k = 0; k < 3; ++k) {
      d[k] = o.setpoint_m[k] + (k == 2 ? z_bias_m : 0.0) - p[k];
      n += d[k] * d[k];
    }
    n = std::sqrt(n);
    const double s = std::fmin(n, 1.0 * dt);
    const double x0 = p[0], y0 = p[1];
    for (int k = 0; k < 3; ++k) p[k] += n > 1e-12 ? d[k] / n * s : 0;
    v_t.push_back(t_us * 1e-6);
    v_x.push_back((p[0] - x0) / dt);
    v_y.push_back((p[1] - y0) / dt);
  }
  double v_at(const std::vector<double>& v, double t_s) const {
    for (std::size_t i = v_t.size(); i-- > 0;)
      if (v_t[i] <= t_s) return v[i];
    return 0.0;
  }
  double vx_at(double t_s) const { return v_at(v_x, t_s); }
  void run(double seconds) {
    const int n = static_cast<int>(seconds * 20);
    for (int k = 0; k < n; ++k) {
      t_us += 50000;
      step(0.05);
      const bool axial = axial_blind && !v_t.empty() && std::fabs(v_y.back()) > 0.5 * std::fabs(v_x.back());
      if (vision_on && !axial && k % 2 == 0 && std::fabs(along_m()) < 0.8 && ahead_m() > 0) {
        VisionWaypoint w;
        w.time_us = t_us - 30000;
        w.ref_time_us = w.time_us - static_cast<std::uint64_t>(ref_age_s * 1e6);
        for (int i = 0; i < 3; ++i) w.position_m[i] = opening[i];
        w.position_m[1] -= depth_err_per_dv_m * std::fabs(vx_at(w.time_us * 1e-6) - vx_at(w.ref_time_us * 1e-6));
        w.position_m[0] += 0.004 * ((n_wp % 5) - 2);
        w.has_size = true;
        ++n_wp;
        w.width_m = (wide_every > 0 && n_wp % wide_every == 0) ? 1.07 : width + 0.002 * ((n_wp % 3) - 1);
        w.height_m = height;
        if (has_normal) {
          w.has_wall_normal = true;
          w.wall_normal[0] = -std::cos(facing_rad() + normal_err_rad);
          w.wall_normal[1] = -std::sin(facing_rad() + normal_err_rad);
        }
        if (std::fabs(p[2] - opening[2]) > 0.15) {
          w.height_m -= off_level_height_err_m;
          w.position_m[2] -= 0.5 * off_level_height_err_m;
        }
        if (sm.mode() == Mode::kDetection) w.position_m[2] += first_view_z_err_m;
        if (shrink_m > 0 && n_wp % 10 < 6) {
          w.height_m -= shrink_m;
          w.position_m[2] += (n_wp % 10 < 3 ? 0.5 : -0.5) * shrink_m;  // bottom up / top down
        }
        sm.on_vision_frame(w.time_us);
        sm.on_waypoint(w, t_us);
      }
      sm.tick(in());
      if (sm.mode() == Mode::kRefinement) {
        sp_x.push_back(sm.output().setpoint_m[0]);
        sp_y.push_back(sm.output().setpoint_m[1]);
        sp_z.push_back(sm.output().setpoint_m[2]);
        sp_t.push_back(t_us * 1e-6);
      }
      if (sm.mode() == Mode::kIngressTransit) transit_yaw_rad = sm.output().yaw_rad;
      const double ahead = ahead_m();
      if (!crossed && prev_ahead_m > 0 && ahead <= 0) {
        crossed = true;
        cross_along_m = along_m();
        cross_vert_m = p[2] - opening[2];
      }
      prev_ahead_m = ahead;
      if (sm.mode() == Mode::kDetection) {
        det_sp_x.push_back(sm.output().setpoint_m[0]);
        det_t.push_back(t_us * 1e-6);
        det_p_x.push_back(p[0]);
      }
      AutonomyEvent e;
      while (sm.pop_event(e)) {
        if (e.id == kEvVisionLost) ++vision_lost_events;
      }
      if (sm.mode() == Mode::kIngressDone || (sm.outcome() != Outcome::kNone && sm.mode() == Mode::kHold)) return;
    }
  }
  void start() {
    CHECK(sm.command(Command::kTakeoff, in()));
    run(6);
    CHECK(sm.mode() == Mode::kHold);
    CHECK(sm.command(Command::kStart, in()));
  }
};

}  // namespace

TEST_GROUP(IngressMedian) {};

TEST(IngressMedian, MedianIgnoresAFewWildSamples) {
  ScalarMedian m;
  DOUBLES_EQUAL(0.0, m.median(), 0);
  for (int i = 0; i < 9; ++i) m.add(0.60 + 0.001 * i);
  m.add(1.07);
  m.add(1.10);
  DOUBLES_EQUAL(0.605, m.median(), 1e-9);  // 11 samples, middle one
  m.add(0.0);
  DOUBLES_EQUAL(0.6045, m.median(), 1e-9);  // even count: mean of the two middle ones
  CHECK_EQUAL(12u, m.n());
}

TEST(IngressMedian, KeepsTheNewestSamplesWhenFull) {
  ScalarMedian m;
  for (std::uint32_t i = 0; i < ScalarMedian::kCap; ++i) m.add(5.0);
  for (std::uint32_t i = 0; i < ScalarMedian::kCap; ++i) m.add(1.0);
  CHECK_EQUAL(ScalarMedian::kCap, m.n());
  DOUBLES_EQUAL(1.0, m.median(), 0);
}

TEST_GROUP(IngressSweep) {};

TEST(IngressSweep, LegsAlternateAroundTheMeanWithinTheViewCapAtBoundedSpeed) {
  AutonomyConfig c = cfg();
  c.common.refine.n_min = 40;  // stay in refinement long enough to see several legs
  c.common.refine.eps_horz_m = 1e-6;
  Flight f(c);
  f.start();
  f.run(40);
  CHECK(f.sp_x.size() > 200);
  // Setpoint speed along the wall never above the sweep speed (after the first tick).
  double vmax = 0;
  for (std::size_t i = 2; i < f.sp_x.size(); ++i) {
    const double dt = f.sp_t[i] - f.sp_t[i - 1];
    if (dt > 0) vmax = std::fmax(vmax, std::fabs(f.sp_x[i] - f.sp_x[i - 1]) / dt);
  }
  CHECK(vmax <= c.ingress.sweep_speed_mps + 1e-6);
  // Turning points of the setpoint: alternate sides of the opening, inside [min, max].
  // (the setpoint rests at a vantage point while the vehicle arrives: skip flat steps).
  int turns = 0;
  double last_side = 0, dir = 0;
  for (std::size_t i = 1; i < f.sp_x.size(); ++i) {
    const double a = f.sp_x[i] - f.sp_x[i - 1];
    if (std::fabs(a) < 1e-9) continue;
    const bool turned = dir != 0 && a * dir < 0;
    dir = a;
    if (!turned) continue;
    const double off = f.sp_x[i - 1] - f.opening[0];
    CHECK(std::fabs(off) <= c.ingress.sweep_max_m + 0.02);
    CHECK(std::fabs(off) >= c.ingress.sweep_min_m - 0.02);
    if (last_side != 0) CHECK(off * last_side < 0);
    last_side = off;
    ++turns;
  }
  CHECK(turns >= 4);
}

TEST(IngressSweep, WildWidthsDoNotChangeTheFitDecisionAndItFliesThrough) {
  Flight f(cfg());
  f.width = 0.56;     // fits (needs 0.54) ...
  f.wide_every = 4;   // ... a quarter of the frames see 1.07 m: the mean would be ~0.69
  f.start();
  f.run(120);
  CHECK(f.sm.ingress().width().mean() > 0.6);
  // Each edge's median over the views: the wild quarter pushes both edges' medians out within
  // the good views' +-8 mm centre scatter (0.568-0.574 m, by which views a flight accepts).
  DOUBLES_EQUAL(0.56, f.sm.opening_width_m(), 0.015);
  CHECK(f.sm.outcome() == Outcome::kPassed);
  CHECK(f.sm.mode() == Mode::kIngressDone);
  CHECK(f.p[1] > f.opening[1] + cfg().ingress.beyond_m - 0.1);  // holding beyond the wall plane
  DOUBLES_EQUAL(f.opening[0], f.p[0], 0.02);     // on the opening's centre line
  DOUBLES_EQUAL(f.opening[2], f.p[2], 0.02);
}

TEST(IngressSweep, MedianTooSmallIsRefusedAndHoldsInFrontOfTheWall) {
  Flight f(cfg());
  f.width = 0.52;     // vehicle 0.50 + 2 x 0.02 does not fit ...
  f.wide_every = 3;   // ... even though a third of the frames say 1.07 m (mean ~0.7)
  f.start();
  f.run(120);
  CHECK(f.sm.ingress().width().mean() > 0.6);
  CHECK(f.sm.outcome() == Outcome::kRefused);
  CHECK(f.sm.mode() == Mode::kHold);
  CHECK(f.p[1] < f.opening[1] - 1.0);
}

TEST(IngressSweep, LargeOpeningMovesTheVehicleBackAndShortensTheSweep) {
  // 0.8 m x 0.8 m at the default view (tan half 0.48 x 0.36, 0.12 m margin): the opening may
  // fill at most 0.55 of the image height (kMaxViewFill), so the standoff is 0.4 / (0.55 x 0.36)
  // = 2.02 m (the margin alone needs (0.4 + 0.12) / 0.36 = 1.44 m); the sweep may then go
  // 2.02 * 0.48 - 0.4 - 0.12 = 0.45 m each side, capped at sweep_max_m 0.25 m. For 1.0 m the
  // standoff is 2.53 m. (A 0.93 m opening in a sparse wall was not found at 1.85 m.)
  AutonomyConfig c = cfg();
  c.common.refine.n_min = 40;
  c.common.refine.eps_horz_m = 1e-6;
  c.ingress.sweep_max_m = 0.5;
  Flight f(c);
  f.width = 0.8;
  f.height = 0.8;
  f.start();
  f.run(30);
  CHECK(f.sm.mode() == Mode::kRefinement);
  const double standoff_m = f.opening[1] - f.sm.output().setpoint_m[1];
  DOUBLES_EQUAL(0.4 / (0.55 * 0.36), standoff_m, 0.01);
  // After the first legs (sized), no vantage point lies beyond the sweep the view allows.
  const std::size_t half = f.sp_x.size() / 2;
  for (std::size_t i = half; i < f.sp_x.size(); ++i) CHECK(std::fabs(f.sp_x[i] - f.opening[0]) <= 0.455);
}

TEST(IngressSweep, VisionLossBacksOffFromTheWallOnce) {
  // Vision goes quiet for longer than vision_loss_timeout_s in refinement (e.g. the opening is
  // larger than the first box said and leaves the view): the vehicle backs off by 0.4 m
  // (standoff 1.5 -> 1.9 m), refinement then completes and it passes through.
  Flight f(cfg());
  f.start();
  f.run(8);  // detection: first waypoints from the search line (1.5 m)
  CHECK(f.sm.mode() == Mode::kRefinement);
  f.vision_on = false;
  f.run(6.5);  // > vision_loss_timeout_s: strike 1
  f.vision_on = true;
  const double y_after_loss = f.sm.output().setpoint_m[1];
  f.run(120);
  CHECK(f.opening[1] - y_after_loss > 1.5 + 0.35);
  CHECK(f.sm.outcome() == Outcome::kPassed);
}

TEST(IngressSweep, TheLegFromTheSearchLineIsNotAVisionLoss) {
  // Vision has no reference while the camera moves along its axis: the first leg, from a
  // search line 3 m out to the 1.5 m standoff, is blind for ~6 s at 0.25 m/s, longer than
  // vision_loss_timeout_s (5 s). The loss clock starts at the leg's planned end: no strike and
  // no back-off (without it: a strike on arrival, and the sweep 0.4 m farther out at 1.9 m).
  AutonomyConfig c = cfg();
  const double pts[2][3] = {{-1.0, 0.0, 1.2}, {2.0, 0.0, 1.2}};
  std::memcpy(c.common.search_m, pts, sizeof(pts));
  Flight f(c);
  f.axial_blind = true;
  f.start();
  f.run(120);
  CHECK(f.sm.outcome() == Outcome::kPassed);
  CHECK_EQUAL(0, f.vision_lost_events);
  CHECK(f.sp_y.size() > 100);
  // From the end of the first leg on, the sweep stays at the sized standoff: 0.3 m / (0.55 x
  // 0.36) = 1.515 m for the 0.6 m opening (kMaxViewFill), never the backed-off 1.915 m.
  std::size_t i = 0;
  while (i < f.sp_y.size() && f.sp_y[i] < f.opening[1] - 1.52) ++i;
  CHECK(i + 50 < f.sp_y.size());
  double y_min = 1e9, y_max = -1e9;
  for (; i < f.sp_y.size(); ++i) {
    y_min = std::fmin(y_min, f.sp_y[i]);
    y_max = std::fmax(y_max, f.sp_y[i]);
  }
  DOUBLES_EQUAL(f.opening[1] - 0.3 / (0.55 * 0.36), y_min, 0.005);
  DOUBLES_EQUAL(f.opening[1] - 0.3 / (0.55 * 0.36), y_max, 0.005);
}

TEST(IngressSweep, LegsJoinEndToEndSoTheVehiclesHeightErrorStaysOut) {
  // The vehicle flies 8 cm above its setpoint. Each leg goes on from the previous vantage
  // point, so the setpoint stays at the opening's height and the setpoint path is continuous.
  // Restarted at the vehicle, every leg began 8 cm high (and the vehicle swept ~12 cm high).
  AutonomyConfig c = cfg();
  c.common.refine.n_min = 1000;  // several legs: refinement does not end in the 40 s flown
  Flight f(c);
  f.z_bias_m = 0.08;
  f.start();
  f.run(40);
  CHECK(f.sm.mode() == Mode::kRefinement);
  CHECK(f.sp_z.size() > 400);
  double dz_max = 0, jump_max = 0;
  for (std::size_t i = f.sp_z.size() / 4; i < f.sp_z.size(); ++i) {  // after the first leg
    dz_max = std::fmax(dz_max, std::fabs(f.sp_z[i] - f.opening[2]));
    const double dt = f.sp_t[i] - f.sp_t[i - 1];
    const double step = std::hypot(f.sp_x[i] - f.sp_x[i - 1], f.sp_y[i] - f.sp_y[i - 1], f.sp_z[i] - f.sp_z[i - 1]);
    if (dt > 0) jump_max = std::fmax(jump_max, step / dt);
  }
  CHECK(dz_max < 0.005);
  CHECK(jump_max <= c.ingress.sweep_speed_mps + 1e-6);  // no jump back to the vehicle at a leg's start
}

TEST_GROUP(IngressSteadyPairs) {};

TEST(IngressSteadyPairs, VelocityFromTheRecentPositions) {
  Flight f(cfg());
  f.start();
  f.run(2);  // flying along the wall (search line, then the first sweep leg)
  double v[3];
  const std::uint64_t t = f.t_us - 500000;
  CHECK(f.sm.history().velocity_at(t, v));
  const double vx = f.vx_at(t * 1e-6), vy = f.v_at(f.v_y, t * 1e-6);
  CHECK(std::sqrt(vx * vx + vy * vy) > 0.2);  // moving: the check below means something
  DOUBLES_EQUAL(vx, v[0], 0.01);
  DOUBLES_EQUAL(vy, v[1], 0.01);
  CHECK_FALSE(f.sm.history().velocity_at(f.t_us - 10000000, v));  // older than the kept history
  CHECK_FALSE(f.sm.history().velocity_at(f.t_us + 1000000, v));   // not flown yet
}

TEST(IngressSteadyPairs, PairsAcrossAVelocityChangeDoNotMoveTheEstimate) {
  // Every pair that straddles a turnaround of the sweep reports the wall 0.5 m nearer per m/s
  // of velocity change (a large pose-latency error in the baseline): 12 cm at a 0.25 m/s reversal.
  // Gated, the estimate stays on the wall; with the gate wide open it is pulled off it.
  double err_m[2];
  std::uint32_t unsteady[2];
  for (int gate = 0; gate < 2; ++gate) {
    AutonomyConfig c = cfg();
    // The kinematic vehicle reverses instantly (a real one takes ~0.5 s), so the gate is set
    // tighter than the table's 0.15 m/s to see the whole effect of the velocity check.
    c.ingress.ingress_max_dv_mps = gate == 0 ? 0.05 : 10.0;
    Flight f(c);
    f.depth_err_per_dv_m = 0.5;
    f.start();
    f.run(120);
    double est[3];
    CHECK(f.sm.final_estimate(est));
    CHECK(f.sm.outcome() == Outcome::kPassed);
    err_m[gate] = std::fabs(est[1] - f.opening[1]);
    unsteady[gate] = f.sm.waypoints_unsteady();
  }
  CHECK(err_m[0] < 0.002);
  CHECK_TEXT(err_m[1] > 0.005, std::to_string(err_m[1]).c_str());
  CHECK(unsteady[0] > 0);
  CHECK_EQUAL(0u, unsteady[1]);
}

TEST(IngressSteadyPairs, WithTheGateOffPairsAcrossTurnaroundsAreUsed) {
  // The flight table turns the gate off (ingress_max_dv_mps 0): the camera interpolates each
  // frame's pose at its exposure, so a velocity change between the exposures no longer puts
  // an error in the baseline, and vision's pairs (1-2 s apart: the oldest frame with tracks)
  // span the sweep's turnarounds. With the gate at 0.15 m/s most of them are thrown away and
  // refinement takes far longer (SIL: 85-90 % unsteady, timeouts); off, every one is used.
  double refine_s[2];
  std::uint32_t unsteady[2], used[2];
  for (int off = 0; off < 2; ++off) {
    AutonomyConfig c = cfg();
    c.ingress.ingress_max_dv_mps = off ? 0.0 : 0.15;
    const char* why = "";
    CHECK_TEXT(MissionCore::config_valid(c, &why), why);  // 0 is a valid setting: off
    Flight f(c);
    f.ref_age_s = 1.2;
    f.start();
    f.run(8);
    CHECK(f.sm.mode() == Mode::kRefinement || f.sm.mode() == Mode::kDetection);
    f.run(120);
    CHECK(f.sm.outcome() == Outcome::kPassed);
    refine_s[off] = f.sp_t.empty() ? 0 : f.sp_t.back() - f.sp_t.front();
    unsteady[off] = f.sm.waypoints_unsteady();
    used[off] = f.sm.stats().n();
  }
  CHECK_EQUAL(0u, unsteady[1]);
  CHECK(unsteady[0] > 4 * used[0]);         // gated: 105 thrown away for 12 used
  CHECK(refine_s[0] > 1.3 * refine_s[1]);   // ... and refinement takes longer (16 s vs 10 s)
}

TEST(IngressSteadyPairs, WaypointWithoutAReferenceTimeIsNotUsed) {
  AutonomyConfig c = cfg();
  c.ingress.ingress_max_dv_mps = 0.15;  // the steady-pair gate on (the logic default, like the flight table, is off)
  Flight f(c);
  f.ref_age_s = 0;  // ref time == frame time: the pair cannot be checked
  f.start();
  f.run(20);
  CHECK(f.sm.mode() == Mode::kDetection);  // nothing usable seen
  CHECK(f.sm.waypoints_unsteady() > 0);
}

TEST_GROUP(IngressSearchAndPlausibility) {};

TEST(IngressSearchAndPlausibility, SearchLineIsFlownAtTheSearchSpeed) {
  // At 1 m/s (the setpoint jumping to each search point) the 10 Hz frames move the wall ~37 px
  // and the opening is not found; the search line is flown at search_speed_mps instead.
  AutonomyConfig c = cfg();
  c.ingress.search_speed_mps = 0.3;
  Flight f(c);
  f.vision_on = false;
  f.start();
  f.run(30);
  CHECK(f.sm.mode() == Mode::kDetection);
  CHECK(f.det_t.size() > 400);
  double vmax = 0, x_min = 1e9, x_max = -1e9;
  for (std::size_t i = 1; i < f.det_t.size(); ++i) {
    vmax = std::fmax(vmax, std::fabs(f.det_sp_x[i] - f.det_sp_x[i - 1]) / (f.det_t[i] - f.det_t[i - 1]));
    x_min = std::fmin(x_min, f.det_p_x[i]);
    x_max = std::fmax(x_max, f.det_p_x[i]);
  }
  CHECK(vmax <= 0.3 + 1e-6);
  // Still flies the whole line, end to end (search points at x -1 and 2).
  CHECK(x_min < -0.95);
  CHECK(x_max > 1.95);
}

TEST(IngressSearchAndPlausibility, AnOpeningFarBeyondTheWallIsDroppedAndCounted) {
  // Vision puts the opening 4.5 m ahead of the search line (a room wall behind the real wall
  // taken for the wall): with ingress_max_range_m 4 it is never used; without the range check
  // the vehicle would refine (and fly) towards a point behind the wall.
  for (int check = 0; check < 2; ++check) {
    AutonomyConfig c = cfg();
    c.ingress.ingress_max_range_m = check ? 4.0 : 0.0;
    Flight f(c);
    f.opening[1] = 6.0;  // search line at y 1.5
    f.start();
    f.run(10);
    if (check) {
      CHECK(f.sm.mode() == Mode::kDetection);
      CHECK(f.sm.waypoints_out_of_range() > 5);
      CHECK_EQUAL(0u, f.sm.stats().n());
    } else {
      CHECK(f.sm.mode() == Mode::kRefinement);
      CHECK_EQUAL(0u, f.sm.waypoints_out_of_range());
    }
  }
}

TEST(IngressSearchAndPlausibility, EdgeMediansKeepTheSizeAndCentreWhenOneEdgeSlipsInwards) {
  // 0.60 m high opening; in 6 of every 10 views one horizontal edge is on the room behind,
  // 0.08 m inside (0.52 m). The median height is then 0.52 m (refused: 0.54 needed) and the
  // mean centre is pulled; the median of each edge keeps both.
  for (int edges = 0; edges < 2; ++edges) {
    AutonomyConfig c = cfg();
    c.ingress.ingress_edge_median = edges == 1;
    c.ingress.ingress_max_dv_mps = 0.15;  // flown with the steady-pair gate on, as when these checks were set
    Flight f(c);
    f.shrink_m = 0.08;
    f.start();
    f.run(120);
    if (edges) {
      CHECK(f.sm.outcome() == Outcome::kPassed);
      DOUBLES_EQUAL(0.60, f.sm.opening_height_m(), 0.002);
      DOUBLES_EQUAL(0.60, f.sm.opening_width_m(), 0.004);
      double est[3];
      CHECK(f.sm.final_estimate(est));
      DOUBLES_EQUAL(f.opening[2], est[2], 0.002);
      DOUBLES_EQUAL(f.opening[0], est[0], 0.004);
      DOUBLES_EQUAL(f.opening[1], est[1], 0.002);
    } else {
      CHECK(f.sm.outcome() == Outcome::kRefused);
      DOUBLES_EQUAL(0.52, f.sm.opening_height_m(), 0.002);
    }
  }
}

TEST_GROUP(IngressMeasuredWall) {};

TEST(IngressMeasuredWall, ThePassIsFlownAlongTheMeasuredNormalNotTheHint) {
  // The wall faces 25 deg away from the heading hint. Every view carries its normal: the
  // sweep turns toward it, the transit holds the wall's yaw, its path is square to the wall
  // and it crosses the plane on the opening's centre.
  Flight f(cfg());
  f.wall_off_rad = 25.0 * M_PI / 180.0;
  f.has_normal = true;
  f.start();
  f.run(150);
  CHECK(f.sm.outcome() == Outcome::kPassed);
  DOUBLES_EQUAL(f.facing_rad(), f.sm.ingress().wall_yaw_rad(), 1e-6);
  DOUBLES_EQUAL(f.facing_rad(), f.sm.ingress().pass_yaw_rad(), 1e-6);
  DOUBLES_EQUAL(f.facing_rad(), f.transit_yaw_rad, 1e-6);
  CHECK(f.crossed);
  DOUBLES_EQUAL(0.0, f.cross_along_m, 0.01);
  DOUBLES_EQUAL(0.0, f.cross_vert_m, 0.01);
  // Holding past the plane on the opening's centre line (the normal through its centre).
  DOUBLES_EQUAL(0.0, f.along_m(), 0.02);
  CHECK(-f.ahead_m() > cfg().ingress.beyond_m - 0.1);
}

TEST(IngressMeasuredWall, WithoutANormalThePassFollowsTheHint) {
  Flight f(cfg());
  f.wall_off_rad = 0.0;
  f.start();
  f.run(120);
  CHECK(f.sm.outcome() == Outcome::kPassed);
  CHECK_EQUAL(0u, f.sm.ingress().wall_normal_views());
  DOUBLES_EQUAL(M_PI / 2, f.transit_yaw_rad, 1e-9);
}

TEST(IngressMeasuredWall, ANormalFarFromTheHintIsNotTheWall) {
  // A plane facing 80 deg from the hint (beyond kMaxWallYawOffRad) is not taken for the wall's
  // direction: the sweep and the pass keep the hint's.
  Flight f(cfg());
  f.has_normal = true;
  f.normal_err_rad = 80.0 * M_PI / 180.0;
  f.start();
  f.run(120);
  CHECK(f.sm.outcome() == Outcome::kPassed);
  CHECK_EQUAL(0u, f.sm.ingress().wall_normal_views());
  DOUBLES_EQUAL(M_PI / 2, f.transit_yaw_rad, 1e-9);
  DOUBLES_EQUAL(M_PI / 2, f.sm.ingress().wall_yaw_rad(), 1e-9);
}

namespace {
// Take-off and search line at z_m (the opening's centre is at 1.2 m).
AutonomyConfig search_at_height(double z_m) {
  AutonomyConfig c = cfg();
  const double pts[2][3] = {{-1.0, 1.5, z_m}, {2.0, 1.5, z_m}};
  std::memcpy(c.common.search_m, pts, sizeof(pts));
  c.common.takeoff_alt_m = z_m;
  return c;
}
// Passed, some views screened out as not level, and the opening's height, centre and the
// crossing as if every view had been level.
void passed_level_with_the_opening(const Flight& f) {
  CHECK(f.sm.outcome() == Outcome::kPassed);
  CHECK(f.sm.waypoints_aside() >= 1);
  DOUBLES_EQUAL(0.60, f.sm.opening_height_m(), 0.002);
  double est[3];
  CHECK(f.sm.final_estimate(est));
  DOUBLES_EQUAL(f.opening[2], est[2], 0.003);
  DOUBLES_EQUAL(0.0, f.cross_vert_m, 0.01);
}
}  // namespace

TEST(IngressMeasuredWall, TheHeightIsMeasuredFromViewsLevelWithTheOpening) {
  // The take-off hint and search line are 0.5 m below the opening's centre; views from there
  // read the height 8 cm low and the centre 4 cm low. Refinement flies level with the
  // estimate and only level views size and centre the opening.
  Flight f(search_at_height(0.7));
  f.off_level_height_err_m = 0.08;
  f.start();
  f.run(150);
  CHECK(f.sm.ingress().off_level_views() >= 1);
  passed_level_with_the_opening(f);
}

TEST(IngressMeasuredWall, AWrongDetectionHeightDoesNotHoldTheSweepBelowTheOpening) {
  // The detection view, from a search line 0.45 m below the opening's centre, reads the centre
  // 0.5 m low: level with the camera, so it is taken. Every view from the first vantage point
  // (at that height) is then 0.5 m below the opening: not level. The next leg goes to the
  // height those views read, where they are level, and the pass is flown on the centre.
  Flight f(search_at_height(0.75));
  f.first_view_z_err_m = -0.5;
  f.start();
  f.run(150);
  passed_level_with_the_opening(f);
}

TEST(IngressMeasuredWall, ATallOpeningSeenOnlyFromAboveStillSetsTheStandoff) {
  // A 0.9 m high opening seen from a search line 0.45 m above its centre: no view is level
  // before the first legs, but the standoff is sized from the views seen so far (0.45 m / (0.55
  // x 0.36) = 2.27 m, kMaxViewFill), not left at wall_standoff_m (1.5 m, where it would fill
  // 83 % of the view's height).
  AutonomyConfig c = search_at_height(1.65);
  c.common.refine.n_min = 1000;  // stay in refinement
  Flight f(c);
  f.height = 0.9;
  f.start();
  f.run(20);
  CHECK(f.sm.mode() == Mode::kRefinement);
  CHECK(f.sm.waypoints_aside() >= 1);
  // From the take-off point 3 m out the first leg goes in to that standoff, not to 1.5 m.
  double min_standoff_m = 1e9;
  for (std::size_t k = 0; k < f.sp_y.size(); ++k) min_standoff_m = std::fmin(min_standoff_m, f.opening[1] - f.sp_y[k]);
  CHECK(min_standoff_m > 0.45 / (0.55 * 0.36) - 0.02);
}

// Autonomy, ingress pass: the gate that waits in front of the wall for a gust lull before the
// vehicle's body enters the wall plane (pass_hold_m, pass_tol_frac), the back-off when the
// vehicle is pushed off the line after committing. Flown against a kinematic vehicle that
// follows the setpoint at 1 m/s; a gust is a lateral displacement added to it.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>

#include "ingress_test_config.hpp"
#include "mission_core.hpp"

using namespace autonomy;

namespace {

// Wall along world x at y = 3 (camera facing +y, yaw 90 deg); opening centre (0.4, 3, 1.2).
constexpr double kOpening[3] = {0.4, 3.0, 1.2};

AutonomyConfig pass_cfg(double hold_m) {
  AutonomyConfig c = ingress_test_config();
  c.common.search_count = 1;
  const double pts[1][3] = {{0.4, 1.5, 1.2}};
  std::memcpy(c.common.search_m, pts, sizeof(pts));
  c.ingress.corridor_tol_m = 0.05;
  c.ingress.transit_speed_mps = 0.4;
  c.ingress.ingress_timeout_s = 30;
  c.ingress.pass_hold_m = hold_m;
  c.ingress.pass_tol_frac = 0.5;
  return c;
}

// Lateral (along-wall, x) displacement of the vehicle by a gust, as a function of mission time
// and of the vehicle's distance to the wall plane.
struct Gust {
  double sway_amp_m = 0, sway_period_s = 3.0;  // sinusoid over the whole transit
  double push_m = 0;          // a steady push once the vehicle is this close to the plane...
  double push_from_m = 0.36;  // ... (centre to plane, m)
  double push_for_s = 0;      // ... lasting this long
};

struct PassRig {
  MissionCore sm;
  Gust gust;
  double p[3] = {0.4, 0.0, 0.0};  // where the vehicle follows the setpoint to
  double d_x = 0;                 // gust displacement across the line
  std::uint64_t t_us = 0;
  double width_m = 0.56;
  int n_wp = 0;
  double transit_t0_s = -1, push_t0_s = -1;
  bool crossed = false;
  double cross_err_m = 0;     // offset across the line where the centre crossed the wall plane
  double cross_t_s = 0;
  double min_to_plane_during_push_m = 1e9;
  explicit PassRig(const AutonomyConfig& c) : sm(c) {}
  double x() const { return p[0] + d_x; }
  AutonomyInput in() const {
    AutonomyInput i;
    i.ready = all_ready();
    i.now_us = t_us;
    i.pose_valid = true;
    i.position_m[0] = x();
    i.position_m[1] = p[1];
    i.position_m[2] = p[2];
    i.yaw_rad = sm.output().yaw_rad;
    return i;
  }
  void follow(double dt_s) {
    const AutonomyOutput& o = sm.output();
    if (!o.motors_enabled) return;
    // The gust's displacement d_x is on top of where the position loop takes the vehicle.
    const double sp[3] = {o.setpoint_m[0], o.setpoint_m[1], o.setpoint_m[2]};
    double d[3], n = 0;
    for (int k = 0; k < 3; ++k) {
      d[k] = sp[k] - p[k];
      n += d[k] * d[k];
    }
    n = std::sqrt(n);
    const double s = std::fmin(n, 1.0 * dt_s);
    for (int k = 0; k < 3; ++k) p[k] += n > 1e-12 ? d[k] / n * s : 0;
  }
  void update_gust(double t_s) {
    const bool passing = sm.mode() == Mode::kIngressTransit;
    if (passing && transit_t0_s < 0) transit_t0_s = t_s;
    d_x = 0;
    if (!passing) return;
    d_x = gust.sway_amp_m * std::sin(2 * M_PI * (t_s - transit_t0_s) / gust.sway_period_s);
    const double to_plane_m = kOpening[1] - p[1];
    if (gust.push_m != 0 && push_t0_s < 0 && to_plane_m < gust.push_from_m) push_t0_s = t_s;
    if (push_t0_s >= 0 && t_s - push_t0_s < gust.push_for_s) {
      d_x += gust.push_m;
      min_to_plane_during_push_m = std::fmin(min_to_plane_during_push_m, to_plane_m);
    }
  }
  void feed_vision() {
    if (sm.mode() != Mode::kDetection && sm.mode() != Mode::kRefinement) return;
    VisionWaypoint w;
    w.time_us = t_us - 30000;
    w.ref_time_us = w.time_us - 500000;
    for (int i = 0; i < 3; ++i) w.position_m[i] = kOpening[i];
    w.position_m[0] += 0.004 * ((n_wp % 5) - 2);
    w.has_size = true;
    w.width_m = width_m;
    w.height_m = w.width_m;
    ++n_wp;
    sm.on_waypoint(w, t_us);
  }
  void run(double seconds) {
    const int n = static_cast<int>(seconds * 20);
    for (int k = 0; k < n; ++k) {
      t_us += 50000;
      const double t_s = t_us * 1e-6;
      const double y0 = p[1];
      follow(0.05);
      update_gust(t_s);
      if (!crossed && y0 < kOpening[1] && p[1] >= kOpening[1]) {
        crossed = true;
        cross_err_m = x() - kOpening[0];
        cross_t_s = t_s;
      }
      if (k % 2 == 0) feed_vision();
      sm.tick(in());
      AutonomyEvent e;
      while (sm.pop_event(e)) {
      }
      if (sm.mode() == Mode::kIngressDone || (sm.outcome() != Outcome::kNone && sm.mode() == Mode::kHold)) return;
    }
  }
  void fly(double seconds) {
    CHECK(sm.command(Command::kTakeoff, in()));
    run(6);
    CHECK(sm.mode() == Mode::kHold);
    CHECK(sm.command(Command::kStart, in()));
    run(seconds);
  }
};

}  // namespace

TEST_GROUP(IngressPass) {};

TEST(IngressPass, MadIsTheMedianAbsoluteDeviation) {
  ScalarMedian m;
  DOUBLES_EQUAL(0.0, m.mad(), 0);
  const double v[7] = {0.50, 0.52, 0.55, 0.56, 0.57, 0.60, 1.07};  // median 0.56
  for (double x : v) m.add(x);
  // |dev| = 0.06 0.04 0.01 0 0.01 0.04 0.51 -> sorted 0 0.01 0.01 0.04 0.04 0.06 0.51
  DOUBLES_EQUAL(0.04, m.mad(), 1e-12);
  DOUBLES_EQUAL(0.56, m.median(), 1e-12);  // mad() leaves the samples as they were
}

TEST(IngressPass, InCalmAirTheGateDoesNotStopThePass) {
  PassRig gated(pass_cfg(0.05)), open(pass_cfg(0));
  gated.fly(120);
  open.fly(120);
  CHECK(gated.sm.outcome() == Outcome::kPassed);
  CHECK(open.sm.outcome() == Outcome::kPassed);
  CHECK(gated.sm.ingress().pass_committed());
  CHECK_EQUAL(0u, gated.sm.ingress().pass_backoffs());
  DOUBLES_EQUAL(0.0, gated.cross_err_m, 0.005);
  // Committed on its way (within kPassAtHoldM of the hold point), so no wait: the same time
  // through as without the gate, within a tick or two.
  DOUBLES_EQUAL(open.cross_t_s, gated.cross_t_s, 0.15);
}

TEST(IngressPass, ASwayTheGateCannotPredictHoldsInFrontOfTheWall) {
  // 0.56 m opening: ~30 mm a side. A 45 mm sway with a 5 s period crosses the line at 57 mm/s:
  // every small offset is the middle of a swing. Without the gate the carrot flies through and
  // the body crosses the plane 49 mm off (contact); with it the vehicle never commits and the
  // transit times out holding in front of the wall. Without the drift-to-the-plane term of the
  // lull test it commits near a zero crossing and crosses 22 mm off (checked: this test fails).
  Gust g;
  g.sway_amp_m = 0.045;
  g.sway_period_s = 5.0;
  PassRig gated(pass_cfg(0.05)), open(pass_cfg(0));
  gated.gust = g;
  open.gust = g;
  open.fly(120);
  CHECK(open.crossed);
  CHECK(std::fabs(open.cross_err_m) > 0.040);  // the control: the sway is a contact risk here
  gated.fly(120);
  CHECK_FALSE(gated.crossed);
  CHECK_FALSE(gated.sm.ingress().pass_committed());
  CHECK(gated.sm.outcome() == Outcome::kTimeout);
  CHECK(gated.sm.mode() == Mode::kHold);
  CHECK(gated.p[1] < kOpening[1] - 0.25);  // the body never reached the wall plane
}

TEST(IngressPass, ASlowSwayIsCrossedInALullNearTheCentreLine) {
  // A 40 mm sway with a 20 s period (12.6 mm/s through the centre line): the drift until the
  // carrot reaches the plane (~0.75 s, 9 mm) stays inside the 15 mm tolerance near a zero
  // crossing, so the gate commits there and the body crosses within the tolerance.
  Gust g;
  g.sway_amp_m = 0.040;
  g.sway_period_s = 20.0;
  PassRig gated(pass_cfg(0.05));
  gated.gust = g;
  gated.fly(120);
  CHECK(gated.sm.outcome() == Outcome::kPassed);
  CHECK(gated.crossed);
  CHECK(std::fabs(gated.cross_err_m) <= 0.015 + 0.005);
}

TEST(IngressPass, PushedOffTheLineAfterTheCommitItBacksOffAndPassesLater) {
  // The vehicle commits in calm air at the hold point (0.30 m from the plane); 2 cm on, a
  // 45 mm push lasting 3 s. Without the gate the body crosses the plane 45 mm off a 30 mm margin. With it the
  // carrot backs off to the hold point before the body reaches the plane, waits out the push
  // and passes on the line.
  Gust g;
  g.push_m = 0.045;
  g.push_from_m = 0.28;
  g.push_for_s = 3.0;
  PassRig gated(pass_cfg(0.05)), open(pass_cfg(0));
  gated.gust = g;
  open.gust = g;
  open.fly(120);
  CHECK(open.crossed);
  CHECK(open.cross_err_m > 0.035);  // the control: through the plane 40-45 mm off
  gated.fly(120);
  CHECK(gated.push_t0_s > 0);
  CHECK_EQUAL(1u, gated.sm.ingress().pass_backoffs());
  CHECK(gated.min_to_plane_during_push_m > 0.25 - 0.07);  // stopped before the body met the plane
  CHECK(gated.sm.outcome() == Outcome::kPassed);
  DOUBLES_EQUAL(0.0, gated.cross_err_m, 0.005);
  CHECK(gated.cross_t_s > gated.push_t0_s + g.push_for_s);
}

TEST(IngressPass, TheHoldPointMustLieAheadOfTheStandoff) {
  AutonomyConfig c = pass_cfg(0.05);
  const char* why = nullptr;
  CHECK(MissionCore::config_valid(c, &why));
  c.ingress.wall_standoff_m = 0.35;  // the hold point (0.25 + 0.05 m from the plane) would be behind it
  CHECK_FALSE(MissionCore::config_valid(c, &why));
  STRCMP_CONTAINS("pass gate", why);
  c = pass_cfg(0.05);
  c.ingress.pass_tol_frac = 0;
  CHECK_FALSE(MissionCore::config_valid(c, &why));
}

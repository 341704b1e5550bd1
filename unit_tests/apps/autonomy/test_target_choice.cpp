// Landing with more than one top in the search area: the candidates detection keeps, the
// choice rule (a top the gear fits first, then the one nearest the search centre), the
// gear-fit refusal at the stable estimate that sends the search on, and the vantage height
// derived from the top's size.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>

#include "candidates.hpp"
#include "mission_core.hpp"

using namespace autonomy;

namespace {

VisionWaypoint view(double x, double y, double z, double long_m, double short_m) {
  VisionWaypoint w;
  w.position_m[0] = x;
  w.position_m[1] = y;
  w.position_m[2] = z;
  w.has_platform_yaw = long_m > 0;
  w.footprint_long_m = long_m;
  w.footprint_short_m = short_m;
  w.platform_height_m = z;  // the world's floor is at z = 0
  return w;
}

}  // namespace

TEST_GROUP(TargetCandidates) {};

TEST(TargetCandidates, ViewsOfOneTopJoinAndTwoTopsStaySeparate) {
  TargetCandidates c;
  CHECK_EQUAL(0, c.add(view(1.00, 0.00, 0.2, 0.40, 0.30), 0.15));
  CHECK_EQUAL(0, c.add(view(1.12, 0.05, 0.2, 0.20, 0.30), 0.15));  // part of it, aim 12 cm off
  CHECK_EQUAL(1, c.add(view(1.60, 0.00, 0.3, 0.30, 0.20), 0.15));  // another top beyond half a side
  CHECK_EQUAL(2u, c.count());
  CHECK_EQUAL(2u, c.views(0));
  DOUBLES_EQUAL(0.0, c.long_m(0), 0);  // no three views agree on a size yet
  CHECK_EQUAL(-1, c.add(view(NAN, 0, 0, 0, 0), 0.15));
}

TEST(TargetCandidates, SizeAndAimAreWhatThreeViewsAgreeOnNotOneLargeView) {
  TargetCandidates c;
  c.add(view(1.00, 0.0, 0.2, 0.40, 0.30), 0.15);
  c.add(view(1.02, 0.0, 0.2, 0.39, 0.30), 0.15);
  c.add(view(1.15, 0.0, 0.2, 0.25, 0.20), 0.15);  // part of the top
  c.add(view(1.01, 0.0, 0.2, 0.41, 0.29), 0.15);
  DOUBLES_EQUAL(0.40, c.long_m(0), 1e-12);  // the largest area of the three
  DOUBLES_EQUAL(1.01, c.position_m(0)[0], 1e-12);  // the mean of the three that agree
  c.add(view(1.30, 0.0, 0.0, 0.94, 0.19), 0.15);  // one view taking in the floor
  DOUBLES_EQUAL(0.40, c.long_m(0), 1e-12);  // the largest area of the three
  DOUBLES_EQUAL(1.01, c.position_m(0)[0], 1e-12);
}

TEST(TargetCandidates, ChoiceIsAFittingTopFirstThenTheNearestToTheSearchCentre) {
  TargetCandidates c;
  const double centre[2] = {0, 0};
  for (int k = 0; k < 3; ++k) {
    c.add(view(0.3, 0.0, 0.2, 0.30, 0.16), 0.15);  // nearest, but too narrow for 0.174
    c.add(view(1.5, 0.0, 0.2, 0.40, 0.30), 0.15);
    c.add(view(-1.0, 0.0, 0.2, 0.30, 0.20), 0.15);
  }
  CHECK_EQUAL(2, c.choose(centre, 0.174));
  c.refuse(2);
  CHECK_EQUAL(1, c.choose(centre, 0.174));
  c.refuse(1);
  CHECK_EQUAL(0, c.choose(centre, 0.174));  // only a narrow one left: refinement decides
  c.refuse(0);
  CHECK_EQUAL(-1, c.choose(centre, 0.174));
  CHECK_EQUAL(3u, c.refused_count());
}

TEST(TargetCandidates, BeyondItsCapacityATopIsCountedNotKept) {
  TargetCandidates c;
  for (std::uint32_t i = 0; i < TargetCandidates::kCap + 2; ++i) c.add(view(1.0 * i, 0, 0.2, 0.3, 0.2), 0.15);
  CHECK_EQUAL(TargetCandidates::kCap, c.count());
  CHECK_EQUAL(2u, c.dropped());
}

namespace {

// A top in the kinematic world: where it is, its size, and the short side near views read
// (a top can look wider from the search line than it is).
struct Top {
  double c[3];
  double long_m, short_m;
  double near_short_m;
};

AutonomyConfig choice_cfg() {
  AutonomyConfig c;
  c.common.mission = MissionKind::kLanding;
  c.common.search_count = 4;
  const double pts[4][3] = {{-1.5, -1.5, 1.5}, {1.5, -1.5, 1.5}, {1.5, 1.5, 1.5}, {-1.5, 1.5, 1.5}};
  std::memcpy(c.common.search_m, pts, sizeof(pts));
  c.common.refine.n_min = 8;
  c.common.detection_timeout_s = 60;
  c.common.refinement_timeout_s = 60;
  c.common.refine_dwell_s = 0.2;
  c.landing.choose_target = true;
  c.landing.gear_fit_margin_m = 0.012;
  c.landing.max_fragment_bias_m = 0.02;
  return c;
}

// The vehicle follows the setpoint at up to 1 m/s; vision reports the top nearest below the
// vehicle within 1 m every 4th tick, with its footprint (the near size within 0.3 m).
struct World {
  MissionCore sm;
  Top tops[3];
  int n_tops = 0;
  double p[3] = {0, 0, 0};
  bool touch = false;
  int landed_on = -1;
  std::uint64_t t_us = 0;
  Rng noise{7};
  explicit World(const AutonomyConfig& c) : sm(c) {}
  AutonomyInput in() const {
    AutonomyInput i;
    i.ready = all_ready();
    i.now_us = t_us;
    i.pose_valid = true;
    for (int k = 0; k < 3; ++k) i.position_m[k] = p[k];
    return i;
  }
  void step(double dt) {
    const AutonomyOutput& o = sm.output();
    if (!o.motors_enabled) return;
    double d[3], n = 0;
    for (int k = 0; k < 3; ++k) {
      d[k] = o.setpoint_m[k] - p[k];
      n += d[k] * d[k];
    }
    n = std::sqrt(n);
    const double s = std::fmin(n, 1.0 * dt);
    for (int k = 0; k < 3; ++k) p[k] += n > 1e-12 ? d[k] / n * s : 0;
    for (int i = 0; i < n_tops; ++i) {
      const Top& t = tops[i];
      if (p[2] < t.c[2] && std::fabs(p[0] - t.c[0]) < 0.5 * t.short_m && std::fabs(p[1] - t.c[1]) < 0.5 * t.short_m) {
        p[2] = t.c[2];
        if (o.touchdown_armed) {
          touch = true;
          landed_on = i;
        }
      }
    }
  }
  int seen() const {
    int best = -1;
    double best_d = 1.0;
    for (int i = 0; i < n_tops; ++i) {
      const double d = std::hypot(p[0] - tops[i].c[0], p[1] - tops[i].c[1]);
      if (d < best_d) {
        best = i;
        best_d = d;
      }
    }
    return best;
  }
  void run(double seconds) {
    for (int k = 0; k < static_cast<int>(seconds * 20); ++k) {
      t_us += 50000;
      step(0.05);
      const int i = seen();
      if (i >= 0 && k % 4 == 0) {
        const Top& t = tops[i];
        const bool near = std::hypot(p[0] - t.c[0], p[1] - t.c[1]) < 0.3;
        VisionWaypoint w = view(t.c[0] + 0.005 * noise.normal(), t.c[1] + 0.005 * noise.normal(),
                                t.c[2] + 0.005 * noise.normal(), t.long_m, near ? t.near_short_m : t.short_m);
        w.time_us = t_us - 20000;
        sm.on_waypoint(w, t_us);
      }
      AutonomyInput i_now = in();
      i_now.touchdown_detected = touch;
      sm.tick(i_now);
      if (sm.mode() == Mode::kMotorsOff) return;
    }
  }
  void start() {
    CHECK(sm.command(Command::kTakeoff, in()));
    run(4);
    CHECK(sm.mode() == Mode::kHold);
    CHECK(sm.command(Command::kStart, in()));
  }
  // Texts of the kEvTarget events so far.
  int target_events(const char* containing) {
    AutonomyEvent e;
    int k = 0;
    while (sm.pop_event(e)) k += (e.id == kEvTarget && std::strstr(e.text, containing) != nullptr);
    return k;
  }
};

}  // namespace

TEST_GROUP(TargetChoice) {};

// The first top the search line passes is not the one it lands on: the lap sees all three,
// and the narrow one nearest the centre ranks after the one that fits.
TEST(TargetChoice, AfterOneLapItLandsOnTheFittingTopNearestTheSearchCentre) {
  World w(choice_cfg());
  w.tops[0] = {{-1.4, -1.4, 0.3}, 0.40, 0.30, 0.30};  // first under the search line, farthest
  w.tops[1] = {{0.5, 0.6, 0.2}, 0.30, 0.16, 0.16};    // nearest the centre, too narrow
  w.tops[2] = {{1.0, 1.1, 0.25}, 0.35, 0.25, 0.25};   // fits, nearer than top 0
  w.n_tops = 3;
  w.start();
  w.run(200);
  CHECK(w.sm.outcome() == Outcome::kLanded);
  CHECK_EQUAL(2, w.landed_on);
  CHECK_EQUAL(3u, w.sm.landing().candidates().count());
}

// A top that looked wide enough from the search line but that near views agree is too narrow
// is refused at the stable estimate; the search goes on to the next candidate.
TEST(TargetChoice, ATopTheGearDoesNotFitIsRefusedAndTheNextIsLandedOn) {
  World w(choice_cfg());
  w.tops[0] = {{0.3, 0.2, 0.2}, 0.30, 0.20, 0.165};  // reads 0.20 from afar, 0.165 from over it
  w.tops[1] = {{-1.0, 1.0, 0.3}, 0.40, 0.30, 0.30};
  w.n_tops = 2;
  w.start();
  w.run(250);
  CHECK(w.sm.outcome() == Outcome::kLanded);
  CHECK_EQUAL(1, w.landed_on);
  CHECK_EQUAL(1u, w.sm.landing().candidates().refused_count());
}

TEST(TargetChoice, WithEveryTopRefusedTheSearchEndsInNoTargetNotALanding) {
  World w(choice_cfg());
  w.tops[0] = {{0.3, 0.2, 0.2}, 0.30, 0.20, 0.165};
  w.n_tops = 1;
  w.start();
  w.run(250);
  CHECK(w.sm.outcome() == Outcome::kNoTarget);
  CHECK(w.sm.mode() == Mode::kHold);
  CHECK_EQUAL(-1, w.landed_on);
}

// Without the choice the same check ends the mission: refused, holding where it is.
TEST(TargetChoice, WithoutTheChoiceANarrowTopIsRefusedAndTheVehicleHolds) {
  AutonomyConfig c = choice_cfg();
  c.landing.choose_target = false;
  World w(c);
  w.tops[0] = {{-1.4, -1.4, 0.2}, 0.30, 0.165, 0.165};
  w.n_tops = 1;
  w.start();
  w.run(150);
  CHECK(w.sm.outcome() == Outcome::kRefused);
  CHECK(w.sm.mode() == Mode::kHold);
  CHECK_EQUAL(-1, w.landed_on);
  CHECK_EQUAL(1, w.target_events("top refused"));
}

// The vantage height: refine_height_m for a small top, higher for a large one (the top's
// circumscribed circle, seen from max_view_offset_m aside, inside the narrower half view).
TEST(TargetChoice, TheVantageHeightFollowsTheTopsSizeAndTheFieldOfView) {
  AutonomyConfig c = choice_cfg();
  c.landing.refine_height_m = 1.0;
  c.landing.refine_view_fill = 1.0;
  c.landing.max_view_offset_m = 0.2;
  c.landing.view_tan_half_w = 0.5;
  c.landing.view_tan_half_h = 0.4;
  for (const double side : {0.25, 0.8}) {
    World w(c);
    w.tops[0] = {{0.2, 0.1, 0.2}, side, side, side};
    w.n_tops = 1;
    w.start();
    for (int k = 0; k < 60 * 20 && w.sm.mode() != Mode::kRefinement; ++k) w.run(0.05);  // the lap, back to it
    CHECK(w.sm.mode() == Mode::kRefinement);
    const double expect_m = std::fmax(1.0, (0.2 + 0.5 * std::hypot(side, side)) / 0.4);
    DOUBLES_EQUAL(expect_m, w.sm.landing().vantage_height_m(), 1e-6);
  }
}

// The operator names a top: it is taken as soon as detection sees it, whatever the rule says;
// the command is refused once refinement has started.
TEST(TargetChoice, AnOperatorNamedTopIsLandedOnAndTheCommandIsRefusedInRefinement) {
  World w(choice_cfg());
  w.tops[0] = {{0.2, 0.1, 0.2}, 0.40, 0.30, 0.30};   // the rule's choice: nearest the centre
  w.tops[1] = {{1.3, -1.3, 0.3}, 0.35, 0.25, 0.25};  // the operator's
  w.n_tops = 2;
  const double named[2] = {1.25, -1.25};
  CHECK(w.sm.select_target(named, false));
  w.start();
  for (int k = 0; k < 60 * 20 && w.sm.mode() != Mode::kRefinement; ++k) w.run(0.05);
  CHECK(w.sm.mode() == Mode::kRefinement);
  CHECK(w.sm.stats().mean()[0] > 1.0);  // refining the named top, before the lap is flown
  CHECK_FALSE(w.sm.select_target(named, true));
  w.run(200);
  CHECK(w.sm.outcome() == Outcome::kLanded);
  CHECK_EQUAL(1, w.landed_on);
}

TEST(TargetChoice, NamingATargetNeedsChooseTargetAndAFinitePoint) {
  AutonomyConfig c = choice_cfg();
  World w(c);
  const double bad[2] = {NAN, 0};
  CHECK_FALSE(w.sm.select_target(bad, false));
  CHECK(w.sm.select_target(bad, true));  // clearing needs no point
  c.landing.choose_target = false;
  World off(c);
  const double p[2] = {1, 1};
  CHECK_FALSE(off.sm.select_target(p, false));
}

// Floor texture read as a "top" a centimetre above the floor plane is not a candidate.
TEST(TargetChoice, ATopAtFloorLevelIsNotACandidate) {
  AutonomyConfig c = choice_cfg();
  c.landing.min_platform_height_m = 0.03;
  World w(c);
  w.tops[0] = {{0.1, 0.1, 0.01}, 0.60, 0.40, 0.40};  // nearest the centre, on the floor
  w.tops[1] = {{1.2, 1.2, 0.25}, 0.35, 0.25, 0.25};
  w.n_tops = 2;
  w.start();
  w.run(200);
  CHECK(w.sm.outcome() == Outcome::kLanded);
  CHECK_EQUAL(1, w.landed_on);
  CHECK_EQUAL(1u, w.sm.landing().candidates().count());
}

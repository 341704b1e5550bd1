// The envelope campaign's draws (platform/sim/campaign/envelope_campaign.*): every drawn value
// inside its documented range, every draw fair (the gear fits the top, the top is inside the
// searched view, no other box touches the target or the vehicle's start, crates stay out of the
// pass corridor), the slices change one group only, and a run's draw depends only on the seed
// and its index.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>
#include <string>

#include "envelope_campaign.hpp"
#include "scenario.hpp"

namespace {

campaign::RunSpec base_run(const char* scenario, int index) {
  campaign::RunSpec rs;
  rs.index = index;
  rs.kind = "a";
  const sim::ScenarioError e = sim::load_scenario_file(scenario, rs.sc);
  CHECK_TEXT(e.ok, e.text().c_str());
  return rs;
}

campaign::EnvelopeOptions options(campaign::EnvelopeSlice slice) {
  campaign::EnvelopeOptions o;
  o.slice = slice;
  o.seed = 11;
  return o;  // no photographs: the suite does not depend on the opencv-doc images
}

double circle(const sim::BoxSpec& b) { return 0.5 * std::hypot(b.size_m[0], b.size_m[1]); }

// Every value recorded under a key of the range table lies in that range.
void check_in_ranges(const campaign::RunSpec& rs) {
  for (const sil::DrawnValue& d : rs.drawn) {
    for (std::size_t i = 0; i < campaign::envelope_range_count(); ++i) {
      const campaign::EnvelopeRange& r = campaign::envelope_range(i);
      if (d.key != r.key) continue;
      CHECK_TEXT(d.value >= r.lo - 1e-9 && d.value <= r.hi + 1e-9,
                 (rs.sc.name + ": " + d.key + " = " + std::to_string(d.value)).c_str());
    }
  }
}

}  // namespace

TEST_GROUP(EnvelopeDraws) {};

TEST(EnvelopeDraws, EveryLandingDrawIsInsideItsRangesAndFair) {
  for (int i = 0; i < 150; ++i) {
    campaign::RunSpec rs = base_run("tables/scenarios/landing_b.toml", i);
    CHECK_TEXT(campaign::draw_envelope_landing(rs, options(campaign::EnvelopeSlice::kAll)), rs.sc.name.c_str());
    check_in_ranges(rs);
    const sim::Scenario& sc = rs.sc;
    const int t = sim::find_box(sc, sc.mission.target_box);
    CHECK(t >= 0);
    const sim::BoxSpec& p = sc.scene.boxes[static_cast<std::size_t>(t)];
    // The gear squared to the top fits its shorter side with 1.5 cm each side.
    CHECK(std::fmin(p.size_m[0], p.size_m[1]) >= 2.0 * sc.vehicle.gear_half_width_m + 0.03 - 1e-9);
    // The whole top is inside the search square plus the down camera's half view.
    const double reach = sc.mission.search_radius_m + 0.5 - circle(p);
    CHECK(std::fabs(p.center_xy_m[0] - sc.mission.search_center_xy_m[0]) <= reach + 1e-9);
    CHECK(std::fabs(p.center_xy_m[1] - sc.mission.search_center_xy_m[1]) <= reach + 1e-9);
    CHECK(sc.scene.boxes.size() <= 3);
    for (std::size_t j = 0; j < sc.scene.boxes.size(); ++j) {
      const sim::BoxSpec& b = sc.scene.boxes[j];
      const double from_start = std::hypot(b.center_xy_m[0] - sc.vehicle.start_xy_m[0], b.center_xy_m[1] - sc.vehicle.start_xy_m[1]);
      CHECK(from_start >= circle(b) + sc.vehicle.body_radius_m + 0.3 - 1e-9);
      if (static_cast<int>(j) == t) continue;
      // A distractor never covers or touches the target: 0.3 m between the circles at least.
      const double gap = std::hypot(b.center_xy_m[0] - p.center_xy_m[0], b.center_xy_m[1] - p.center_xy_m[1]) - circle(b) - circle(p);
      CHECK_TEXT(gap >= 0.3 - 1e-9, (sc.name + " gap " + std::to_string(gap)).c_str());
      // One the gear fits on is 0.3 m farther from the search hint than the target.
      if (std::fmin(b.size_m[0], b.size_m[1]) >= 2.0 * sc.vehicle.gear_half_width_m + 0.03) {
        const auto& h = sc.mission.search_center_xy_m;
        CHECK(std::hypot(b.center_xy_m[0] - h[0], b.center_xy_m[1] - h[1]) >=
              std::hypot(p.center_xy_m[0] - h[0], p.center_xy_m[1] - h[1]) + 0.3 - 1e-9);
      }
    }
  }
}

TEST(EnvelopeDraws, TheDrawsCoverTheRanges) {
  // Over many runs the platform sizes reach both ends and distractors of each count appear.
  double smallest = 1, largest = 0;
  int with_distractors[3] = {0, 0, 0};
  for (int i = 0; i < 150; ++i) {
    campaign::RunSpec rs = base_run("tables/scenarios/landing_a.toml", i);
    CHECK(campaign::draw_envelope_landing(rs, options(campaign::EnvelopeSlice::kAll)));
    const sim::BoxSpec& p = rs.sc.scene.boxes[0];
    smallest = std::fmin(smallest, std::fmin(p.size_m[0], p.size_m[1]));
    largest = std::fmax(largest, std::fmax(p.size_m[0], p.size_m[1]));
    ++with_distractors[rs.sc.scene.boxes.size() - 1];
  }
  CHECK(smallest < 0.22);
  CHECK(largest > 0.76);
  for (int n : with_distractors) CHECK(n > 10);
}

TEST(EnvelopeDraws, EveryIngressDrawKeepsCratesOutOfThePassCorridor) {
  for (int i = 0; i < 100; ++i) {
    campaign::RunSpec rs = base_run("tables/scenarios/ingress_60cm.toml", i);
    CHECK_TEXT(campaign::draw_envelope_ingress(rs, options(campaign::EnvelopeSlice::kAll)), rs.sc.name.c_str());
    check_in_ranges(rs);
    const sim::Scenario& sc = rs.sc;
    const int wi = sim::find_wall(sc, sc.mission.target_wall);
    CHECK(wi >= 0);
    const sim::WallSpec& w = sc.scene.walls[static_cast<std::size_t>(wi)];
    const sim::OpeningSpec& o = w.openings[static_cast<std::size_t>(sc.mission.target_opening)];
    CHECK(o.center_m[1] + 0.5 * o.size_m[1] <= w.base_z_m + w.height_m);  // the opening is in the wall
    CHECK(sc.mission.takeoff_altitude_m >= 0.3 - 1e-9);
    // The wall faces the heading hint within 30 degrees.
    double off = std::fmod(w.yaw_deg - (sc.mission.search_heading_deg + 90.0) + 540.0, 360.0) - 180.0;
    CHECK(std::fabs(off) <= 30.0 + 1e-9);
    const double yaw = w.yaw_deg * M_PI / 180.0;
    for (const sim::BoxSpec& b : sc.scene.boxes) {
      const double dx = b.center_xy_m[0] - w.center_xy_m[0], dy = b.center_xy_m[1] - w.center_xy_m[1];
      const double along = dx * std::cos(yaw) + dy * std::sin(yaw);
      CHECK_TEXT(std::fabs(along - o.center_m[0]) >= 0.5 * o.size_m[0] + sc.vehicle.body_radius_m + circle(b) - 1e-9,
                 (sc.name + " crate in the corridor").c_str());
    }
  }
}

TEST(EnvelopeDraws, TheCalibrationSliceChangesOnlyWhatTheFlightBelieves) {
  for (int i = 0; i < 20; ++i) {
    const campaign::RunSpec base = base_run("tables/scenarios/landing_a.toml", i);
    campaign::RunSpec rs = base;
    CHECK(campaign::draw_envelope_landing(rs, options(campaign::EnvelopeSlice::kCalibration)));
    CHECK(rs.sc.flight_camera.any());
    CHECK(std::fabs(rs.sc.flight_camera.fx_error_frac) <= 0.01);
    DOUBLES_EQUAL(base.sc.camera.fx_px, rs.sc.camera.fx_px, 0.0);  // the true camera stays
    DOUBLES_EQUAL(base.sc.vehicle.mass_kg, rs.sc.vehicle.mass_kg, 0.0);
    DOUBLES_EQUAL(base.sc.mission.search_center_xy_m[0], rs.sc.mission.search_center_xy_m[0], 0.0);
    CHECK_EQUAL(base.sc.scene.boxes.size(), rs.sc.scene.boxes.size());
    for (const sil::DrawnValue& d : rs.drawn) {
      bool calibration = false;
      for (std::size_t k = 0; k < campaign::envelope_range_count(); ++k)
        calibration = calibration || (d.key == campaign::envelope_range(k).key &&
                                      std::strcmp(campaign::envelope_range(k).group, "calibration") == 0);
      CHECK_TEXT(calibration, d.key.c_str());
    }
  }
}

TEST(EnvelopeDraws, TheHintsSliceMovesOnlyTheHints) {
  for (int i = 0; i < 20; ++i) {
    const campaign::RunSpec base = base_run("tables/scenarios/landing_c.toml", i);
    campaign::RunSpec rs = base;
    CHECK(campaign::draw_envelope_landing(rs, options(campaign::EnvelopeSlice::kHints)));
    CHECK_FALSE(rs.sc.flight_camera.any());
    const sim::BoxSpec& p = rs.sc.scene.boxes[0];
    DOUBLES_EQUAL(base.sc.scene.boxes[0].size_m[0], p.size_m[0], 0.0);
    const double off = std::hypot(rs.sc.mission.search_center_xy_m[0] - p.center_xy_m[0],
                                  rs.sc.mission.search_center_xy_m[1] - p.center_xy_m[1]);
    CHECK(off <= 1.0 + 1e-9);
  }
}

TEST(EnvelopeDraws, ARunsDrawDependsOnlyOnTheSeedAndItsIndex) {
  campaign::RunSpec a = base_run("tables/scenarios/landing_a.toml", 7), b = a, c = base_run("tables/scenarios/landing_a.toml", 8);
  CHECK(campaign::draw_envelope_landing(a, options(campaign::EnvelopeSlice::kAll)));
  CHECK(campaign::draw_envelope_landing(b, options(campaign::EnvelopeSlice::kAll)));
  CHECK(campaign::draw_envelope_landing(c, options(campaign::EnvelopeSlice::kAll)));
  CHECK_EQUAL(a.drawn.size(), b.drawn.size());
  for (std::size_t i = 0; i < a.drawn.size(); ++i) DOUBLES_EQUAL(a.drawn[i].value, b.drawn[i].value, 0.0);
  CHECK(a.sc.scene.boxes[0].size_m[0] != c.sc.scene.boxes[0].size_m[0]);
}

TEST(EnvelopeDraws, TheRangesTableNamesEveryGroupOnce) {
  CHECK(campaign::envelope_range_count() > 40);
  for (std::size_t i = 0; i < campaign::envelope_range_count(); ++i) {
    const campaign::EnvelopeRange& r = campaign::envelope_range(i);
    CHECK_TEXT(r.hi > r.lo, r.key);
    for (std::size_t j = i + 1; j < campaign::envelope_range_count(); ++j)
      CHECK_TEXT(std::strcmp(r.key, campaign::envelope_range(j).key) != 0, r.key);
  }
  CHECK(campaign::envelope_ranges_markdown().find("| calibration | `fx_error_frac` | -0.01 | 0.01 |") != std::string::npos);
}

// Estimators: median, position history (velocity at an exposure, windowed offset), platform
// yaw for the gear, opening edges.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "estimators.hpp"

using namespace autonomy;

TEST_GROUP(Estimators) {};

TEST(Estimators, MedianIgnoresAFewOutliersAndKeepsTheNewestBeyondItsCapacity) {
  ScalarMedian m;
  DOUBLES_EQUAL(0.0, m.median(), 0);
  const double v[] = {0.60, 0.61, 1.07, 0.59, 0.20};
  for (double x : v) m.add(x);
  DOUBLES_EQUAL(0.60, m.median(), 1e-12);
  m.add(0.62);
  DOUBLES_EQUAL(0.605, m.median(), 1e-12);  // even count: mean of the middle two
  for (std::uint32_t k = 0; k < ScalarMedian::kCap; ++k) m.add(2.0);
  CHECK_EQUAL(ScalarMedian::kCap, m.n());
  DOUBLES_EQUAL(2.0, m.median(), 0);  // the old samples are overwritten
  DOUBLES_EQUAL(0.0, m.mad(), 0);
}

TEST(Estimators, VelocityAtAnExposureFromTheHistory) {
  PositionHistory h;
  double v[3];
  CHECK_FALSE(h.velocity_at(0, v));
  for (int k = 0; k <= 40; ++k) {  // 0.3 m/s along x, 0.1 m/s down, 20 Hz
    const double p[3] = {0.3 * k * 0.05, 1.0, 2.0 - 0.1 * k * 0.05};
    h.record(static_cast<std::uint64_t>(k) * 50000, p);
  }
  const double stale[3] = {9, 9, 9};
  h.record(1000000, stale);  // not newer than the newest: dropped
  DOUBLES_EQUAL(2.0, h.newest_m()[0] / 0.3, 1e-9);
  CHECK(h.velocity_at(1000000, v));
  DOUBLES_EQUAL(0.3, v[0], 1e-9);
  DOUBLES_EQUAL(0.0, v[1], 1e-9);
  DOUBLES_EQUAL(-0.1, v[2], 1e-9);
  CHECK_FALSE(h.velocity_at(5000000, v));  // far after the newest sample
  const double ref[3] = {0.6, 1.0, 0};
  double sum[2];
  std::uint64_t oldest = 0;
  const std::uint32_t n = h.window_offset(2000000, 100000, ref, sum, &oldest);
  CHECK_EQUAL(3u, n);  // 1.9, 1.95, 2.0 s
  CHECK_EQUAL(1900000u, oldest);
  DOUBLES_EQUAL(3 * 0.6 - 3 * 0.6 + 0.3 * (1.9 + 1.95 + 2.0) - 3 * 0.6, sum[0], 1e-9);
}

TEST(Estimators, RobustGearYawFollowsTheMainModeWhereTheMeanIsPulledAway) {
  PlatformYaw y;
  double out = 0;
  CHECK_FALSE(y.gear_yaw(0.0, true, out));
  const double deg = M_PI / 180.0;
  for (int k = 0; k < 8; ++k) y.add((47.0 + 0.4 * k) * deg);  // the top's side
  const double others_deg[] = {4, 5, 6, 7, 8, 4, 65, 79};  // views of the wrong edges
  for (double o : others_deg) y.add(o * deg);
  CHECK(y.gear_yaw(0.0, true, out));
  DOUBLES_EQUAL(48.4 - 90.0, out / deg, 0.5);  // nearest equivalent heading to 0: -41.6 deg
  CHECK(y.gear_yaw(0.0, false, out));
  CHECK(std::fabs(out / deg - (48.4 - 90.0)) > 5.0);  // the circular mean is pulled off (by ~6 deg)
}

TEST(Estimators, OpeningEdgesMeasureTheBoxFromEachEdgesMedian) {
  OpeningEdges e;
  double c[3];
  CHECK_FALSE(e.centre(0.0, c));
  for (int k = 0; k < 9; ++k) {
    VisionWaypoint w;
    w.has_size = true;
    w.position_m[0] = 3.0;  // heading 0: the wall is ahead along x, its tangent along y
    w.position_m[1] = 0.4;
    w.position_m[2] = 1.2;
    w.width_m = 0.6;
    w.height_m = 0.6;
    if (k % 3 == 0) {  // the right edge on the room behind: the box shrinks from that side only
      w.width_m = 0.5;
      w.position_m[1] = 0.35;
    }
    e.add(w, 0.0);
  }
  DOUBLES_EQUAL(0.6, e.width_m(), 1e-9);
  DOUBLES_EQUAL(0.6, e.height_m(), 1e-9);
  CHECK(e.centre(0.0, c));
  DOUBLES_EQUAL(3.0, c[0], 1e-9);
  DOUBLES_EQUAL(0.4, c[1], 1e-9);
  DOUBLES_EQUAL(1.2, c[2], 1e-9);
}

TEST(Estimators, ThePositionAtAFramesExposureIsInterpolatedFromTheHistory) {
  // A waypoint 450 ms old is placed where the vehicle was 450 ms ago, not where it is now.
  PositionHistory h;
  for (int k = 0; k <= 20; ++k) {  // 1 m/s along x, 20 Hz
    const double p[3] = {0.05 * k, 0.0, 1.5};
    h.record(static_cast<std::uint64_t>(k) * 50000u, p);
  }
  double p[3];
  CHECK(h.position_at(1000000u - 450000u, p));
  DOUBLES_EQUAL(0.55, p[0], 1e-9);
  CHECK(h.position_at(1020000u, p));  // just past the newest sample: the newest
  DOUBLES_EQUAL(1.0, p[0], 1e-12);
  CHECK_FALSE(h.position_at(1200000u, p));  // beyond it
  PositionHistory empty;
  CHECK_FALSE(empty.position_at(0, p));
}

TEST(Estimators, FramePeriodIsTheMedianIntervalAndIgnoresIdleGaps) {
  FramePeriod f;
  DOUBLES_EQUAL(0.5, f.period_s(0.5), 1e-12);
  f.record(0);
  DOUBLES_EQUAL(0.5, f.period_s(0.5), 1e-12);  // one frame: no interval yet
  f.record(100000);
  f.record(200000);
  f.record(450000);  // one late frame
  f.record(550000);
  DOUBLES_EQUAL(0.1, f.period_s(0.5), 1e-12);
  f.record(550000 + 10000000);  // vision idle for 10 s
  CHECK_EQUAL(4u, f.intervals());
}

// A view that tracked features over only part of the top has a shorter footprint, and its
// centre can be off by half of what is missing. The top's size is the largest footprint views
// spread over time agree on: a burst of inflated footprints from one reference frame, or a
// long thin line of stray matches seen once, is not the top.
TEST(Estimators, TopSizeIsTheLargestSizeViewsSpreadOverTimeAgreeOn) {
  TopSize t;
  double l = 0, s = 0;
  std::uint64_t t_us = 0;
  CHECK_FALSE(t.size(l, s));
  DOUBLES_EQUAL(0.0, t.fragment_bias_m(0.1, 0.1), 0);  // size unknown: no bias claimed
  for (int i = 0; i < 20; ++i, t_us += 200000) t.add(0.31, 0.27, t_us);  // part of a 0.44 x 0.27 top, 4 s
  CHECK(t.size(l, s));
  DOUBLES_EQUAL(0.31, l, 1e-12);  // all it has seen so far
  for (int i = 0; i < 5; ++i, t_us += 100000) t.add(0.42, 0.33, t_us);  // a 0.4 s burst, one reference
  t.add(0.64, 0.27, t_us);                                            // once: inflated by stray matches
  t.add(0.50, 0.12, t_us += 100000);                                  // once: a thin line of matches
  CHECK(t.size(l, s));
  DOUBLES_EQUAL(0.31, l, 1e-12);
  for (int i = 0; i < 3; ++i, t_us += 1000000) t.add(i % 2 ? 0.27 : 0.44, i % 2 ? 0.44 : 0.27, t_us);  // the whole top
  CHECK(t.size(l, s));
  DOUBLES_EQUAL(0.44, l, 1e-12);
  DOUBLES_EQUAL(0.27, s, 1e-12);
  DOUBLES_EQUAL(0.065, t.fragment_bias_m(0.31, 0.27), 1e-12);  // (0.44 - 0.31) / 2
  DOUBLES_EQUAL(0.075, t.fragment_bias_m(0.50, 0.12), 1e-12);  // the thin stray: (0.27 - 0.12) / 2
  DOUBLES_EQUAL(0.0, t.fragment_bias_m(0.27, 0.45), 1e-12);    // as large: no shortfall
  t.add(std::nan(""), 0.3, t_us);
  t.add(-1.0, 0.3, t_us);
  CHECK_EQUAL(30u, t.views());  // non-finite and non-positive sides are not views
}

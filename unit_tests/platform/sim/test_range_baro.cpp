// The simulated range sensor and barometer: what the beam sees, how the readings behave, and
// that neither changes the rest of the world's numbers.
#include <cmath>
#include <vector>

#include <CppUTest/TestHarness.h>

#include "sim_devices.hpp"
#include "world.hpp"

namespace {

using fsw::dev::DevStatus;

// The paper's platform (a): a 0.432 x 0.279 x 0.109 m box centred at (1.8, 0.6), turned
// square to the world axes here so that its edges are easy to aim at.
constexpr double kBoxX_m = 1.8, kBoxY_m = 0.6, kBoxHalfX_m = 0.216, kBoxTop_m = 0.109;

sim::Scenario hover_at(double x_m, double y_m, double height_m) {
  sim::Scenario sc = sim::default_landing_scenario();
  sc.vehicle.start_xy_m = {x_m, y_m};
  sc.vehicle.start_height_m = height_m;
  sc.vehicle.start_armed = true;
  sc.scene.boxes[0].yaw_deg = 0.0;
  return sc;
}

void init(sim::World& w, const sim::Scenario& sc) {
  std::string err;
  CHECK_TEXT(w.init(sc, &err, false), err.c_str());
}

// Range samples over a hover of duration_s, in-range readings only.
std::vector<double> hover_ranges(sim::World& w, double duration_s, int* out_of_range = nullptr) {
  sim::SimRangeSource range(w);
  std::vector<double> r;
  int oor = 0;
  for (std::uint64_t t = 1000; t <= static_cast<std::uint64_t>(duration_s * 1e6); t += 5000) {
    w.advance_to(t);
    fsw::dev::RangeSample s;
    if (range.poll(s) != DevStatus::kOk) continue;
    if (s.in_range) r.push_back(s.range_m);
    else ++oor;
  }
  if (out_of_range) *out_of_range = oor;
  return r;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

}  // namespace

TEST_GROUP(SimRange){};

TEST(SimRange, BeamCrossingABoxEdgeJumpsByTheBoxHeight) {
  sim::World w;
  init(w, hover_at(0.0, 0.0, 1.0));
  const Eigen::Vector3d down(0, 0, -1);
  double before = 0, after = 0;
  const double edge_x = kBoxX_m - kBoxHalfX_m;
  CHECK(w.ray_cast_m(Eigen::Vector3d(edge_x - 0.001, kBoxY_m, 1.2), down, before));
  CHECK(w.ray_cast_m(Eigen::Vector3d(edge_x + 0.001, kBoxY_m, 1.2), down, after));
  DOUBLES_EQUAL(1.2, before, 1e-9);
  DOUBLES_EQUAL(kBoxTop_m, before - after, 1e-9);
}

TEST(SimRange, TiltedBeamReadsTheSlantRange) {
  sim::World w;
  init(w, hover_at(0.0, 0.0, 1.0));
  const double tilt = 20.0 * M_PI / 180.0;
  double d = 0;
  CHECK(w.ray_cast_m(Eigen::Vector3d(-2.0, -2.0, 1.0), Eigen::Vector3d(std::sin(tilt), 0, -std::cos(tilt)), d));
  DOUBLES_EQUAL(1.0 / std::cos(tilt), d, 1e-9);
  // A beam that points up meets nothing.
  CHECK_FALSE(w.ray_cast_m(Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0, 0, 1), d));
}

TEST(SimRange, ABoxSideSeenAtASlantIsNearerThanTheFloor) {
  sim::World w;
  init(w, hover_at(0.0, 0.0, 1.0));
  // From beside the box at the height of its middle, looking sideways-down into its side.
  const Eigen::Vector3d o(kBoxX_m - kBoxHalfX_m - 0.05, kBoxY_m, 0.06);
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.0, -0.2).normalized();
  double d = 0;
  CHECK(w.ray_cast_m(o, dir, d));
  DOUBLES_EQUAL(0.05 / dir.x(), d, 1e-9);
}

TEST(SimRange, HoverReadsTheHeightOfTheSensorAboveTheSurfaceBelow) {
  sim::Scenario sc = hover_at(-1.0, -1.0, 0.8);
  sim::World floor_world;
  init(floor_world, sc);
  const double floor_truth = floor_world.truth().p_w.z();
  const std::vector<double> over_floor = hover_ranges(floor_world, 0.5);
  CHECK(over_floor.size() >= 20);  // 50 Hz for half a second
  DOUBLES_EQUAL(floor_truth, mean(over_floor), 0.01);

  sc.vehicle.start_xy_m = {kBoxX_m, kBoxY_m};
  sim::World box_world;
  init(box_world, sc);
  const std::vector<double> over_box = hover_ranges(box_world, 0.5);
  DOUBLES_EQUAL(box_world.truth().p_w.z() - kBoxTop_m, mean(over_box), 0.01);
}

TEST(SimRange, BeyondTheMaximumRangeTheSampleSaysOutOfRange) {
  sim::Scenario sc = hover_at(-1.0, -1.0, 0.8);
  sc.range.max_range_m = 0.5;
  sim::World w;
  init(w, sc);
  int out_of_range = 0;
  const std::vector<double> r = hover_ranges(w, 0.3, &out_of_range);
  CHECK(r.empty());
  CHECK(out_of_range >= 10);
}

TEST(SimRange, DropoutsLoseSamplesAndAreCounted) {
  sim::Scenario sc = hover_at(-1.0, -1.0, 0.8);
  sc.range.dropout_probability = 0.5;
  sim::World w;
  init(w, sc);
  const std::vector<double> r = hover_ranges(w, 1.0);
  CHECK(w.range_dropped() > 10);
  CHECK(r.size() > 10 && r.size() < 40);  // about half of 50
}

TEST(SimRange, AbsentSensorIsNotOpen) {
  sim::Scenario sc = hover_at(-1.0, -1.0, 0.8);
  sc.range.present = false;
  sc.baro.present = false;
  sim::World w;
  init(w, sc);
  w.advance_to(100000);
  fsw::dev::RangeSample r;
  fsw::dev::BaroSample b;
  CHECK(sim::SimRangeSource(w).poll(r) == DevStatus::kNotOpen);
  CHECK(sim::SimBaroSource(w).poll(b) == DevStatus::kNotOpen);
}

TEST(SimRange, ScenarioRejectsAWindowThatIsEmpty) {
  sim::Scenario sc = hover_at(-1.0, -1.0, 0.8);
  sc.range.min_range_m = 0.5;
  sc.range.max_range_m = 0.4;
  const sim::ScenarioError e = sim::validate_scenario(sc);
  CHECK_FALSE(e.ok);
  STRCMP_EQUAL("range.min_range_m", e.key.c_str());
}

TEST_GROUP(SimBaro){};

TEST(SimBaro, ReadsHeightPlusOffsetWithNoise) {
  sim::Scenario sc = hover_at(-1.0, -1.0, 0.8);
  sc.baro.offset_m = 12.0;
  sc.baro.drift_m_per_sqrt_s = 0.0;
  sim::World w;
  init(w, sc);
  sim::SimBaroSource baro(w);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::uint64_t t = 5000; t <= 2000000; t += 5000) {
    w.advance_to(t);
    fsw::dev::BaroSample s;
    if (baro.poll(s) != DevStatus::kOk) continue;
    const double e = s.altitude_m - 12.0 - w.truth().p_w.z();
    sum += e;
    sum2 += e * e;
    ++n;
  }
  CHECK(n >= 95);  // 50 Hz for two seconds
  const double m = sum / n, sd = std::sqrt(sum2 / n - m * m);
  DOUBLES_EQUAL(0.0, m, 0.05);
  DOUBLES_EQUAL(sc.baro.noise_m, sd, 0.03);
}

TEST(SimBaro, DriftWandersSlowly) {
  sim::Scenario sc = hover_at(-1.0, -1.0, 0.0);
  sc.vehicle.start_armed = false;  // standing on the floor: the truth does not move
  sc.baro.noise_m = 0.0;
  sc.baro.drift_m_per_sqrt_s = 0.05;
  sim::World w;
  init(w, sc);
  sim::SimBaroSource baro(w);
  double first = NAN, last = NAN, max_step = 0, prev = NAN;
  for (std::uint64_t t = 5000; t <= 20000000; t += 20000) {
    w.advance_to(t);
    fsw::dev::BaroSample s;
    if (baro.poll(s) != DevStatus::kOk) continue;
    if (std::isnan(first)) first = s.altitude_m;
    if (!std::isnan(prev)) max_step = std::fmax(max_step, std::fabs(s.altitude_m - prev));
    prev = last = s.altitude_m;
  }
  CHECK(std::fabs(last - first) > 1e-3);  // it drifted ...
  CHECK(max_step < 0.05 * std::sqrt(0.02) * 6.0);  // ... in small steps (6 sigma of one 20 ms step)
}

TEST_GROUP(SimNewSensorsDeterminism){};

TEST(SimNewSensorsDeterminism, RangeAndBaroNeverChangeTheTrajectoryOrTheImu) {
  sim::Scenario with = hover_at(-1.0, -1.0, 0.8);
  with.range.dropout_probability = 0.3;
  with.baro.dropout_probability = 0.3;
  sim::Scenario without = with;
  without.range.present = false;
  without.baro.present = false;
  sim::World a, b;
  init(a, with);
  init(b, without);
  fsw::dev::ImuSample ia[64], ib[64];
  for (std::uint64_t t = 10000; t <= 1000000; t += 10000) {
    a.advance_to(t);
    b.advance_to(t);
    const std::size_t na = a.drain_imu(ia, 64), nb = b.drain_imu(ib, 64);
    CHECK_EQUAL(nb, na);
    for (std::size_t k = 0; k < na; ++k) CHECK(ia[k].specific_force_mps2[2] == ib[k].specific_force_mps2[2]);
  }
  CHECK(a.truth().p_w == b.truth().p_w);
}

TEST(SimNewSensorsDeterminism, TheEstimatorsImuReaderSeesTheSameSamples) {
  sim::World w;
  init(w, hover_at(-1.0, -1.0, 0.8));
  w.advance_to(50000);
  fsw::dev::ImuSample main_reader[64], nav_reader[64];
  const std::size_t n_main = w.drain_imu(main_reader, 64);
  const std::size_t n_nav = sim::SimNavImuSource(w).drain(nav_reader, 64);
  CHECK_EQUAL(50u, n_main);
  CHECK_EQUAL(n_main, n_nav);
  for (std::size_t k = 0; k < n_main; ++k) {
    CHECK_EQUAL(main_reader[k].time_us, nav_reader[k].time_us);
    CHECK(main_reader[k].specific_force_mps2[0] == nav_reader[k].specific_force_mps2[0]);
  }
}

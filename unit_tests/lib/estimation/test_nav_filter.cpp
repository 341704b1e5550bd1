// NavFilter, the onboard estimator, flown against synthetic truth: a level vehicle whose
// acceleration the test chooses, an IMU with bias and noise, a range sensor over a floor
// with one box, a drifting barometer, and (where a test says so) a body-velocity source.
#include <cmath>
#include <cstdint>

#include <CppUTest/TestHarness.h>

#include "alloc_probe.hpp"
#include "nav_filter.hpp"

namespace {

using estimation::NavFilter;
using estimation::Verdict;

constexpr double kG = 9.80665;
constexpr std::uint64_t kImuStep_us = 1000;   // 1 kHz
constexpr std::uint64_t kAidStep_us = 20000;  // range, baro, velocity at 50 Hz

// Deterministic normal numbers (splitmix64 + Box-Muller) so every run of a test is the same.
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : s_(seed) {}
  double normal() {
    const double u1 = std::fmax(uniform(), 1e-300), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  double uniform() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
  }
  std::uint64_t s_;
};

// A box 0.109 m tall whose near edge is at x = 1 m (the paper's platform height).
constexpr double kBoxEdgeX_m = 1.0, kBoxTop_m = 0.109;
double surface_below_m(double x_m) { return x_m >= kBoxEdgeX_m ? kBoxTop_m : 0.0; }

struct Truth {
  double p[3] = {0, 0, 0};
  double v[3] = {0, 0, 0};
};

// Flies truth with the acceleration a test asks for and hands the filter the sensor samples.
class Flight {
 public:
  double accel_bias[3] = {0.04, -0.03, 0.05};
  double gyro_bias[3] = {0.002, -0.001, 0.0015};
  double accel_noise_mps2 = 0.05;   // per 1 kHz sample
  double gyro_noise_radps = 0.003;  // per 1 kHz sample
  double range_noise_m = 0.005;
  double baro_noise_m = 0.10;
  double baro_drift_m_per_rts = 0.005;
  bool velocity_aid = false;
  double velocity_sigma_mps = 0.05;

  explicit Flight(double start_height_m, std::uint64_t seed = 7) : noise_(seed) {
    truth.p[2] = start_height_m;
    const double start[3] = {0, 0, start_height_m};
    filter.reset(start, 0.0, 0.0);
  }

  // Flies duration_s with a constant acceleration (world frame). After each IMU sample the
  // check is called with the filter and the truth.
  template <class Check>
  void fly(double duration_s, const double accel_w[3], Check check) {
    const std::uint64_t end_us = now_us_ + static_cast<std::uint64_t>(std::llround(duration_s * 1e6));
    while (now_us_ < end_us) {
      now_us_ += kImuStep_us;
      const double dt = kImuStep_us * 1e-6;
      for (int i = 0; i < 3; ++i) {
        truth.p[i] += truth.v[i] * dt + 0.5 * accel_w[i] * dt * dt;
        truth.v[i] += accel_w[i] * dt;
      }
      fsw::dev::ImuSample s;
      s.time_us = now_us_;
      s.has_gyro = true;
      for (int i = 0; i < 3; ++i) {
        const double f = accel_w[i] + (i == 2 ? kG : 0.0);  // level: body axes = world axes
        s.specific_force_mps2[i] = static_cast<float>(f + accel_bias[i] + accel_noise_mps2 * noise_.normal());
        s.angular_rate_radps[i] = static_cast<float>(gyro_bias[i] + gyro_noise_radps * noise_.normal());
      }
      (void)filter.propagate(s);
      if (now_us_ % kAidStep_us == 0) aid();
      check(filter, truth);
    }
  }
  void hover(double duration_s) {
    const double zero[3] = {0, 0, 0};
    fly(duration_s, zero, [](const NavFilter&, const Truth&) {});
  }
  std::uint64_t now_us() const { return now_us_; }

  NavFilter filter;
  Truth truth;

 private:
  void aid() {
    fsw::dev::RangeSample r;
    r.time_us = now_us_;
    r.in_range = true;
    r.range_m = static_cast<float>(truth.p[2] - surface_below_m(truth.p[0]) + range_noise_m * noise_.normal());
    (void)filter.update_range(r);
    baro_drift_m_ += baro_drift_m_per_rts * std::sqrt(kAidStep_us * 1e-6) * noise_.normal();
    fsw::dev::BaroSample b;
    b.time_us = now_us_;
    b.altitude_m = static_cast<float>(100.0 + truth.p[2] + baro_drift_m_ + baro_noise_m * noise_.normal());
    (void)filter.update_baro(b);
    if (velocity_aid) {
      estimation::BodyVelocitySample v;
      v.time_us = now_us_;
      for (int i = 0; i < 3; ++i) {
        v.velocity_b_mps[i] = truth.v[i] + velocity_sigma_mps * noise_.normal();
        v.covariance_m2ps2[4 * i] = velocity_sigma_mps * velocity_sigma_mps;
      }
      (void)filter.update_body_velocity(v);
    }
  }

  Noise noise_;
  std::uint64_t now_us_ = 0;
  double baro_drift_m_ = 0.0;
};

// Stands on the floor long enough to level, then returns.
void level_on_ground(Flight& f) {
  f.hover(0.5);
  CHECK(f.filter.levelled());
  CHECK(f.filter.vertical_valid());
}

void check_covariance_healthy(const estimation::StateCov& P) {
  CHECK((P - P.transpose()).cwiseAbs().maxCoeff() < 1e-12);
  Eigen::SelfAdjointEigenSolver<estimation::StateCov> eig(P);
  CHECK(eig.eigenvalues().minCoeff() > 0.0);
}

}  // namespace

TEST_GROUP(NavFilterHeight){};

TEST(NavFilterHeight, HoverWithNoisySensorsStaysWithinTwoCentimetres) {
  Flight f(1.0);
  level_on_ground(f);
  double worst_height = 0, worst_vz = 0;
  const double zero[3] = {0, 0, 0};
  f.fly(60.0, zero, [&](const NavFilter& n, const Truth& t) {
    worst_height = std::fmax(worst_height, std::fabs(n.position_m().z() - t.p[2]));
    worst_vz = std::fmax(worst_vz, std::fabs(n.velocity_mps().z() - t.v[2]));
  });
  CHECK(worst_height < 0.02);
  CHECK(worst_vz < 0.05);
  // The accelerometer's z bias is learnt (the range and baro observe it).
  DOUBLES_EQUAL(f.accel_bias[2], f.filter.accel_bias_mps2().z(), 0.01);
  CHECK(f.filter.vertical_valid());
}

TEST(NavFilterHeight, AClimbFromTheFloorToTwoMetresIsTracked) {
  Flight f(0.0);
  level_on_ground(f);
  double worst = 0;
  auto track = [&](const NavFilter& n, const Truth& t) {
    worst = std::fmax(worst, std::fabs(n.position_m().z() - t.p[2]));
  };
  const double up[3] = {0, 0, 1.0}, cruise[3] = {0, 0, 0}, brake[3] = {0, 0, -1.0};
  f.fly(0.5, up, track);      // to 0.5 m/s
  f.fly(3.5, cruise, track);  // 1.75 m
  f.fly(0.5, brake, track);   // stop at 2.0 m
  DOUBLES_EQUAL(2.0, f.truth.p[2], 1e-6);
  CHECK(worst < 0.03);
  DOUBLES_EQUAL(0.0, f.filter.velocity_mps().z(), 0.05);
}

TEST(NavFilterHeight, ABoxEdgeUnderTheBeamMovesTheSurfaceNotTheHeight) {
  Flight f(1.0);
  level_on_ground(f);
  f.hover(2.0);
  // Sideways at 0.3 m/s across the box edge at x = 1 m, height unchanged.
  const double go[3] = {0.6, 0, 0}, cruise[3] = {0, 0, 0};
  const double z_before = f.filter.position_m().z();
  f.fly(0.5, go, [](const NavFilter&, const Truth&) {});
  double worst = 0;
  f.fly(6.0, cruise, [&](const NavFilter& n, const Truth& t) {
    worst = std::fmax(worst, std::fabs(n.position_m().z() - t.p[2]));
  });
  CHECK(f.truth.p[0] > kBoxEdgeX_m + 0.5);  // it crossed
  CHECK_EQUAL(1u, f.filter.counters().surface_changes);
  DOUBLES_EQUAL(kBoxTop_m, f.filter.surface_height_m(), 0.01);
  CHECK(worst < 0.02);  // nowhere near the 0.109 m step
  DOUBLES_EQUAL(z_before, f.filter.position_m().z(), 0.02);
}

TEST(NavFilterHeight, BackOverTheFloorTheHeightIsTiedToTheFloorAgain) {
  Flight f(1.0);
  level_on_ground(f);
  const double go[3] = {0.6, 0, 0}, back[3] = {-0.6, 0, 0}, cruise[3] = {0, 0, 0};
  double worst = 0;
  auto track = [&](const NavFilter& n, const Truth& t) { worst = std::fmax(worst, std::fabs(n.position_m().z() - t.p[2])); };
  f.fly(0.5, go, track);  // 0.3 m/s towards the box
  f.fly(5.0, cruise, track);
  f.fly(1.0, back, track);  // 0.3 m/s back
  f.fly(5.0, cruise, track);
  CHECK(f.truth.p[0] < kBoxEdgeX_m - 0.3);  // over the floor again
  CHECK_EQUAL(2u, f.filter.counters().surface_changes);
  DOUBLES_EQUAL(0.0, f.filter.surface_height_m(), 1e-12);  // the remembered floor, exactly
  CHECK(worst < 0.02);
}

TEST(NavFilterHeight, BarometerBiasIsLearntAndItsDriftDoesNotMoveTheHeight) {
  Flight f(1.0);
  f.baro_drift_m_per_rts = 0.05;  // ten times the default: 0.4 m over a minute
  level_on_ground(f);
  double worst = 0;
  const double zero[3] = {0, 0, 0};
  f.fly(60.0, zero, [&](const NavFilter& n, const Truth& t) {
    worst = std::fmax(worst, std::fabs(n.position_m().z() - t.p[2]));
  });
  CHECK(worst < 0.02);
  DOUBLES_EQUAL(100.0, f.filter.baro_bias_m(), 0.5);
}

TEST_GROUP(NavFilterHorizontal){};

TEST(NavFilterHorizontal, WithoutAHorizontalSourceTheDriftBoundIsDeclared) {
  Flight f(1.0);
  level_on_ground(f);
  f.hover(20.0);
  CHECK(f.filter.vertical_valid());
  CHECK_FALSE(f.filter.horizontal_valid());  // the sigma grew past max_horizontal_sigma_m
  CHECK(f.filter.horizontal_sigma_m() > 0.1);
}

TEST(NavFilterHorizontal, AVelocityUpdateBoundsHorizontalDrift) {
  const double zero[3] = {0, 0, 0};
  double unaided_error = 0;
  {
    Flight f(1.0);
    level_on_ground(f);
    f.fly(60.0, zero, [](const NavFilter&, const Truth&) {});
    unaided_error = std::hypot(f.filter.position_m().x() - f.truth.p[0], f.filter.position_m().y() - f.truth.p[1]);
  }
  Flight f(1.0);
  f.velocity_aid = true;
  level_on_ground(f);
  double worst_v = 0;
  f.fly(60.0, zero, [&](const NavFilter& n, const Truth& t) {
    if (n.time_us() > 5000000) worst_v = std::fmax(worst_v, std::hypot(n.velocity_mps().x() - t.v[0], n.velocity_mps().y() - t.v[1]));
  });
  const double aided_error = std::hypot(f.filter.position_m().x() - f.truth.p[0], f.filter.position_m().y() - f.truth.p[1]);
  CHECK(unaided_error > 10.0);  // the accelerometer biases alone: tens of metres in a minute
  CHECK(aided_error < 0.3);     // velocity aiding leaves only a slow random walk
  CHECK(worst_v < 0.05);
  CHECK(f.filter.counters().velocity.used > 2900);
  CHECK_EQUAL(0u, f.filter.counters().velocity.gated);
}

TEST_GROUP(NavFilterInputs){};

TEST(NavFilterInputs, NonFiniteOutOfOrderAndGappedImuSamplesAreRejectedAndCounted) {
  Flight f(1.0);
  level_on_ground(f);
  const std::uint64_t t = f.now_us();
  const Eigen::Vector3d p_before = f.filter.position_m();
  fsw::dev::ImuSample s;
  s.has_gyro = true;
  s.specific_force_mps2[2] = static_cast<float>(kG);
  s.time_us = t + 1000;
  s.specific_force_mps2[0] = NAN;
  CHECK(f.filter.propagate(s) == Verdict::kNotFinite);
  s.specific_force_mps2[0] = 0;
  s.time_us = t - 5000;  // back in time
  CHECK(f.filter.propagate(s) == Verdict::kOutOfOrder);
  s.time_us = t;  // the same time again
  CHECK(f.filter.propagate(s) == Verdict::kOutOfOrder);
  s.has_gyro = false;
  s.time_us = t + 1000;
  CHECK(f.filter.propagate(s) == Verdict::kUnusable);
  s.has_gyro = true;
  s.time_us = t + 500000;  // half a second of silence
  CHECK(f.filter.propagate(s) == Verdict::kGap);
  CHECK_EQUAL(1u, f.filter.counters().imu_gaps);
  CHECK_EQUAL(5u, f.filter.counters().imu.rejected);
  CHECK_EQUAL(3u, f.filter.counters().imu.invalid);
  CHECK((f.filter.position_m() - p_before).norm() < 1e-9);  // nothing was integrated
  CHECK(f.filter.position_m().allFinite());
}

TEST(NavFilterInputs, BadRangeBaroAndVelocitySamplesAreRejectedAndCounted) {
  Flight f(1.0);
  level_on_ground(f);
  f.hover(0.11);  // t falls between two 50 Hz aiding samples
  const std::uint64_t t = f.filter.time_us();
  const double z_before = f.filter.position_m().z();
  const estimation::NavCounters before = f.filter.counters();  // samples that came while levelling

  fsw::dev::RangeSample r;
  r.in_range = true;
  r.range_m = NAN;
  r.time_us = t;
  CHECK(f.filter.update_range(r) == Verdict::kNotFinite);
  r.range_m = 1.0f;
  r.time_us = t + 1000;  // the filter has not reached it yet
  CHECK(f.filter.update_range(r) == Verdict::kFuture);
  r.time_us = t - 200000;  // older than max_measurement_lag_us
  CHECK(f.filter.update_range(r) == Verdict::kOutOfOrder);  // the test's own 50 Hz samples were newer
  r.in_range = false;
  r.time_us = t;
  CHECK(f.filter.update_range(r) == Verdict::kUnusable);
  CHECK_EQUAL(1u, f.filter.counters().range_out_of_window);

  fsw::dev::BaroSample b;
  b.altitude_m = INFINITY;
  b.time_us = t;
  CHECK(f.filter.update_baro(b) == Verdict::kNotFinite);
  b.altitude_m = 500.0f;  // 400 m off: far outside the gate
  CHECK(f.filter.update_baro(b) == Verdict::kGated);

  estimation::BodyVelocitySample v;
  v.time_us = t - 2000;  // each sample seen counts for the order check, so each is newer
  v.covariance_m2ps2[0] = v.covariance_m2ps2[4] = 0.01;  // z variance 0: not positive definite
  CHECK(f.filter.update_body_velocity(v) == Verdict::kUnusable);
  v.covariance_m2ps2[8] = 0.01;
  v.velocity_b_mps[1] = NAN;
  CHECK(f.filter.update_body_velocity(v) == Verdict::kNotFinite);
  v.velocity_b_mps[1] = 3.0;  // 3 m/s while hovering
  v.time_us = t;
  CHECK(f.filter.update_body_velocity(v) == Verdict::kGated);

  const estimation::NavCounters& after = f.filter.counters();
  CHECK_EQUAL(3u, after.range.rejected - before.range.rejected);
  CHECK_EQUAL(2u, after.baro.rejected - before.baro.rejected);
  CHECK_EQUAL(1u, after.baro.gated - before.baro.gated);
  CHECK_EQUAL(3u, after.velocity.rejected - before.velocity.rejected);
  DOUBLES_EQUAL(z_before, f.filter.position_m().z(), 1e-9);  // none of them moved the state
}

TEST(NavFilterInputs, AStaleMeasurementIsRejected) {
  Flight f(1.0);
  level_on_ground(f);
  // A fresh filter time far ahead of the newest range sample the filter has seen.
  f.hover(0.2);
  estimation::BodyVelocitySample v;
  v.covariance_m2ps2[0] = v.covariance_m2ps2[4] = v.covariance_m2ps2[8] = 0.01;
  v.time_us = f.filter.time_us() - 100000;  // 100 ms old; the lag bound is 50 ms
  CHECK(f.filter.update_body_velocity(v) == Verdict::kStale);
  CHECK_EQUAL(1u, f.filter.counters().velocity.invalid);
}

TEST(NavFilterInputs, BeforeLevellingMeasurementsWait) {
  NavFilter n;
  fsw::dev::RangeSample r;
  r.in_range = true;
  r.range_m = 1.0f;
  r.time_us = 1000;
  CHECK(n.update_range(r) == Verdict::kNotReady);
  CHECK_FALSE(n.vertical_valid());
}

TEST_GROUP(NavFilterCovariance){};

TEST(NavFilterCovariance, StaysSymmetricPositiveThroughAFlightWithEveryUpdate) {
  Flight f(0.0);
  f.velocity_aid = true;
  level_on_ground(f);
  const double up[3] = {0.2, 0.1, 0.8}, cruise[3] = {0, 0, 0}, brake[3] = {-0.2, -0.1, -0.8};
  f.fly(1.0, up, [](const NavFilter&, const Truth&) {});
  f.fly(4.0, cruise, [](const NavFilter&, const Truth&) {});
  f.fly(1.0, brake, [](const NavFilter&, const Truth&) {});
  check_covariance_healthy(f.filter.covariance());
  CHECK_EQUAL(0u, f.filter.counters().covariance_repairs);
}

TEST(NavFilterCovariance, HeightSigmaMatchesTheActualError) {
  // Consistency: over a hover the height error stays inside three predicted sigma.
  Flight f(1.0);
  level_on_ground(f);
  int outside = 0, n = 0;
  const double zero[3] = {0, 0, 0};
  f.fly(30.0, zero, [&](const NavFilter& nf, const Truth& t) {
    ++n;
    if (std::fabs(nf.position_m().z() - t.p[2]) > 3.0 * nf.sigma(estimation::kP + 2)) ++outside;
  });
  CHECK(outside < n / 100);
}

TEST_GROUP(NavFilterMemory){};

TEST(NavFilterMemory, NothingIsAllocatedPerSample) {
  if (!fsw::test::AllocProbe::enabled()) return;  // sanitizer builds own malloc
  Flight f(0.0);
  f.velocity_aid = true;
  level_on_ground(f);
  const double up[3] = {0.3, 0, 0.5};
  const std::uint64_t before = fsw::test::AllocProbe::thread_allocs();
  f.fly(2.0, up, [](const NavFilter&, const Truth&) {});  // 2000 IMU samples, 100 of each update
  CHECK_EQUAL(before, fsw::test::AllocProbe::thread_allocs());
}

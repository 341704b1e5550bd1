// PoseMonitor: state from samples, staleness, jump rejection, re-acquisition, bad input.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "pose_monitor.hpp"

using fsw::dev::PoseSample;
using pose::PoseMonitor;
using pose::PoseVerdict;

namespace {
PoseSample sample(std::uint64_t t_us, double x, double y, double z, double yaw = 0.0) {
  PoseSample s;
  s.time_us = t_us;
  s.frame_number = static_cast<std::uint32_t>(t_us / 10000);
  s.position_m[0] = x;
  s.position_m[1] = y;
  s.position_m[2] = z;
  s.quat_wxyz[0] = std::cos(yaw / 2);
  s.quat_wxyz[1] = 0;
  s.quat_wxyz[2] = 0;
  s.quat_wxyz[3] = std::sin(yaw / 2);
  return s;
}
}  // namespace

TEST_GROUP(PoseMonitor) {
  PoseMonitor mon;
};

TEST(PoseMonitor, FirstSampleSeedsStateWithoutVelocity) {
  CHECK(mon.update(sample(10000, 1, 2, 3, 0.5)) == PoseVerdict::kFirst);
  CHECK(mon.state().valid);
  CHECK_FALSE(mon.state().velocity_valid);
  DOUBLES_EQUAL(2.0, mon.state().position_m[1], 1e-12);
  DOUBLES_EQUAL(0.5, mon.state().euler_rad[2], 1e-9);
}

TEST(PoseMonitor, VelocityConvergesToConstantSpeed) {
  // 100 Hz, moving at 0.8 m/s along x and -0.3 m/s along z.
  for (int k = 0; k < 100; ++k) {
    const double t = k * 0.01;
    mon.update(sample(10000 + k * 10000, 0.8 * t, 0, 2.0 - 0.3 * t));
  }
  CHECK(mon.state().velocity_valid);
  DOUBLES_EQUAL(0.8, mon.state().velocity_mps[0], 1e-6);
  DOUBLES_EQUAL(-0.3, mon.state().velocity_mps[2], 1e-6);
  CHECK_EQUAL(100u, mon.counters().accepted);
}

TEST(PoseMonitor, VelocityFilterAttenuatesNoise) {
  // +-2 mm alternating noise at 100 Hz would be +-0.4 m/s raw; the filter must cut it well down.
  double max_abs = 0;
  for (int k = 0; k < 200; ++k) {
    const double n = (k % 2 == 0) ? 0.002 : -0.002;
    mon.update(sample(10000 + k * 10000, n, 0, 1));
    if (k > 20) max_abs = std::fmax(max_abs, std::fabs(mon.state().velocity_mps[0]));
  }
  CHECK(max_abs < 0.2);
}

TEST(PoseMonitor, StaleAfterTimeoutEdgeOnceThenRecovers) {
  mon.update(sample(10000, 0, 0, 1));
  CHECK_FALSE(mon.tick(50000));
  CHECK(mon.state().valid);
  CHECK(mon.tick(70001));  // 60 ms > 50 ms timeout
  CHECK(mon.state().stale);
  CHECK_FALSE(mon.state().valid);
  CHECK_FALSE(mon.tick(80000));  // edge only once
  CHECK_EQUAL(1u, mon.counters().stale_events);
  CHECK(mon.update(sample(90000, 0.01, 0, 1)) == PoseVerdict::kAccepted);
  CHECK(mon.state().valid);
  CHECK_FALSE(mon.state().stale);
}

TEST(PoseMonitor, PositionJumpRejectedAndStateKept) {
  mon.update(sample(10000, 0, 0, 1));
  mon.update(sample(20000, 0.01, 0, 1));
  CHECK(mon.update(sample(30000, 1.0, 0, 1)) == PoseVerdict::kRejectedJump);
  DOUBLES_EQUAL(0.01, mon.state().position_m[0], 1e-12);
  CHECK(mon.state().last_jump);
  CHECK_EQUAL(1u, mon.counters().rejected_jump);
  CHECK(mon.update(sample(40000, 0.02, 0, 1)) == PoseVerdict::kAccepted);
  CHECK_FALSE(mon.state().last_jump);
}

TEST(PoseMonitor, AttitudeJumpRejected) {
  mon.update(sample(10000, 0, 0, 1, 0.0));
  CHECK(mon.update(sample(20000, 0, 0, 1, 1.0)) == PoseVerdict::kRejectedJump);  // 1 rad in 10 ms
}

TEST(PoseMonitor, ConsistentRunOfJumpsIsReacquired) {
  mon.update(sample(10000, 0, 0, 1));
  PoseVerdict v = PoseVerdict::kAccepted;
  for (int k = 1; k <= 5; ++k) v = mon.update(sample(10000 + k * 10000, 2.0 + 0.001 * k, 0, 1));
  CHECK(v == PoseVerdict::kReacquired);
  DOUBLES_EQUAL(2.005, mon.state().position_m[0], 1e-12);
  CHECK_EQUAL(1u, mon.counters().reacquisitions);
}

TEST(PoseMonitor, ScatteredGlitchesNeverReacquire) {
  mon.update(sample(10000, 0, 0, 1));
  for (int k = 1; k <= 20; ++k) {
    const double x = (k % 2 == 0) ? 3.0 : -3.0;  // inconsistent with each other
    CHECK(mon.update(sample(10000 + k * 10000, x, 0, 1)) == PoseVerdict::kRejectedJump);
  }
  DOUBLES_EQUAL(0.0, mon.state().position_m[0], 1e-12);
}

TEST(PoseMonitor, InvalidSamplesRejectedAndCounted) {
  mon.update(sample(20000, 0, 0, 1));
  PoseSample bad = sample(30000, 0, 0, 1);
  bad.quat_wxyz[0] = 0.5;  // |q| far from 1
  CHECK(mon.update(bad) == PoseVerdict::kRejectedInvalid);
  PoseSample nan = sample(40000, NAN, 0, 1);
  CHECK(mon.update(nan) == PoseVerdict::kRejectedInvalid);
  CHECK(mon.update(sample(10000, 0, 0, 1)) == PoseVerdict::kRejectedInvalid);  // time backwards
  CHECK(mon.update(sample(20000, 0, 0, 1)) == PoseVerdict::kDuplicate);
  CHECK_EQUAL(3u, mon.counters().rejected_invalid);
  CHECK_EQUAL(1u, mon.counters().accepted);
}

TEST(PoseMonitor, EulerMatchesZyxConvention) {
  // roll 0.1, pitch -0.2, yaw 0.3 composed as Rz*Ry*Rx.
  const double r = 0.1, p = -0.2, y = 0.3;
  const double cr = std::cos(r / 2), sr = std::sin(r / 2), cp = std::cos(p / 2), sp = std::sin(p / 2);
  const double cy = std::cos(y / 2), sy = std::sin(y / 2);
  const double q[4] = {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                       cr * cp * sy - sr * sp * cy};
  double e[3];
  pose::quat_to_euler(q, e);
  DOUBLES_EQUAL(r, e[0], 1e-12);
  DOUBLES_EQUAL(p, e[1], 1e-12);
  DOUBLES_EQUAL(y, e[2], 1e-12);
}

// Pose at exposure: interpolation between bracketing POSE.STATE samples, the nearest-sample
// case just past the newest one, and the gaps that must give no pose.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "camera_logic.hpp"
#include "camera_calibration.hpp"

TEST_GROUP(CameraPose){};

TEST(CameraPose, InterpolatesPositionAndSlerpsAttitude) {
  camera::PoseInterpolator pi;
  const double q0[4] = {1, 0, 0, 0};
  const double q1[4] = {std::cos(0.25), 0, 0, std::sin(0.25)};  // 0.5 rad yaw
  const double p0[3] = {0, 0, 1}, p1[3] = {0.1, -0.2, 1.2};
  CHECK(pi.add(1000000, p0, q0));
  CHECK(pi.add(1010000, p1, q1));
  const camera::PoseAt a = pi.at(1002500, 50000);
  CHECK(a.valid);
  DOUBLES_EQUAL(0.025, a.position_m[0], 1e-9);
  DOUBLES_EQUAL(-0.05, a.position_m[1], 1e-9);
  DOUBLES_EQUAL(1.05, a.position_m[2], 1e-9);
  // A quarter of the way: yaw 0.125 rad.
  DOUBLES_EQUAL(std::cos(0.0625), a.quat_wxyz[0], 1e-6);
  DOUBLES_EQUAL(std::sin(0.0625), a.quat_wxyz[3], 1e-6);
}

TEST(CameraPose, GapsAndStaleSamplesGiveNoPose) {
  camera::PoseInterpolator pi;
  const double q[4] = {1, 0, 0, 0}, p[3] = {0, 0, 1};
  CHECK(!pi.at(100, 50000).valid);                 // nothing yet
  CHECK(pi.add(1000000, p, q));
  CHECK(!pi.add(1000000, p, q));                   // duplicate time refused
  const double bad_q[4] = {0, 0, 0, 0};
  CHECK(!pi.add(1001000, p, bad_q));               // not a rotation
  CHECK(pi.add(1200000, p, q));                    // 200 ms gap
  const camera::PoseAt g = pi.at(1100000, 50000);
  CHECK(!g.valid && !g.extrapolated);              // bracket wider than allowed
  const camera::PoseAt n = pi.at(1210000, 50000);
  CHECK(!n.valid && n.extrapolated);               // just past the newest: nearest sample
  CHECK(!pi.at(1300000, 50000).extrapolated);      // too far past
  CHECK(!pi.at(900000, 50000).valid);              // older than every sample
}

TEST(CameraPose, NamedMountsMatchConventions) {
  double r[9];
  const double z[3] = {0, 0, 0};
  CHECK(camera::mount_rotation("down", z, r));
  // Optical axis (camera z) is body -z; image top (camera -y) is body +x.
  DOUBLES_EQUAL(-1.0, r[8], 1e-12);
  DOUBLES_EQUAL(-1.0, r[1 * 3 + 0] * 0 + r[0 * 3 + 1], 1e-12);
  CHECK(camera::mount_rotation("forward", z, r));
  DOUBLES_EQUAL(1.0, r[0 * 3 + 2], 1e-12);  // camera z along body x
  CHECK(!camera::mount_rotation("sideways", z, r));
}

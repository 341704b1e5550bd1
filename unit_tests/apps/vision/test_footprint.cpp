// Landing aim point: the platform top's footprint in its plane (footprint.hpp).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <random>
#include <vector>

#include "footprint.hpp"

using vision::FootprintReference;
using vision::PlatformFootprint;
using vision::platform_footprint;

namespace {
// Points on a rectangle (centre c, sides lx x ly, yaw): a dense cluster in one corner (where
// the texture gave most features) plus a sparse layer to every edge.
std::vector<Eigen::Vector2d> uneven_top(const Eigen::Vector2d& c, double lx, double ly, double yaw, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-0.5, 0.5), Q(0.1, 0.5);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  std::vector<Eigen::Vector2d> pts;
  auto put = [&](double u, double v) { pts.emplace_back(c.x() + cy * u * lx - sy * v * ly, c.y() + sy * u * lx + cy * v * ly); };
  for (int i = 0; i < 80; ++i) put(Q(rng), Q(rng));  // one corner, 80 points
  for (int i = 0; i < 24; ++i) put(U(rng), U(rng));  // everywhere, 24 points
  for (int i = 0; i < 6; ++i) {                      // features on each edge
    const double t = U(rng);
    put(t, -0.49); put(t, 0.49); put(-0.49, t); put(0.49, t);
  }
  return pts;
}
}  // namespace

TEST_GROUP(PlatformFootprint) {};

// landing_b touched down 98 mm off the centre: the aim was the features' centre. The
// footprint's centre must be the platform's although most features sit in one corner.
TEST(PlatformFootprint, CentreIsThePlatformsNotTheFeaturesCentroid) {
  const Eigen::Vector2d c(-0.6, 2.0);
  const std::vector<Eigen::Vector2d> pts = uneven_top(c, 0.216, 0.279, 70.0 * M_PI / 180.0, 3);
  std::vector<double> work(2 * pts.size());
  PlatformFootprint fp;
  CHECK(platform_footprint(pts.data(), static_cast<int>(pts.size()), work.data(), fp));
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const auto& p : pts) centroid += p;
  centroid /= static_cast<double>(pts.size());
  CHECK((centroid - c).norm() > 0.03);  // the old aim point
  CHECK((fp.centre_xy - c).norm() < 0.004);
  // Sides found along the platform's axes (70 deg = 70 mod 90 within the 1 deg search).
  DOUBLES_EQUAL(70.0 * M_PI / 180.0, fp.yaw_rad, 1.5 * M_PI / 180.0);
  DOUBLES_EQUAL(0.216, fp.length_m, 0.01);
  DOUBLES_EQUAL(0.279, fp.width_m, 0.01);
}

// Stray matches far from the top (floor features passing the plane test) are trimmed.
TEST(PlatformFootprint, StrayPointsAreTrimmed) {
  const Eigen::Vector2d c(1.4, -1.3);
  std::vector<Eigen::Vector2d> pts = uneven_top(c, 0.432, 0.279, -35.0 * M_PI / 180.0, 5);
  pts.emplace_back(c.x() + 0.9, c.y());
  pts.emplace_back(c.x() - 0.2, c.y() + 1.1);
  std::vector<double> work(2 * pts.size());
  PlatformFootprint fp;
  CHECK(platform_footprint(pts.data(), static_cast<int>(pts.size()), work.data(), fp));
  CHECK((fp.centre_xy - c).norm() < 0.006);
  CHECK_EQUAL(static_cast<int>(pts.size()) - 2, fp.used);
}

TEST(PlatformFootprint, TooFewPointsOrNoScratchRefused) {
  std::vector<Eigen::Vector2d> pts(vision::kFootprintMinPoints - 1, Eigen::Vector2d(1, 1));
  std::vector<double> work(2 * vision::kFootprintMinPoints);
  PlatformFootprint fp;
  CHECK_FALSE(platform_footprint(pts.data(), static_cast<int>(pts.size()), work.data(), fp));
  pts.emplace_back(2, 2);
  CHECK_FALSE(platform_footprint(pts.data(), static_cast<int>(pts.size()), nullptr, fp));
}

// A footprint over only part of the top (the rest not tracked) is not complete; one
// inflated footprint does not make every later full one look partial.
TEST(PlatformFootprint, ReferenceRejectsPartialFootprints) {
  FootprintReference ref;
  const double full = 0.216 * 0.279;
  CHECK(ref.complete(0.3 * full));  // nothing known yet
  for (int i = 0; i < 20; ++i) ref.add(full * (1.0 + 0.02 * ((i % 5) - 2)));
  CHECK(ref.complete(0.95 * full));
  CHECK_FALSE(ref.complete(0.073 * 0.052));  // seen in landing_c: 0.073 x 0.052 m of 0.216 x 0.279
  CHECK(ref.complete(0.6 * full));             // a big top partly tracked still counts
  ref.add(4.0 * full);                        // stray matches blew one up
  CHECK(ref.complete(0.95 * full));
  ref.add(-1.0);                              // ignored
  ref.add(std::nan(""));
  CHECK_EQUAL(FootprintReference::kRing, ref.count());
}

TEST(PlatformFootprint, CornersAreTheRotatedRectangles) {
  vision::PlatformFootprint fp;
  fp.centre_xy = Eigen::Vector2d(1.0, -2.0);
  fp.yaw_rad = M_PI / 2;  // first side along +y
  fp.length_m = 0.4;
  fp.width_m = 0.2;
  Eigen::Vector2d c[4];
  vision::footprint_corners(fp, c);
  // -length/2 along +y, -width/2 along -x: (1.1, -2.2); then counter-clockwise.
  DOUBLES_EQUAL(1.1, c[0].x(), 1e-12); DOUBLES_EQUAL(-2.2, c[0].y(), 1e-12);
  DOUBLES_EQUAL(1.1, c[1].x(), 1e-12); DOUBLES_EQUAL(-1.8, c[1].y(), 1e-12);
  DOUBLES_EQUAL(0.9, c[2].x(), 1e-12); DOUBLES_EQUAL(-1.8, c[2].y(), 1e-12);
  DOUBLES_EQUAL(0.9, c[3].x(), 1e-12); DOUBLES_EQUAL(-2.2, c[3].y(), 1e-12);
}

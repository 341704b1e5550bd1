// The platform top's footprint in the world (minimum-area rectangle of its points) and the
// reference area that tells a whole top from a fragment of it.
#pragma once

#include <Eigen/Core>

namespace vision {

// Platform top footprint from its inlier points on the top plane (world x, y).
//
// Why not the centroid or the image box of the features: both follow where the texture
// happened to give features and, in a tilted or off-centre view, the image box of a rotated
// rectangle is set by its corners, where features are rarest. The minimum-area rectangle in
// the plane is set by the top's edges (many points along each), so its centre is the
// platform's centre even when the features are unevenly spread.
struct PlatformFootprint {
  Eigen::Vector2d centre_xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0;       // direction of the rectangle's first side, in [0, pi/2)
  double length_m = 0;      // side along yaw_rad
  double width_m = 0;
  int used = 0;             // points kept after trimming
};
// Points farther from the median point than kFootprintTrim x the 90th percentile of the
// distances are stray matches (floor features passing the plane test): they are dropped.
constexpr double kFootprintTrim = 2.0;
constexpr int kFootprintMinPoints = 6;
constexpr int kFootprintAngleSteps = 90;  // 1 degree: the rectangle's orientation search
// pts: n world points; work: scratch of at least 2 n doubles (taken at start-up by the
// caller). Bounded: O(n log n) trimming + kFootprintAngleSteps x n. False if too few points.
bool platform_footprint(const Eigen::Vector2d* pts, int n, double* work, PlatformFootprint& out);
// The rectangle's corners in world x, y (counter-clockwise from the low-u, low-v corner).
void footprint_corners(const PlatformFootprint& fp, Eigen::Vector2d out[4]);

// Reference size of the platform top: a high percentile of the footprint areas of the last
// kRing solves. A footprint much smaller than it covers only part of the top (features tracked
// over only part of it, or a view that cut it) and its centre is not the platform's centre.
// The percentile, not the maximum, so one footprint inflated by stray matches cannot make
// every later one look partial. Fixed storage; bounded.
class FootprintReference {
 public:
  static constexpr int kRing = 16;          // ~1 s of solves: old views age out
  static constexpr double kPercentile = 0.75;
  // Below this fraction of the reference area the footprint is a fragment. Low on purpose: a
  // large top is often only partly tracked, and a stricter gate rejects most of its solves;
  // 0.2 still rejects fragments of a few percent of the top. Partly tracked tops above it
  // still bias the aim (docs/tuning.md, vision).
  static constexpr double kMinFraction = 0.2;
  void reset() { n_ = 0; head_ = 0; }
  void add(double area_m2);
  double reference_m2() const;  // 0 while empty
  bool complete(double area_m2) const { return n_ == 0 || area_m2 >= kMinFraction * reference_m2(); }
  int count() const { return n_; }

 private:
  double ring_[kRing] = {};
  mutable double scratch_[kRing] = {};
  int n_ = 0, head_ = 0;
};
}  // namespace vision

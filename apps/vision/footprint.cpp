#include "footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vision {
namespace {
// Median of v[0..n) (n > 0) by partial sort in place.
double median_inplace(double* v, int n) {
  std::nth_element(v, v + n / 2, v + n);
  return v[n / 2];
}
}  // namespace

bool platform_footprint(const Eigen::Vector2d* pts, int n, double* work, PlatformFootprint& out) {
  if (pts == nullptr || work == nullptr || n < kFootprintMinPoints) return false;
  // Median point (per axis), then the median distance from it.
  for (int i = 0; i < n; ++i) work[i] = pts[i].x();
  const double mx = median_inplace(work, n);
  for (int i = 0; i < n; ++i) work[i] = pts[i].y();
  const double my = median_inplace(work, n);
  for (int i = 0; i < n; ++i) work[i] = std::hypot(pts[i].x() - mx, pts[i].y() - my);
  // The 90th percentile, not the median distance: features crowd where the texture is
  // busiest and a median-based radius would cut the real, sparser far side of the top.
  const int k90 = static_cast<int>(0.9 * (n - 1));
  std::nth_element(work, work + k90, work + n);
  const double md = work[k90];
  const double keep_r = kFootprintTrim * md;
  // work[n..2n): 1 where the point is kept.
  double* keep = work + n;
  int used = 0;
  for (int i = 0; i < n; ++i) {
    const bool k = md <= 0.0 || std::hypot(pts[i].x() - mx, pts[i].y() - my) <= keep_r;
    keep[i] = k ? 1.0 : 0.0;
    used += k ? 1 : 0;
  }
  if (used < kFootprintMinPoints) return false;
  double best_area = std::numeric_limits<double>::infinity();
  for (int s = 0; s < kFootprintAngleSteps; ++s) {
    const double a = (M_PI / 2.0) * s / kFootprintAngleSteps;
    const double c = std::cos(a), sn = std::sin(a);
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
    for (int i = 0; i < n; ++i) {
      if (keep[i] == 0.0) continue;
      const double u = c * pts[i].x() + sn * pts[i].y(), v = -sn * pts[i].x() + c * pts[i].y();
      u0 = std::min(u0, u); u1 = std::max(u1, u);
      v0 = std::min(v0, v); v1 = std::max(v1, v);
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area < best_area) {
      best_area = area;
      const double uc = 0.5 * (u0 + u1), vc = 0.5 * (v0 + v1);
      out.centre_xy = Eigen::Vector2d(c * uc - sn * vc, sn * uc + c * vc);
      out.yaw_rad = a;
      out.length_m = u1 - u0;
      out.width_m = v1 - v0;
    }
  }
  out.used = used;
  return std::isfinite(best_area);
}

void footprint_corners(const PlatformFootprint& fp, Eigen::Vector2d out[4]) {
  const Eigen::Vector2d a(std::cos(fp.yaw_rad), std::sin(fp.yaw_rad)), b(-a.y(), a.x());
  const double hl = 0.5 * fp.length_m, hw = 0.5 * fp.width_m;
  out[0] = fp.centre_xy - hl * a - hw * b;
  out[1] = fp.centre_xy + hl * a - hw * b;
  out[2] = fp.centre_xy + hl * a + hw * b;
  out[3] = fp.centre_xy - hl * a + hw * b;
}

void FootprintReference::add(double a) {
  if (!std::isfinite(a) || a <= 0.0) return;
  ring_[head_] = a;
  head_ = (head_ + 1) % kRing;
  if (n_ < kRing) ++n_;
}

double FootprintReference::reference_m2() const {
  if (n_ == 0) return 0.0;
  for (int i = 0; i < n_; ++i) scratch_[i] = ring_[i];
  const int k = static_cast<int>(kPercentile * (n_ - 1) + 0.5);
  std::nth_element(scratch_, scratch_ + k, scratch_ + n_);
  return scratch_[k];
}
}  // namespace vision

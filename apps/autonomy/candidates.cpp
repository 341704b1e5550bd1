#include "candidates.hpp"

#include <cmath>

namespace autonomy {

namespace {
double footprint_area(double long_m, double short_m) {
  return (long_m > 0 && short_m > 0) ? long_m * short_m : 0.0;
}
}  // namespace

int TargetCandidates::add(const VisionWaypoint& w, double min_join_m) {
  const double* p = w.position_m;
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) return -1;
  const double w_long_m = std::isfinite(w.footprint_long_m) && w.footprint_long_m > 0 ? w.footprint_long_m : 0.0;
  const double w_short_m = std::isfinite(w.footprint_short_m) && w.footprint_short_m > 0 ? w.footprint_short_m : 0.0;
  int best = -1;
  double best_d = 0;
  for (std::uint32_t i = 0; i < n_; ++i) {  // bounded: kCap
    const Candidate& c = c_[i];
    const double d = std::hypot(p[0] - c.pos_m[0], p[1] - c.pos_m[1]);
    const double join_m = std::fmax(min_join_m, 0.5 * std::fmax(c.long_m, w_long_m));
    if (d <= join_m && (best < 0 || d < best_d)) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  if (best < 0) {
    if (n_ >= kCap) {
      ++dropped_;
      return -1;
    }
    best = static_cast<int>(n_++);
    c_[best] = Candidate{};
  }
  Candidate& c = c_[best];
  ++c.views;
  const double area = footprint_area(w_long_m, w_short_m);
  const double best_area = footprint_area(c.long_m, c.short_m);
  if (area > best_area) {
    c.long_m = std::fmax(w_long_m, w_short_m);
    c.short_m = std::fmin(w_long_m, w_short_m);
    if (best_area < kCompleteShare * area) {  // the earlier complete views are partial now
      c.complete = 0;
      for (int k = 0; k < 3; ++k) c.sum_m[k] = 0;
    }
  }
  if (c.complete == 0 || area >= kCompleteShare * footprint_area(c.long_m, c.short_m)) {
    if (area <= 0) c.complete = 0;  // no footprint yet: the newest view stands for the top
    for (int k = 0; k < 3; ++k) c.sum_m[k] = (c.complete == 0 ? 0.0 : c.sum_m[k]) + p[k];
    ++c.complete;
    for (int k = 0; k < 3; ++k) c.pos_m[k] = c.sum_m[k] / c.complete;
  }
  return best;
}

int TargetCandidates::choose(const double center_xy_m[2], double min_short_m) const {
  int best = -1;
  bool best_fits = false;
  double best_d = 0;
  for (std::uint32_t i = 0; i < n_; ++i) {  // bounded: kCap
    const Candidate& c = c_[i];
    if (c.refused) continue;
    const bool fits = c.short_m >= min_short_m;
    const double d = std::hypot(c.pos_m[0] - center_xy_m[0], c.pos_m[1] - center_xy_m[1]);
    const bool better = best < 0 || (fits && !best_fits) || (fits == best_fits && d < best_d);
    if (better) {
      best = static_cast<int>(i);
      best_fits = fits;
      best_d = d;
    }
  }
  return best;
}

int TargetCandidates::nearest(const double xy_m[2], double min_join_m) const {
  int best = -1;
  double best_d = 0;
  for (std::uint32_t i = 0; i < n_; ++i) {  // bounded: kCap
    const Candidate& c = c_[i];
    const double d = std::hypot(c.pos_m[0] - xy_m[0], c.pos_m[1] - xy_m[1]);
    if (c.refused || d > std::fmax(min_join_m, 0.5 * c.long_m)) continue;
    if (best < 0 || d < best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

std::uint32_t TargetCandidates::refused_count() const {
  std::uint32_t k = 0;
  for (std::uint32_t i = 0; i < n_; ++i) k += c_[i].refused ? 1u : 0u;
  return k;
}

}  // namespace autonomy

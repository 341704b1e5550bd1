#include "candidates.hpp"

#include <algorithm>
#include <cmath>

namespace autonomy {

namespace {
double footprint_area(double long_m, double short_m) {
  return (long_m > 0 && short_m > 0) ? long_m * short_m : 0.0;
}
// Median of n values (sorts v in place; n <= TargetCandidates::kViews).
double median_of(double* v, std::uint32_t n) {
  std::sort(v, v + n);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

void TargetCandidates::update(Candidate& c) {
  const std::uint32_t n = c.n_kept;
  // The largest footprint TopSize::kConfirmViews views agree on (the view itself among them).
  int best = -1;
  double best_area = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const View& a = c.views_kept[i];
    const double area = footprint_area(a.long_m, a.short_m);
    if (!(area > best_area)) continue;
    std::uint32_t agree = 0;
    for (std::uint32_t j = 0; j < n; ++j) {
      const View& b = c.views_kept[j];
      agree += TopSize::same_size(a.long_m, a.short_m, b.long_m, b.short_m) ? 1u : 0u;
    }
    if (agree >= TopSize::kConfirmViews) {
      best = static_cast<int>(i);
      best_area = area;
    }
  }
  if (best >= 0) {
    const View& a = c.views_kept[best];
    double sum[3] = {0, 0, 0};
    std::uint32_t k = 0;
    for (std::uint32_t j = 0; j < n; ++j) {
      const View& b = c.views_kept[j];
      if (!TopSize::same_size(a.long_m, a.short_m, b.long_m, b.short_m)) continue;
      for (int d = 0; d < 3; ++d) sum[d] += b.pos_m[d];
      ++k;
    }
    for (int d = 0; d < 3; ++d) c.pos_m[d] = sum[d] / k;
    c.long_m = a.long_m;
    c.short_m = a.short_m;
    return;
  }
  double v[kViews];
  for (int d = 0; d < 3; ++d) {
    for (std::uint32_t j = 0; j < n; ++j) v[j] = c.views_kept[j].pos_m[d];
    c.pos_m[d] = median_of(v, n);
  }
  c.long_m = c.short_m = 0;
}

int TargetCandidates::add(const VisionWaypoint& w, double min_join_m) {
  const double* p = w.position_m;
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) return -1;
  const bool sides = std::isfinite(w.footprint_long_m) && std::isfinite(w.footprint_short_m) &&
                     w.footprint_long_m > 0 && w.footprint_short_m > 0;
  const double w_long_m = sides ? std::fmax(w.footprint_long_m, w.footprint_short_m) : 0.0;
  const double w_short_m = sides ? std::fmin(w.footprint_long_m, w.footprint_short_m) : 0.0;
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
  View& slot = c.views_kept[c.head];
  for (int k = 0; k < 3; ++k) slot.pos_m[k] = p[k];
  slot.long_m = w_long_m;
  slot.short_m = w_short_m;
  c.head = (c.head + 1) % kViews;
  if (c.n_kept < kViews) ++c.n_kept;
  update(c);
  return best;
}

int TargetCandidates::choose(const double center_xy_m[2], double min_short_m) const {
  int best = -1;
  bool best_fits = false;
  double best_d = 0;
  for (std::uint32_t i = 0; i < n_; ++i) {  // bounded: kCap
    const Candidate& c = c_[i];
    if (c.refused) continue;
    // Only a size views agree on demotes a top: one not yet sized may well fit.
    const bool fits = !(c.short_m > 0) || c.short_m >= min_short_m;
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

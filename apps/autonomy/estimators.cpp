#include "estimators.hpp"

#include <algorithm>
#include <cmath>

namespace autonomy {

void ScalarMedian::add(double v) {
  v_[n_ % kCap] = v;
  ++n_;
}

double ScalarMedian::median() const {
  const std::uint32_t m = n();
  if (m == 0) return 0.0;
  for (std::uint32_t i = 0; i < m; ++i) scratch_[i] = v_[i];
  double* mid = scratch_ + m / 2;
  std::nth_element(scratch_, mid, scratch_ + m);
  if (m % 2 == 1) return *mid;
  const double hi = *mid;
  const double lo = *std::max_element(scratch_, mid);
  return 0.5 * (lo + hi);
}

double ScalarMedian::mad() const {
  const std::uint32_t m = n();
  if (m == 0) return 0.0;
  const double med = median();  // fills scratch_ with a permutation of the samples
  for (std::uint32_t i = 0; i < m; ++i) scratch_[i] = std::fabs(v_[i] - med);
  double* mid = scratch_ + m / 2;
  std::nth_element(scratch_, mid, scratch_ + m);
  if (m % 2 == 1) return *mid;
  return 0.5 * (*std::max_element(scratch_, mid) + *mid);
}

void PositionHistory::record(std::uint64_t t_us, const double p_m[3]) {
  if (n_ > 0 && t_us <= newest().t_us) return;  // one per time
  Sample& s = s_[head_];
  s.t_us = t_us;
  for (int i = 0; i < 3; ++i) s.p_m[i] = p_m[i];
  head_ = (head_ + 1) % kCap;
  if (n_ < kCap) ++n_;
}

const double* PositionHistory::newest_m() const { return n_ > 0 ? newest().p_m : nullptr; }

bool PositionHistory::position_at(std::uint64_t t_us, double p[3]) const {
  constexpr std::uint64_t kTickUs = 100000;  // a frame newer than the newest tick by less: the newest
  if (n_ == 0) return false;
  const Sample* before = nullptr;
  for (std::uint32_t k = 0; k < n_; ++k) {  // bounded: the ring, oldest first
    const Sample& s = s_[(head_ + kCap - n_ + k) % kCap];
    if (s.t_us <= t_us) {
      before = &s;
      continue;
    }
    if (before == nullptr) return false;  // older than the history
    const double f = static_cast<double>(t_us - before->t_us) / static_cast<double>(s.t_us - before->t_us);
    for (int i = 0; i < 3; ++i) p[i] = before->p_m[i] + f * (s.p_m[i] - before->p_m[i]);
    return true;
  }
  if (t_us > before->t_us + kTickUs) return false;
  for (int i = 0; i < 3; ++i) p[i] = before->p_m[i];
  return true;
}

bool PositionHistory::velocity_at(std::uint64_t t_us, double v[3]) const {
  // Central difference over +-kHalfUs (two ticks): one tick's difference carries the pose
  // noise twice over 50 ms (0.5 mm -> 14 mm/s), too much for a 0.05 m/s gate.
  constexpr std::uint64_t kHalfUs = 100000;
  const Sample* a = nullptr;  // newest sample at or before t - h
  const Sample* b = nullptr;  // oldest sample at or after t + h, else the newest one
  for (std::uint32_t k = 0; k < n_; ++k) {  // bounded: the ring, oldest first
    const Sample& s = s_[(head_ + kCap - n_ + k) % kCap];
    if (s.t_us + kHalfUs <= t_us) a = &s;
    if (b == nullptr && s.t_us >= t_us + kHalfUs) b = &s;
  }
  if (b == nullptr && n_ > 0) b = &newest();
  // The newest position may predate a fresh frame's exposure by a tick: up to h is accepted.
  if (a == nullptr || b == nullptr || b->t_us + kHalfUs < t_us || b->t_us - a->t_us < kHalfUs) return false;
  const double dt_s = static_cast<double>(b->t_us - a->t_us) * 1e-6;
  for (int i = 0; i < 3; ++i) v[i] = (b->p_m[i] - a->p_m[i]) / dt_s;
  return true;
}

std::uint32_t PositionHistory::window_offset(std::uint64_t now_us, std::uint64_t window_us, const double ref_m[3],
                                             double sum_xy_m[2], std::uint64_t* oldest_us) const {
  double sx = 0, sy = 0;
  std::uint32_t n = 0;
  std::uint64_t oldest = now_us;
  for (std::uint32_t k = 0; k < n_; ++k) {  // bounded: the ring, newest first
    const Sample& s = s_[(head_ + kCap - 1 - k) % kCap];
    if (s.t_us + window_us < now_us) break;  // the rest is older
    sx += s.p_m[0] - ref_m[0];
    sy += s.p_m[1] - ref_m[1];
    oldest = s.t_us;
    ++n;
  }
  sum_xy_m[0] = sx;
  sum_xy_m[1] = sy;
  if (oldest_us) *oldest_us = oldest;
  return n;
}

void FramePeriod::record(std::uint64_t exposure_us) {
  if (have_last_ && exposure_us > last_us_ && exposure_us - last_us_ <= kGapUs) {
    dt_s_[n_ % kCap] = static_cast<double>(exposure_us - last_us_) * 1e-6;
    ++n_;
  }
  if (!have_last_ || exposure_us > last_us_) last_us_ = exposure_us;
  have_last_ = true;
}

double FramePeriod::period_s(double assumed_s) const {
  const std::uint32_t m = intervals();
  if (m == 0) return assumed_s;
  double v[kCap];
  for (std::uint32_t i = 0; i < m; ++i) v[i] = dt_s_[i];
  std::sort(v, v + m);
  return m % 2 == 1 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

bool steady_pair(const PositionHistory& h, const VisionWaypoint& w, double max_dv_mps) {
  double va[3], vb[3];
  if (w.ref_time_us == 0 || w.ref_time_us >= w.time_us || !h.velocity_at(w.ref_time_us, va) ||
      !h.velocity_at(w.time_us, vb))
    return false;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += (vb[i] - va[i]) * (vb[i] - va[i]);
  return std::sqrt(d2) <= max_dv_mps;
}

bool slow_pair(const PositionHistory& h, const VisionWaypoint& w, double max_speed_mps) {
  double va[3], vb[3];
  // An exposure outside the kept history has no known speed: not used.
  if (w.ref_time_us == 0 || !h.velocity_at(w.ref_time_us, va) || !h.velocity_at(w.time_us, vb)) return false;
  return std::hypot(va[0], va[1]) <= max_speed_mps && std::hypot(vb[0], vb[1]) <= max_speed_mps;
}

void PlatformYaw::add(double yaw_rad) {
  c_ += std::cos(4.0 * yaw_rad);
  s_ += std::sin(4.0 * yaw_rad);
  yaw4_[n_ % kCap] = std::remainder(4.0 * yaw_rad, 2.0 * M_PI);
  ++n_;
}

bool PlatformYaw::gear_yaw(double from_yaw_rad, bool robust, double& out_rad) const {
  if (n_ == 0 || (!robust && std::hypot(c_, s_) < 1e-9)) return false;
  const double plat = 0.25 * (robust ? robust_yaw4() : std::atan2(s_, c_));
  // Nearest equivalent heading: the smallest turn, at most pi/4 either way.
  const double q = M_PI / 2;
  double d = std::fmod(plat - from_yaw_rad, q);
  if (d < -q / 2) d += q;
  if (d >= q / 2) d -= q;
  out_rad = from_yaw_rad + d;
  return true;
}

double PlatformYaw::robust_yaw4() const {
  const std::uint32_t n = n_ < kCap ? n_ : kCap;
  // n <= kCap, once per approach.
  std::uint32_t best = 0;
  double best_cost = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    double cost = 0;
    for (std::uint32_t j = 0; j < n; ++j) cost += std::fabs(std::remainder(yaw4_[j] - yaw4_[i], 2.0 * M_PI));
    if (i == 0 || cost < best_cost) {
      best = i;
      best_cost = cost;
    }
  }
  const double m = yaw4_[best];
  double c = 0, s = 0;
  for (std::uint32_t j = 0; j < n; ++j) {
    const double d = std::remainder(yaw4_[j] - m, 2.0 * M_PI);
    if (std::fabs(d) <= kInlier4Rad) {
      c += std::cos(d);
      s += std::sin(d);
    }
  }
  return m + std::atan2(s, c);  // the medoid itself is an inlier: c >= 1
}

void OpeningEdges::reset() {
  lo_.reset();
  hi_.reset();
  bottom_.reset();
  top_.reset();
  depth_.reset();
}

void OpeningEdges::add(const VisionWaypoint& w, double heading_rad) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  const double along_m = -s * w.position_m[0] + c * w.position_m[1];  // wall tangent: heading + 90 deg
  lo_.add(along_m - 0.5 * w.width_m);
  hi_.add(along_m + 0.5 * w.width_m);
  bottom_.add(w.position_m[2] - 0.5 * w.height_m);
  top_.add(w.position_m[2] + 0.5 * w.height_m);
  depth_.add(c * w.position_m[0] + s * w.position_m[1]);
}

bool OpeningEdges::centre(double heading_rad, double out_m[3]) const {
  if (lo_.n() == 0) return false;
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  const double along_m = 0.5 * (lo_.median() + hi_.median()), depth_m = depth_.median();
  out_m[0] = c * depth_m - s * along_m;
  out_m[1] = s * depth_m + c * along_m;
  out_m[2] = 0.5 * (bottom_.median() + top_.median());
  return true;
}

void TopSize::add(double long_m, double short_m, std::uint64_t time_us) {
  if (!std::isfinite(long_m) || !std::isfinite(short_m) || !(long_m > 0) || !(short_m > 0)) return;
  long_[head_] = std::fmax(long_m, short_m);
  short_[head_] = std::fmin(long_m, short_m);
  time_us_[head_] = time_us;
  head_ = (head_ + 1) % kCap;
  if (n_ < kCap) ++n_;
  update_size();
}

void TopSize::update_size() {
  // Of the footprints with enough agreeing views spread over time, the largest area.
  known_ = false;
  double best_area = 0;
  for (std::uint32_t i = 0; i < n_; ++i) {
    const double area = long_[i] * short_[i];
    if (known_ && area <= best_area) continue;
    std::uint32_t agree = 0;
    std::uint64_t t0 = time_us_[i], t1 = time_us_[i];
    for (std::uint32_t j = 0; j < n_; ++j) {
      if (!same_size(long_[i], short_[i], long_[j], short_[j])) continue;
      ++agree;
      t0 = std::min(t0, time_us_[j]);
      t1 = std::max(t1, time_us_[j]);
    }
    if (agree < kConfirmViews || t1 - t0 < kConfirmSpanUs) continue;
    if (!known_ || area > best_area) {
      known_ = true;
      best_area = area;
      size_long_m_ = long_[i];
      size_short_m_ = short_[i];
    }
  }
}

bool TopSize::size(double& long_m, double& short_m) const {
  if (!known_) return false;
  long_m = size_long_m_;
  short_m = size_short_m_;
  return true;
}

double TopSize::fragment_bias_m(double long_m, double short_m) const {
  if (!known_) return 0.0;
  const double a = std::fmax(long_m, short_m), b = std::fmin(long_m, short_m);
  return std::fmax(0.0, 0.5 * std::fmax(size_long_m_ - a, size_short_m_ - b));
}

}  // namespace autonomy

#include "touchdown_detector.hpp"

#include <cmath>

namespace touchdown {

bool TouchdownDetector::config_valid(const DetectorConfig& c) {
  return c.impulse_mps2 > 0 && c.jerk_mps3 > 0 && c.jerk_window >= 1 && c.jerk_window <= kMaxWindow &&
         c.persistence >= 1 && c.persistence <= 20 && c.baseline_tau_s > 0 && c.max_dt_s > 0;
}

void TouchdownDetector::restart_filters() {
  raw_n_ = 0;
  hist_n_ = 0;
  hist_head_ = 0;
  persist_ = 0;
  candidate_ = false;
  baseline_init_ = false;
  armed_samples_ = 0;
}

void TouchdownDetector::arm() {
  if (st_.armed) return;
  st_ = DetectorStatus{};
  st_.armed = true;
  restart_filters();
  last_time_us_ = 0;
}

void TouchdownDetector::disarm() {
  st_.armed = false;
  st_.fired = false;
  restart_filters();
}

double TouchdownDetector::median3(double a, double b, double c) const {
  if (a > b) { const double t = a; a = b; b = t; }
  if (b > c) { b = c; }
  return a > b ? a : b;
}

bool TouchdownDetector::feed(const fsw::dev::ImuSample& s) {
  if (!st_.armed || st_.fired) return false;
  const double fz = static_cast<double>(s.specific_force_mps2[2]);
  if (!std::isfinite(fz)) return false;
  ++st_.samples;
  if (last_time_us_ != 0) {
    if (s.time_us <= last_time_us_) return false;  // duplicate or reordered sample
    const double dt = static_cast<double>(s.time_us - last_time_us_) * 1e-6;
    if (dt > cfg_.max_dt_s) {
      ++st_.gaps;
      restart_filters();
    }
  }
  const double dt_s = last_time_us_ != 0 ? static_cast<double>(s.time_us - last_time_us_) * 1e-6 : 0.0;
  last_time_us_ = s.time_us;

  raw_[0] = raw_[1];
  raw_[1] = raw_[2];
  raw_[2] = fz;
  if (raw_n_ < 3) ++raw_n_;
  if (raw_n_ < 3) return false;
  const double f = median3(raw_[0], raw_[1], raw_[2]);
  st_.filtered_fz_mps2 = f;

  // Ring of filtered values for the jerk window.
  hist_head_ = (hist_head_ + 1) % (kMaxWindow + 1);
  hist_[hist_head_] = f;
  if (hist_n_ < kMaxWindow + 1) ++hist_n_;

  if (!baseline_init_) {
    st_.baseline_fz_mps2 = f;
    baseline_init_ = true;
  }
  const double rise = f - st_.baseline_fz_mps2;
  if (rise > st_.peak_rise_mps2) st_.peak_rise_mps2 = rise;
  ++armed_samples_;

  double jerk = 0.0;
  if (hist_n_ > cfg_.jerk_window && dt_s > 0) {
    const std::uint32_t back = (hist_head_ + kMaxWindow + 1 - cfg_.jerk_window) % (kMaxWindow + 1);
    jerk = (f - hist_[back]) / (cfg_.jerk_window * dt_s);
  }
  const bool settled = armed_samples_ >= cfg_.min_armed_samples;
  if (!candidate_ && settled && jerk >= cfg_.jerk_mps3 && rise >= cfg_.impulse_mps2) {
    candidate_ = true;
    persist_ = 0;
    ++st_.candidates;
  }
  if (candidate_) {
    if (rise >= cfg_.impulse_mps2) {
      ++persist_;
      if (persist_ >= cfg_.persistence) {
        st_.fired = true;
        st_.fire_time_us = s.time_us;
        return true;
      }
    } else {
      candidate_ = false;  // the rise did not hold: a transient, not a contact
      persist_ = 0;
    }
    return false;  // baseline frozen while a candidate is open
  }
  const double alpha = dt_s > 0 ? dt_s / (cfg_.baseline_tau_s + dt_s) : 1.0;
  st_.baseline_fz_mps2 += alpha * (f - st_.baseline_fz_mps2);
  return false;
}

}  // namespace touchdown

#include "pose_monitor.hpp"

#include <cmath>

namespace pose {

const char* to_string(PoseVerdict v) {
  switch (v) {
    case PoseVerdict::kAccepted: return "accepted";
    case PoseVerdict::kFirst: return "first";
    case PoseVerdict::kRejectedJump: return "rejected_jump";
    case PoseVerdict::kRejectedInvalid: return "rejected_invalid";
    case PoseVerdict::kReacquired: return "reacquired";
    case PoseVerdict::kDuplicate: return "duplicate";
  }
  return "?";
}

void quat_to_euler(const double q[4], double e[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  e[0] = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  double sp = 2.0 * (w * y - z * x);
  sp = sp > 1.0 ? 1.0 : (sp < -1.0 ? -1.0 : sp);
  e[1] = std::asin(sp);
  e[2] = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

double quat_angle_between(const double a[4], const double b[4]) {
  double d = std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  d = d > 1.0 ? 1.0 : d;
  return 2.0 * std::acos(d);
}

void PoseMonitor::reset() {
  state_ = VehicleState{};
  seeded_ = false;
  last_accept_us_ = 0;
  jump_run_ = 0;
}

bool PoseMonitor::sample_valid(const fsw::dev::PoseSample& s) const {
  double n2 = 0;
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(s.quat_wxyz[i])) return false;
    n2 += s.quat_wxyz[i] * s.quat_wxyz[i];
  }
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(s.position_m[i])) return false;
  }
  const double n = std::sqrt(n2);
  return std::fabs(n - 1.0) <= cfg_.quat_norm_tol;
}

bool PoseMonitor::is_jump(const double from_pos_m[3], std::uint64_t from_time_us,
                          const double from_quat[4], const fsw::dev::PoseSample& to) const {
  const double dt_s = static_cast<double>(to.time_us - from_time_us) * 1e-6;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = to.position_m[i] - from_pos_m[i];
    d2 += d * d;
  }
  const double max_step_m = cfg_.max_speed_mps * dt_s + cfg_.jump_margin_m;
  if (std::sqrt(d2) > max_step_m) return true;
  const double max_rot_rad = cfg_.max_rate_radps * dt_s + cfg_.jump_margin_rad;
  return quat_angle_between(from_quat, to.quat_wxyz) > max_rot_rad;
}

void PoseMonitor::seed(const fsw::dev::PoseSample& s) {
  state_ = VehicleState{};
  seeded_ = true;
  accept(s);
  for (double& v : state_.velocity_mps) v = 0.0;
  state_.velocity_valid = false;
}

void PoseMonitor::accept(const fsw::dev::PoseSample& s) {
  if (seeded_ && state_.time_us != 0 && s.time_us > state_.time_us) {
    const double dt_s = static_cast<double>(s.time_us - state_.time_us) * 1e-6;
    const double alpha = dt_s / (cfg_.velocity_tau_s + dt_s);
    for (int i = 0; i < 3; ++i) {
      const double raw = (s.position_m[i] - state_.position_m[i]) / dt_s;
      state_.velocity_mps[i] = state_.velocity_valid ? state_.velocity_mps[i] + alpha * (raw - state_.velocity_mps[i]) : raw;
    }
    state_.velocity_valid = true;
  }
  // Normalise so downstream maths can trust |q| = 1 (the gate allowed a small error).
  double n2 = 0;
  for (int i = 0; i < 4; ++i) n2 += s.quat_wxyz[i] * s.quat_wxyz[i];
  const double inv = 1.0 / std::sqrt(n2);
  for (int i = 0; i < 4; ++i) state_.quat_wxyz[i] = s.quat_wxyz[i] * inv;
  for (int i = 0; i < 3; ++i) state_.position_m[i] = s.position_m[i];
  quat_to_euler(state_.quat_wxyz, state_.euler_rad);
  state_.time_us = s.time_us;
  state_.frame_number = s.frame_number;
  state_.valid = true;
  state_.stale = false;
  state_.last_jump = false;
  last_accept_us_ = s.time_us;
  jump_run_ = 0;
  ++counters_.accepted;
}

PoseVerdict PoseMonitor::update(const fsw::dev::PoseSample& s) {
  if (!sample_valid(s)) {
    ++counters_.rejected_invalid;
    return PoseVerdict::kRejectedInvalid;
  }
  if (!seeded_) {
    seed(s);
    return PoseVerdict::kFirst;
  }
  if (s.time_us == state_.time_us) return PoseVerdict::kDuplicate;
  if (s.time_us < state_.time_us) {
    ++counters_.rejected_invalid;  // time going backwards: reordered or corrupt
    return PoseVerdict::kRejectedInvalid;
  }
  if (!is_jump(state_.position_m, state_.time_us, state_.quat_wxyz, s)) {
    accept(s);
    return PoseVerdict::kAccepted;
  }
  // Rejected. A run of samples consistent with each other (but not with the old state) means
  // the source re-locked somewhere else; after reacquire_count of them, trust the source.
  const bool consistent = jump_run_ > 0 && s.time_us > jump_prev_.time_us &&
                          !is_jump(jump_prev_.position_m, jump_prev_.time_us, jump_prev_.quat_wxyz, s);
  jump_run_ = consistent ? jump_run_ + 1 : 1;
  jump_prev_ = s;
  ++counters_.rejected_jump;
  state_.last_jump = true;
  if (cfg_.reacquire_count > 0 && jump_run_ >= cfg_.reacquire_count) {
    ++counters_.reacquisitions;
    seed(s);
    return PoseVerdict::kReacquired;
  }
  return PoseVerdict::kRejectedJump;
}

bool PoseMonitor::tick(std::uint64_t now_us) {
  if (!seeded_) return false;
  const bool stale_now = now_us > last_accept_us_ && (now_us - last_accept_us_) > cfg_.stale_timeout_us;
  if (stale_now && !state_.stale) {
    state_.stale = true;
    state_.valid = false;
    ++counters_.stale_events;
    return true;
  }
  return false;
}

}  // namespace pose

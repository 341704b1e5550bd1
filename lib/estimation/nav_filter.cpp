#include "nav_filter.hpp"

#include <cmath>

namespace estimation {
namespace {

constexpr double kGravity_mps2 = 9.80665;
constexpr double kMinVariance = 1e-14;  // a diagonal term below this is forced back up
// Height sigma assumed for the start position until the first range sample measures it.
constexpr double kUnmeasuredHeightSigma_m = 1.0;

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Eigen::Quaterniond exp_rotation(const Eigen::Vector3d& rv) {
  const double a = rv.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * rv.x(), 0.5 * rv.y(), 0.5 * rv.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, rv / a));
}

bool all_finite(const float* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kUsed: return "used";
    case Verdict::kNotFinite: return "not finite";
    case Verdict::kOutOfOrder: return "out of order";
    case Verdict::kStale: return "stale";
    case Verdict::kFuture: return "ahead of the filter";
    case Verdict::kGap: return "IMU gap";
    case Verdict::kGated: return "outside the gate";
    case Verdict::kSurfaceChange: return "surface change";
    case Verdict::kNotReady: return "filter not ready";
    case Verdict::kUnusable: return "unusable";
  }
  return "?";
}

NavFilter::NavFilter(const EstimatorConfig& cfg) : cfg_(cfg) {
  const double origin[3] = {0, 0, 0};
  reset(origin, 0.0, 0.0);
}

void NavFilter::reset(const double start_position_m[3], double start_yaw_rad, double surface_height_m) {
  levelled_ = false;
  height_measured_ = false;
  level_count_ = 0;
  level_sum_f_.setZero();
  level_sum_w_.setZero();
  start_yaw_rad_ = start_yaw_rad;
  time_us_ = 0;
  p_ = Eigen::Vector3d(start_position_m[0], start_position_m[1], start_position_m[2]);
  v_.setZero();
  q_ = Eigen::Quaterniond(Eigen::AngleAxisd(start_yaw_rad, Eigen::Vector3d::UnitZ()));
  ba_.setZero();
  bg_.setZero();
  bb_ = 0.0;
  baro_bias_set_ = false;
  surface_m_ = surface_height_m;
  P_.setZero();
  surface_run_ = 0;
  surface_step_m_ = surface_step_sum_m_ = 0.0;
  for (double& h : surfaces_m_) h = surface_height_m;
  surface_count_ = 1;
  next_surface_slot_ = 1;
  last_imu_us_ = last_range_us_ = last_baro_us_ = last_velocity_us_ = 0;
  last_range_used_us_ = last_baro_used_us_ = last_velocity_used_us_ = 0;
  innov_ = Innovations{};
}

Verdict NavFilter::count(SensorCounters& c, Verdict v) {
  if (v == Verdict::kUsed) {
    ++c.used;
    return v;
  }
  ++c.rejected;
  if (v == Verdict::kGated) ++c.gated;
  if (v == Verdict::kNotFinite || v == Verdict::kOutOfOrder || v == Verdict::kStale || v == Verdict::kFuture) {
    ++c.invalid;
  }
  return v;
}

double NavFilter::sigma(int i) const {
  if (i < 0 || i >= kStates) return 0.0;
  return std::sqrt(P_(i, i));
}

double NavFilter::horizontal_sigma_m() const { return std::sqrt(std::fmax(P_(kP, kP), P_(kP + 1, kP + 1))); }

bool NavFilter::vertical_valid() const {
  return levelled_ && height_measured_ && sigma(kP + 2) <= cfg_.max_vertical_sigma_m;
}

bool NavFilter::horizontal_valid() const { return vertical_valid() && horizontal_sigma_m() <= cfg_.max_horizontal_sigma_m; }

// ---- IMU -------------------------------------------------------------------------------

Verdict NavFilter::level(const fsw::dev::ImuSample& s) {
  level_sum_f_ += Eigen::Vector3d(s.specific_force_mps2[0], s.specific_force_mps2[1], s.specific_force_mps2[2]);
  level_sum_w_ += Eigen::Vector3d(s.angular_rate_radps[0], s.angular_rate_radps[1], s.angular_rate_radps[2]);
  ++level_count_;
  time_us_ = s.time_us;
  if (level_count_ < cfg_.level_samples) return Verdict::kUsed;
  // At rest the accelerometer reads gravity: its direction gives roll and pitch, the gyro's
  // mean is its bias, and the excess of the specific force over g is the bias along it.
  const Eigen::Vector3d f = level_sum_f_ / static_cast<double>(level_count_);
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::sqrt(f.y() * f.y() + f.z() * f.z()));
  q_ = Eigen::AngleAxisd(start_yaw_rad_, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  bg_ = level_sum_w_ / static_cast<double>(level_count_);
  ba_ = f.normalized() * (f.norm() - kGravity_mps2);
  P_.setZero();
  const double sp = cfg_.initial_position_sigma_m, st = cfg_.initial_tilt_sigma_rad;
  P_(kP, kP) = P_(kP + 1, kP + 1) = sp * sp;
  P_(kP + 2, kP + 2) = kUnmeasuredHeightSigma_m * kUnmeasuredHeightSigma_m;
  for (int i = 0; i < 3; ++i) {
    P_(kV + i, kV + i) = 1e-4;  // at rest: 1 cm/s
    P_(kBa + i, kBa + i) = cfg_.initial_accel_bias_sigma_mps2 * cfg_.initial_accel_bias_sigma_mps2;
    P_(kBg + i, kBg + i) = cfg_.initial_gyro_bias_sigma_radps * cfg_.initial_gyro_bias_sigma_radps;
  }
  P_(kTh, kTh) = P_(kTh + 1, kTh + 1) = st * st;
  P_(kTh + 2, kTh + 2) = cfg_.initial_yaw_sigma_rad * cfg_.initial_yaw_sigma_rad;
  P_(kBb, kBb) = 1.0;
  levelled_ = true;
  return Verdict::kUsed;
}

Verdict NavFilter::propagate(const fsw::dev::ImuSample& s) {
  if (!all_finite(s.specific_force_mps2, 3) || !all_finite(s.angular_rate_radps, 3)) {
    return count(counters_.imu, Verdict::kNotFinite);
  }
  if (!s.has_gyro) return count(counters_.imu, Verdict::kUnusable);
  if (last_imu_us_ != 0 && s.time_us <= last_imu_us_) return count(counters_.imu, Verdict::kOutOfOrder);
  last_imu_us_ = s.time_us;
  if (!levelled_) return count(counters_.imu, level(s));
  const std::uint64_t gap_us = s.time_us - time_us_;
  const double dt = static_cast<double>(gap_us) * 1e-6;
  time_us_ = s.time_us;
  if (gap_us > cfg_.max_imu_gap_us) {
    // Not integrated (the motion in the gap is unknown): hold the state, let the velocity
    // and attitude uncertainty grow as if the gap had been flown on noise alone.
    ++counters_.imu_gaps;
    for (int i = 0; i < 3; ++i) {
      P_(kV + i, kV + i) += cfg_.accel_noise_mps2_per_rthz * cfg_.accel_noise_mps2_per_rthz * dt;
      P_(kTh + i, kTh + i) += cfg_.gyro_noise_radps_per_rthz * cfg_.gyro_noise_radps_per_rthz * dt;
    }
    return count(counters_.imu, Verdict::kGap);
  }
  const Eigen::Vector3d a_b =
      Eigen::Vector3d(s.specific_force_mps2[0], s.specific_force_mps2[1], s.specific_force_mps2[2]) - ba_;
  const Eigen::Vector3d w_b =
      Eigen::Vector3d(s.angular_rate_radps[0], s.angular_rate_radps[1], s.angular_rate_radps[2]) - bg_;
  const Eigen::Matrix3d R = q_.toRotationMatrix();
  const Eigen::Vector3d a_w = R * a_b - Eigen::Vector3d(0, 0, kGravity_mps2);
  p_ += v_ * dt + 0.5 * a_w * dt * dt;
  v_ += a_w * dt;
  q_ = (q_ * exp_rotation(w_b * dt)).normalized();

  // Error-state transition (first order in dt).
  StateCov F = StateCov::Identity();
  F.block<3, 3>(kP, kV) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(kV, kTh) = -R * skew(a_b) * dt;
  F.block<3, 3>(kV, kBa) = -R * dt;
  F.block<3, 3>(kTh, kTh) = Eigen::Matrix3d::Identity() - skew(w_b) * dt;
  F.block<3, 3>(kTh, kBg) = -Eigen::Matrix3d::Identity() * dt;
  P_ = F * P_ * F.transpose();
  const double qa = cfg_.accel_noise_mps2_per_rthz * cfg_.accel_noise_mps2_per_rthz * dt;
  const double qg = cfg_.gyro_noise_radps_per_rthz * cfg_.gyro_noise_radps_per_rthz * dt;
  const double qba = cfg_.accel_bias_walk_mps3_per_rthz * cfg_.accel_bias_walk_mps3_per_rthz * dt;
  const double qbg = cfg_.gyro_bias_walk_radps2_per_rthz * cfg_.gyro_bias_walk_radps2_per_rthz * dt;
  for (int i = 0; i < 3; ++i) {
    P_(kV + i, kV + i) += qa;
    P_(kTh + i, kTh + i) += qg;
    P_(kBa + i, kBa + i) += qba;
    P_(kBg + i, kBg + i) += qbg;
  }
  P_(kBb, kBb) += cfg_.baro_bias_walk_m_per_rts * cfg_.baro_bias_walk_m_per_rts * dt;
  condition_covariance();
  return count(counters_.imu, Verdict::kUsed);
}

// ---- measurements ----------------------------------------------------------------------

Verdict NavFilter::check_time(std::uint64_t t_us, std::uint64_t& last_seen_us) const {
  if (!levelled_) return Verdict::kNotReady;
  if (last_seen_us != 0 && t_us <= last_seen_us) return Verdict::kOutOfOrder;
  if (t_us > time_us_) return Verdict::kFuture;
  if (time_us_ - t_us > cfg_.max_measurement_lag_us) return Verdict::kStale;
  last_seen_us = t_us;
  return Verdict::kUsed;
}

bool NavFilter::scalar_update(const Eigen::Matrix<double, 1, kStates>& H, double innovation, double variance,
                              double gate_sigma, double& predicted_sigma) {
  const Eigen::Matrix<double, kStates, 1> PHt = P_ * H.transpose();
  const double S = (H * PHt)(0, 0) + variance;
  if (!(S > 0.0) || !std::isfinite(S)) return false;
  predicted_sigma = std::sqrt(S);
  if (innovation * innovation > gate_sigma * gate_sigma * S) return false;
  const Eigen::Matrix<double, kStates, 1> K = PHt / S;
  P_ -= K * PHt.transpose();
  condition_covariance();
  inject(K * innovation);
  return true;
}

Verdict NavFilter::update_range(const fsw::dev::RangeSample& s) {
  if (s.in_range && !std::isfinite(s.range_m)) return count(counters_.range, Verdict::kNotFinite);
  const Verdict t = check_time(s.time_us, last_range_us_);
  if (t != Verdict::kUsed) return count(counters_.range, t);
  if (!s.in_range) {
    ++counters_.range_out_of_window;  // nothing below within the window: not an error
    return Verdict::kUnusable;
  }
  // The beam runs along -z body: a level surface dz below the sensor is dz / R22 away.
  const double r22 = q_.toRotationMatrix()(2, 2);
  if (r22 < std::cos(cfg_.range_max_tilt_rad)) return count(counters_.range, Verdict::kUnusable);
  const double height_m = static_cast<double>(s.range_m) * r22;
  const double r = cfg_.range_noise_m * cfg_.range_noise_m;
  if (!height_measured_) {
    // The first sample measures the height above the start surface outright.
    p_.z() = surface_m_ + height_m;
    P_.row(kP + 2).setZero();
    P_.col(kP + 2).setZero();
    P_(kP + 2, kP + 2) = r;
    height_measured_ = true;
    last_range_used_us_ = s.time_us;
    return count(counters_.range, Verdict::kUsed);
  }
  const double innovation = height_m - (p_.z() - surface_m_);
  Eigen::Matrix<double, 1, kStates> H = Eigen::Matrix<double, 1, kStates>::Zero();
  H(0, kP + 2) = 1.0;
  innov_.range_m = innovation;
  if (scalar_update(H, innovation, r, cfg_.range_gate_sigma, innov_.range_sigma_m)) {
    surface_run_ = 0;
    last_range_used_us_ = s.time_us;
    return count(counters_.range, Verdict::kUsed);
  }
  // Outside the gate: the vehicle cannot jump, the surface below can (a box edge). A run of
  // samples that agree on one step moves the surface, not the height estimate.
  if (surface_run_ > 0 && std::fabs(innovation - surface_step_m_) <= cfg_.surface_agree_m) {
    ++surface_run_;
    surface_step_sum_m_ += innovation;
  } else {
    surface_run_ = 1;
    surface_step_sum_m_ = innovation;
  }
  surface_step_m_ = innovation;
  if (surface_run_ >= cfg_.surface_confirm_samples) {
    change_surface(surface_step_sum_m_ / static_cast<double>(surface_run_));
    surface_run_ = 0;
    last_range_used_us_ = s.time_us;
    return Verdict::kSurfaceChange;
  }
  return count(counters_.range, Verdict::kGated);
}

void NavFilter::change_surface(double mean_step_m) {
  // The step h_measured - (z - s) = nu means the new surface is at s - nu (the height
  // estimate is kept). A surface seen before, within surface_agree_m, is taken as it was:
  // coming back to the start surface re-ties the height to it.
  const double new_m = surface_m_ - mean_step_m;
  ++counters_.surface_changes;
  int nearest = -1;
  double nearest_d = cfg_.surface_agree_m;
  for (int k = 0; k < surface_count_; ++k) {
    const double d = std::fabs(surfaces_m_[k] - new_m);
    if (d <= nearest_d) {
      nearest = k;
      nearest_d = d;
    }
  }
  if (nearest >= 0) {
    surface_m_ = surfaces_m_[nearest];
    return;
  }
  surface_m_ = new_m;
  if (surface_count_ < kMaxSurfaces) {
    surfaces_m_[surface_count_++] = new_m;
    return;
  }
  surfaces_m_[next_surface_slot_] = new_m;
  next_surface_slot_ = next_surface_slot_ + 1 < kMaxSurfaces ? next_surface_slot_ + 1 : 1;
}

Verdict NavFilter::update_baro(const fsw::dev::BaroSample& s) {
  if (!std::isfinite(s.altitude_m)) return count(counters_.baro, Verdict::kNotFinite);
  if (levelled_ && !height_measured_) return count(counters_.baro, Verdict::kNotReady);
  const Verdict t = check_time(s.time_us, last_baro_us_);
  if (t != Verdict::kUsed) return count(counters_.baro, t);
  const double r = cfg_.baro_noise_m * cfg_.baro_noise_m;
  if (!baro_bias_set_) {
    // The barometer's offset is unknown: the first sample after the height is measured sets it.
    bb_ = static_cast<double>(s.altitude_m) - p_.z();
    P_.row(kBb).setZero();
    P_.col(kBb).setZero();
    P_(kBb, kBb) = r + P_(kP + 2, kP + 2);
    baro_bias_set_ = true;
    last_baro_used_us_ = s.time_us;
    return count(counters_.baro, Verdict::kUsed);
  }
  const double innovation = static_cast<double>(s.altitude_m) - (p_.z() + bb_);
  Eigen::Matrix<double, 1, kStates> H = Eigen::Matrix<double, 1, kStates>::Zero();
  H(0, kP + 2) = 1.0;
  H(0, kBb) = 1.0;
  innov_.baro_m = innovation;
  if (!scalar_update(H, innovation, r, cfg_.baro_gate_sigma, innov_.baro_sigma_m)) {
    return count(counters_.baro, Verdict::kGated);
  }
  last_baro_used_us_ = s.time_us;
  return count(counters_.baro, Verdict::kUsed);
}

Verdict NavFilter::update_body_velocity(const BodyVelocitySample& s) {
  for (double v : s.velocity_b_mps) {
    if (!std::isfinite(v)) return count(counters_.velocity, Verdict::kNotFinite);
  }
  for (double c : s.covariance_m2ps2) {
    if (!std::isfinite(c)) return count(counters_.velocity, Verdict::kNotFinite);
  }
  const Verdict t = check_time(s.time_us, last_velocity_us_);
  if (t != Verdict::kUsed) return count(counters_.velocity, t);
  Eigen::Matrix3d Rm;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Rm(i, j) = s.covariance_m2ps2[3 * i + j];
  }
  if ((Rm - Rm.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + Rm.cwiseAbs().maxCoeff())) {
    return count(counters_.velocity, Verdict::kUnusable);
  }
  Eigen::LLT<Eigen::Matrix3d> rm_llt(Rm);
  if (rm_llt.info() != Eigen::Success) return count(counters_.velocity, Verdict::kUnusable);

  // h(x) = R^T v; with q = q_nominal Exp(dtheta): dh = R^T dv + [R^T v]x dtheta.
  const Eigen::Matrix3d R = q_.toRotationMatrix();
  const Eigen::Vector3d v_b = R.transpose() * v_;
  Eigen::Matrix<double, 3, kStates> H = Eigen::Matrix<double, 3, kStates>::Zero();
  H.block<3, 3>(0, kV) = R.transpose();
  H.block<3, 3>(0, kTh) = skew(v_b);
  const Eigen::Vector3d innovation = Eigen::Vector3d(s.velocity_b_mps[0], s.velocity_b_mps[1], s.velocity_b_mps[2]) - v_b;
  const Eigen::Matrix<double, kStates, 3> PHt = P_ * H.transpose();
  const Eigen::Matrix3d S = H * PHt + Rm;
  Eigen::LLT<Eigen::Matrix3d> s_llt(S);
  if (s_llt.info() != Eigen::Success) return count(counters_.velocity, Verdict::kUnusable);
  const double nis = innovation.dot(s_llt.solve(innovation));
  for (int i = 0; i < 3; ++i) innov_.velocity_b_mps[i] = innovation[i];
  innov_.velocity_nis = nis;
  if (!(nis <= cfg_.velocity_gate_sigma * cfg_.velocity_gate_sigma)) return count(counters_.velocity, Verdict::kGated);
  // K = P H^T S^-1, computed as (S^-1 (P H^T)^T)^T since S is symmetric.
  const Eigen::Matrix<double, kStates, 3> K = s_llt.solve(PHt.transpose()).transpose();
  P_ -= K * PHt.transpose();
  condition_covariance();
  inject(K * innovation);
  last_velocity_used_us_ = s.time_us;
  return count(counters_.velocity, Verdict::kUsed);
}

void NavFilter::inject(const Eigen::Matrix<double, kStates, 1>& dx) {
  p_ += dx.segment<3>(kP);
  v_ += dx.segment<3>(kV);
  q_ = (q_ * exp_rotation(dx.segment<3>(kTh))).normalized();
  ba_ += dx.segment<3>(kBa);
  bg_ += dx.segment<3>(kBg);
  bb_ += dx(kBb);
}

void NavFilter::condition_covariance() {
  // Rounding makes P drift from symmetric; a non-positive variance would make every later
  // gain wrong. Both are repaired here and the repair is counted.
  P_ = 0.5 * (P_ + P_.transpose());
  for (int i = 0; i < kStates; ++i) {
    if (!(P_(i, i) >= kMinVariance)) {
      P_.row(i).setZero();
      P_.col(i).setZero();
      P_(i, i) = kMinVariance;
      ++counters_.covariance_repairs;
    }
  }
}

}  // namespace estimation

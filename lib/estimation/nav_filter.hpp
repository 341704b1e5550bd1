// NavFilter: the onboard state estimator, an error-state extended Kalman filter.
//
// Pure logic: no bus, no OS, no clock of its own (time comes from the samples). All memory is
// in the object (fixed-size matrices); nothing is allocated per sample and every loop has a
// fixed bound. The model, the states and the update equations are in docs/estimation.md.
//
// Nominal state: position p and velocity v in the world frame (z up, metres), attitude q
// (body-to-world, FLU body), accelerometer bias b_a and gyro bias b_g (body), barometer bias
// b_baro (baro altitude minus world height). Error state (16): dp, dv, dtheta (body-frame
// small rotation, q = q_nominal * Exp(dtheta)), db_a, db_g, db_baro.
//
// Use: feed every IMU sample in time order (propagate), and each range, barometer or
// body-velocity sample once the filter's time has reached the sample's time (the caller
// merges the streams by time). Before the first propagation the filter levels itself from
// level_samples IMU samples taken at rest.
#pragma once

#include <cstdint>

#include <Eigen/Dense>

#include "estimator_params.hpp"
#include "fsw/devices.hpp"

namespace estimation {

constexpr int kStates = 16;
// Surfaces the range beam has seen (the start surface first), remembered so that a return to
// one re-ties the height to it instead of re-anchoring afresh.
constexpr int kMaxSurfaces = 4;
constexpr int kP = 0, kV = 3, kTh = 6, kBa = 9, kBg = 12, kBb = 15;  // error-state offsets

using StateCov = Eigen::Matrix<double, kStates, kStates>;

// Why a sample was not used (the counters say how often).
enum class Verdict : std::uint8_t {
  kUsed = 0,
  kNotFinite,      // NaN or infinity in the sample
  kOutOfOrder,     // time not after the previous sample of its kind
  kStale,          // older than the filter's time by more than max_measurement_lag_us
  kFuture,         // newer than the filter's time (the caller must propagate first)
  kGap,            // IMU gap longer than max_imu_gap_us: not integrated
  kGated,          // innovation outside the gate
  kSurfaceChange,  // the range saw a new surface below: re-anchored, height unchanged
  kNotReady,       // the filter is still levelling
  kUnusable,       // not a measurement (range out of its window, too tilted, no gyro, bad covariance)
};

const char* to_string(Verdict v);

// A body-frame velocity over the floor with its covariance: the seam a visual-odometry source
// feeds (floor motion between frames scaled by the range to the floor).
struct BodyVelocitySample {
  std::uint64_t time_us = 0;
  double velocity_b_mps[3] = {0, 0, 0};
  double covariance_m2ps2[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // row-major 3 x 3, symmetric positive
};

struct SensorCounters {
  std::uint32_t used = 0;
  std::uint32_t rejected = 0;  // any verdict but kUsed (and kSurfaceChange for the range)
  std::uint32_t gated = 0;     // of which: outside the innovation gate
  std::uint32_t invalid = 0;   // of which: not finite, out of order, stale or future
};

struct NavCounters {
  SensorCounters imu, range, baro, velocity;
  std::uint32_t imu_gaps = 0;
  std::uint32_t surface_changes = 0;
  std::uint32_t range_out_of_window = 0;
  std::uint32_t covariance_repairs = 0;  // a diagonal term was forced back positive
};

// Newest innovation of each measurement (value and its predicted sigma) for telemetry.
struct Innovations {
  double range_m = 0, range_sigma_m = 0;
  double baro_m = 0, baro_sigma_m = 0;
  double velocity_b_mps[3] = {0, 0, 0};
  double velocity_nis = 0;  // normalised innovation squared of the newest velocity update
};

class NavFilter {
 public:
  explicit NavFilter(const EstimatorConfig& cfg = EstimatorConfig{});

  // New parameters apply from the next sample; the state and the covariance are kept.
  void configure(const EstimatorConfig& cfg) { cfg_ = cfg; }
  // Back to levelling, at this start position (world, m) and heading (rad); the surface
  // under the start is at surface_height_m (0 for the floor).
  void reset(const double start_position_m[3], double start_yaw_rad, double surface_height_m);

  Verdict propagate(const fsw::dev::ImuSample& s);
  Verdict update_range(const fsw::dev::RangeSample& s);
  Verdict update_baro(const fsw::dev::BaroSample& s);
  Verdict update_body_velocity(const BodyVelocitySample& s);

  bool levelled() const { return levelled_; }
  std::uint64_t time_us() const { return time_us_; }
  const Eigen::Vector3d& position_m() const { return p_; }
  const Eigen::Vector3d& velocity_mps() const { return v_; }
  const Eigen::Quaterniond& attitude() const { return q_; }
  const Eigen::Vector3d& accel_bias_mps2() const { return ba_; }
  const Eigen::Vector3d& gyro_bias_radps() const { return bg_; }
  double baro_bias_m() const { return bb_; }
  double surface_height_m() const { return surface_m_; }
  const StateCov& covariance() const { return P_; }
  double sigma(int index) const;
  double horizontal_sigma_m() const;
  // Levelled, height sigma within max_vertical_sigma_m.
  bool vertical_valid() const;
  // ... and horizontal sigma within max_horizontal_sigma_m (the drift bound).
  bool horizontal_valid() const;

  const NavCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = NavCounters{}; }
  const Innovations& innovations() const { return innov_; }
  // Times of the newest used sample of each kind (0: none yet).
  std::uint64_t last_range_us() const { return last_range_used_us_; }
  std::uint64_t last_baro_us() const { return last_baro_used_us_; }
  std::uint64_t last_velocity_us() const { return last_velocity_used_us_; }

 private:
  Verdict level(const fsw::dev::ImuSample& s);
  // A confirmed step of mean_step_m under the beam: to a known surface, or a new one.
  void change_surface(double mean_step_m);
  Verdict check_time(std::uint64_t t_us, std::uint64_t& last_seen_us) const;
  // Scalar update z - h(x) = innovation with H = e_index^T-like row and variance r.
  bool scalar_update(const Eigen::Matrix<double, 1, kStates>& H, double innovation, double variance,
                     double gate_sigma, double& predicted_sigma);
  void inject(const Eigen::Matrix<double, kStates, 1>& dx);
  void condition_covariance();
  Verdict count(SensorCounters& c, Verdict v);

  EstimatorConfig cfg_;
  bool levelled_ = false;
  bool height_measured_ = false;  // a range sample has measured the height above the surface
  std::uint32_t level_count_ = 0;
  Eigen::Vector3d level_sum_f_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d level_sum_w_ = Eigen::Vector3d::Zero();
  double start_yaw_rad_ = 0.0;

  std::uint64_t time_us_ = 0;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d ba_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bg_ = Eigen::Vector3d::Zero();
  double bb_ = 0.0;
  bool baro_bias_set_ = false;
  double surface_m_ = 0.0;
  StateCov P_ = StateCov::Zero();

  // Range steps waiting for confirmation as a surface change.
  std::uint32_t surface_run_ = 0;
  double surface_step_m_ = 0.0;
  double surface_step_sum_m_ = 0.0;
  double surfaces_m_[kMaxSurfaces] = {0, 0, 0, 0};
  int surface_count_ = 1;
  int next_surface_slot_ = 1;  // the start surface (slot 0) is never replaced

  std::uint64_t last_imu_us_ = 0, last_range_us_ = 0, last_baro_us_ = 0, last_velocity_us_ = 0;
  std::uint64_t last_range_used_us_ = 0, last_baro_used_us_ = 0, last_velocity_used_us_ = 0;
  NavCounters counters_;
  Innovations innov_;
};

}  // namespace estimation

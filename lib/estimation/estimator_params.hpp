// Onboard state estimator parameters: declared once, here, in the fsw/params.hpp form. The
// pose app's table (tables/pose.toml) carries them; every key is read per sample, none sizes
// memory, so all are tunable (a new table takes effect from the next sample).
#pragma once

#include <cstdint>

#include "fsw/params.hpp"

namespace estimation {

// name, [type,] unit, min, max, default, flags, description
#define ESTIMATOR_PARAMS(F, I, B, S, A)                                                                           \
  F(accel_noise_mps2_per_rthz, "m/s^2/sqrt(Hz)", 1e-4, 1.0, 0.01, fsw::kTunable,                                 \
    "accelerometer white noise density (propagation noise on velocity, vibration included)")                     \
  F(gyro_noise_radps_per_rthz, "rad/s/sqrt(Hz)", 1e-6, 0.1, 2e-4, fsw::kTunable,                                 \
    "gyro white noise density (propagation noise on attitude)")                                                   \
  F(accel_bias_walk_mps3_per_rthz, "m/s^3/sqrt(Hz)", 1e-7, 0.1, 1e-4, fsw::kTunable,                             \
    "accelerometer bias random walk")                                                                             \
  F(gyro_bias_walk_radps2_per_rthz, "rad/s^2/sqrt(Hz)", 1e-8, 0.01, 1e-5, fsw::kTunable, "gyro bias random walk") \
  F(baro_bias_walk_m_per_rts, "m/sqrt(s)", 1e-5, 1.0, 0.01, fsw::kTunable,                                       \
    "barometer bias random walk (weather and temperature drift)")                                                \
  F(initial_accel_bias_sigma_mps2, "m/s^2", 1e-4, 5.0, 0.1, fsw::kTunable, "accelerometer bias sigma at start")   \
  F(initial_gyro_bias_sigma_radps, "rad/s", 1e-5, 1.0, 0.01, fsw::kTunable, "gyro bias sigma at start")           \
  F(initial_tilt_sigma_rad, "rad", 1e-4, 0.5, 0.02, fsw::kTunable, "roll and pitch sigma after levelling")        \
  F(initial_yaw_sigma_rad, "rad", 1e-4, 3.2, 0.05, fsw::kTunable, "heading sigma at start (no magnetometer)")     \
  F(initial_position_sigma_m, "m", 1e-4, 10.0, 0.01, fsw::kTunable,                                               \
    "horizontal position sigma at start (the surveyed start pad)")                                                \
  F(range_noise_m, "m", 1e-4, 1.0, 0.01, fsw::kTunable, "range sensor sigma (tilt-corrected height)")             \
  F(range_gate_sigma, "", 1.0, 20.0, 5.0, fsw::kTunable,                                                          \
    "a range innovation beyond this many sigma is not a vehicle move: a surface change or an outlier")            \
  I(surface_confirm_samples, std::uint32_t, "", 1, 50, 3, fsw::kTunable,                                          \
    "consecutive gated range samples agreeing on one step before the surface below is re-anchored")               \
  F(surface_agree_m, "m", 0.001, 1.0, 0.03, fsw::kTunable, "gated range steps this close agree on one surface")   \
  F(range_max_tilt_rad, "rad", 0.05, 1.2, 0.6, fsw::kTunable, "range samples at a larger tilt are not used")      \
  F(baro_noise_m, "m", 1e-3, 10.0, 0.15, fsw::kTunable, "barometer altitude sigma")                               \
  F(baro_gate_sigma, "", 1.0, 20.0, 5.0, fsw::kTunable, "a barometer innovation beyond this many sigma is rejected") \
  F(velocity_gate_sigma, "", 1.0, 20.0, 5.0, fsw::kTunable,                                                       \
    "a body-velocity update whose normalised innovation exceeds this many sigma (3 dof) is rejected")             \
  I(max_imu_gap_us, std::uint64_t, "us", 1000, 1000000, 20000, fsw::kTunable,                                     \
    "an IMU gap longer than this is not integrated: the state is held and the gap counted")                       \
  I(max_measurement_lag_us, std::uint64_t, "us", 1000, 1000000, 50000, fsw::kTunable,                             \
    "a range, baro or velocity sample older than the filter's time by more than this is stale and rejected")      \
  F(max_horizontal_sigma_m, "m", 0.001, 100.0, 0.10, fsw::kTunable,                                               \
    "horizontal position sigma above this: the horizontal state is not valid (drift bound)")                     \
  F(max_vertical_sigma_m, "m", 0.001, 10.0, 0.05, fsw::kTunable, "height sigma above this: the state is not valid") \
  I(level_samples, std::uint32_t, "", 10, 5000, 200, fsw::kTunable,                                               \
    "IMU samples averaged at rest to level the filter before it starts")

struct EstimatorConfig {
  FSW_PARAM_FIELDS(ESTIMATOR_PARAMS)
};

}  // namespace estimation

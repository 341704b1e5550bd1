// touchdown parameters (tables/touchdown.toml): declared once, here. The detector's
// configuration (DetectorConfig, pure logic) and the shell's own keys (TouchdownParams).
#pragma once

#include <cstdint>

#include "fsw/params.hpp"

namespace touchdown {

// name, [type,] unit, min, max, default, flags, description
#define TOUCHDOWN_DETECTOR_PARAMS(F, I, B, S, A)                                                         \
  F(impulse_mps2, "m/s^2", 1, 50, 6.0, fsw::kTunable, "rise of filtered body-z specific force above baseline") \
  F(jerk_mps3, "m/s^3", 100, 20000, 900.0, fsw::kTunable,                                              \
    "rise rate that opens a candidate (above what thrust can do through the motor lag)")               \
  I(jerk_window, std::uint32_t, "samples", 1, 8, 3, fsw::kTunable, "samples over which the rise rate is measured") \
  I(persistence, std::uint32_t, "samples", 1, 20, 3, fsw::kTunable, "samples the rise must hold")        \
  F(baseline_tau_s, "s", 0.01, 2, 0.15, fsw::kTunable, "baseline filter time constant")                 \
  I(min_armed_samples, std::uint32_t, "samples", 0, 1000, 10, fsw::kTunable,                            \
    "samples after arming before it may fire (the baseline settles)")                                  \
  F(max_dt_s, "s", 0.001, 0.5, 0.02, fsw::kTunable, "longer sample gap restarts the filters")

#define TOUCHDOWN_APP_PARAMS(F, I, B, S, A)                                                            \
  I(imu_silent_cycles, std::uint32_t, "", 1, 1000, 4, fsw::kTunable,                                  \
    "cycles with no IMU sample: IMU silent (an error event if armed)") \
  F(pose_contact_still_s, "s", 0.2, 5, 1.0, fsw::kTunable,                                            \
    "pose backup: contact when the pose height holds this long while commanded below")                  \
  F(pose_contact_tol_m, "m", 0.002, 0.2, 0.02, fsw::kTunable, "pose backup: height change that counts as still") \
  F(pose_contact_below_m, "m", 0.02, 1, 0.1, fsw::kTunable,                                           \
    "pose backup: the setpoint must be at least this far below the vehicle")                            \
  I(hk_period_us, std::uint64_t, "us", 100000, 10000000, 1000000, fsw::kTunable, "housekeeping period")

struct DetectorConfig {
  FSW_PARAM_FIELDS(TOUCHDOWN_DETECTOR_PARAMS)
};

struct TouchdownParams : DetectorConfig {
  FSW_PARAM_FIELDS(TOUCHDOWN_APP_PARAMS)
};

}  // namespace touchdown

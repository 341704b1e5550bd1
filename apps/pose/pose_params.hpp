// pose parameters (tables/pose.toml): declared once, here. The monitor's configuration
// (PoseMonitorConfig, pure logic), the onboard estimator's (estimation::EstimatorConfig,
// declared with the estimator in lib/estimation) and the shell's own keys (PoseParams).
// Every key is read per sample or per cycle, so only the choice of source is start-up only.
#pragma once

#include <cstdint>

#include "estimator_params.hpp"
#include "fsw/params.hpp"

namespace pose {

// name, [type,] unit, min, max, default, flags, description
#define POSE_MONITOR_PARAMS(F, I, B, S, A)                                                             \
  I(stale_timeout_us, std::uint64_t, "us", 5000, 1000000, 50000, fsw::kTunable,                        \
    "no accepted sample for this long: state stale (autonomy's pose-loss timer starts)")              \
  F(max_speed_mps, "m/s", 0.5, 30, 6.0, fsw::kTunable, "fastest plausible vehicle speed (jump gate)")   \
  F(jump_margin_m, "m", 0.001, 1.0, 0.05, fsw::kTunable, "position step allowed on top of speed * dt")  \
  F(max_rate_radps, "rad/s", 0.5, 50, 10.0, fsw::kTunable, "fastest plausible attitude rate (jump gate)") \
  F(jump_margin_rad, "rad", 0.001, 1.0, 0.1, fsw::kTunable, "attitude step allowed on top of rate * dt") \
  I(reacquire_count, std::uint32_t, "", 0, 100, 5, fsw::kTunable,                                      \
    "consecutive consistent rejected samples before re-seeding (0 = never)")                          \
  F(velocity_tau_s, "s", 0.0, 1.0, 0.03, fsw::kTunable, "time constant of the differenced-velocity filter") \
  F(quat_norm_tol, "", 0.001, 0.5, 0.05, fsw::kTunable, "allowed | |q| - 1 | before a sample is invalid")

#define POSE_APP_PARAMS(F, I, B, S, A)                                                                      \
  I(hk_period_us, std::uint64_t, "us", 100000, 10000000, 1000000, fsw::kTunable, "housekeeping period")      \
  S(source, 5, 14, "mocap", fsw::kStartupOnly,                                                             \
    "mocap: the external pose source; onboard: the estimator (IMU, range, baro; no mocap sample read); "    \
    "onboard_height: height and vertical speed from the estimator, the rest from mocap")                  \
  A(onboard_start_position_m, double, "m", -100, 100, 3, 3, (0.0, 0.0, 0.0), fsw::kTunable,                \
    "onboard: surveyed start position of the centre of mass, world (z is measured by the range sensor)")  \
  F(onboard_start_yaw_rad, "rad", -3.15, 3.15, 0.0, fsw::kTunable, "onboard: heading at start (no magnetometer)") \
  F(mocap_velocity_sigma_mps, "m/s", 0.001, 1.0, 0.05, fsw::kTunable,                                      \
    "onboard_height: sigma of the mocap velocity fed to the estimator as its body-velocity measurement")   \
  I(nav_period_us, std::uint64_t, "us", 10000, 10000000, 100000, fsw::kTunable, "onboard: POSE.NAV period")

struct PoseMonitorConfig {
  FSW_PARAM_FIELDS(POSE_MONITOR_PARAMS)
};

struct PoseParams : PoseMonitorConfig, estimation::EstimatorConfig {
  FSW_PARAM_FIELDS(POSE_APP_PARAMS)
};

}  // namespace pose

// pose parameters (tables/pose.toml): declared once, here. The monitor's configuration
// (PoseMonitorConfig, pure logic) and the shell's own keys (PoseParams). Every key is read per
// sample or per cycle (none sizes a buffer or a pipe), so none is start-up only.
#pragma once

#include <cstdint>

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

#define POSE_APP_PARAMS(F, I, B, S, A) \
  I(hk_period_us, std::uint64_t, "us", 100000, 10000000, 1000000, fsw::kTunable, "housekeeping period")

struct PoseMonitorConfig {
  FSW_PARAM_FIELDS(POSE_MONITOR_PARAMS)
};

struct PoseParams : PoseMonitorConfig {
  FSW_PARAM_FIELDS(POSE_APP_PARAMS)
};

}  // namespace pose

// control parameters (tables/control.toml): declared once, here. CONTROL_GAINS_PARAMS is the
// position controller's configuration (ControlGains, pure logic); CONTROL_APP_PARAMS are the
// shell's own keys (ControlParams extends ControlGains with them).
#pragma once

#include <cstdint>

#include "fsw/params.hpp"

namespace control {

// name, [type,] unit, min, max, default, flags, description
#define CONTROL_GAINS_PARAMS(F, I, B, S, A)                                                              \
  F(kp_xy, "1/s^2", 0, 20, 4.0, fsw::kTunable, "lateral proportional gain ((m/s^2) per m)")               \
  F(ki_xy, "1/s^3", 0, 10, 0.6, fsw::kTunable,                                                           \
    "lateral integral gain; a change is taken bumplessly (the integral is rescaled, its push kept)")     \
  F(kd_xy, "1/s", 0, 20, 4.0, fsw::kTunable, "lateral derivative gain ((m/s^2) per m/s)")                  \
  F(kp_xy_precise, "1/s^2", 0, 20, 8.0, fsw::kTunable,                                                   \
    "lateral proportional gain while autonomy asks for a precise hold (ingress pass; 0 = kp_xy)")         \
  F(kd_xy_precise, "1/s", 0, 20, 5.6, fsw::kTunable,                                                     \
    "lateral derivative gain while autonomy asks for a precise hold (ingress pass; 0 = kd_xy)")           \
  F(kp_z, "1/s^2", 0, 30, 4.0, fsw::kTunable, "vertical proportional gain")                               \
  F(ki_z, "1/s^3", 0, 10, 1.0, fsw::kTunable, "vertical integral gain; taken bumplessly like ki_xy")      \
  F(kd_z, "1/s", 0, 30, 3.2, fsw::kTunable, "vertical derivative gain")                                   \
  F(i_limit_xy_mps2, "m/s^2", 0, 5, 1.5, fsw::kTunable, "lateral integrator clamp")                       \
  F(i_limit_z_mps2, "m/s^2", 0, 8, 3.0, fsw::kTunable, "vertical integrator clamp")                       \
  F(i_zone_xy_m, "m", 0.005, 1, 0.15, fsw::kTunable,                                                     \
    "lateral integrator runs only within this horizontal error (no wind-up on moves)")                    \
  F(max_tilt_rad, "rad", 0.05, 0.7, 0.35, fsw::kTunable, "tilt limit")                                    \
  F(thrust_min_n, "N", 0, 50, 1.0, fsw::kTunable, "lowest collective thrust in flight")                   \
  F(thrust_max_n, "N", 1, 100, 24.0, fsw::kTunable, "highest collective thrust")                          \
  F(mass_kg, "kg", 0.1, 10, 1.2, fsw::kTunable, "vehicle mass")                                           \
  F(gravity_mps2, "m/s^2", 9.7, 9.9, 9.80665, fsw::kTunable, "gravity")                                   \
  F(max_speed_xy_mps, "m/s", 0.05, 5, 1.0, fsw::kTunable, "setpoint slew speed, horizontal")              \
  F(max_speed_z_mps, "m/s", 0.05, 3, 0.6, fsw::kTunable, "setpoint slew speed, vertical (default)")       \
  F(slew_accel_mps2, "m/s^2", 0.1, 10, 1.0, fsw::kTunable, "setpoint slew acceleration/braking")          \
  F(max_accel_up_mps2, "m/s^2", 0.5, 15, 5.0, fsw::kTunable, "vertical demand clamp, up")                 \
  F(max_accel_down_mps2, "m/s^2", 0.5, 9.8, 9.0, fsw::kTunable,                                          \
    "vertical demand clamp, down (near free fall: the final drop must unload the rotors)")                \
  F(max_yaw_rate_radps, "rad/s", 0.05, 5, 1.0, fsw::kTunable, "yaw setpoint slew rate")

#define CONTROL_APP_PARAMS(F, I, B, S, A)                                                                \
  F(blind_hover_fraction, "", 0.5, 0.99, 0.92, fsw::kTunable,                                        \
    "blind descent entry: hover +- (1 - this) until the last known vertical speed is a descent at blind_descent_rate_mps") \
  F(blind_hold_fraction, "", 0.5, 0.99, 0.97, fsw::kTunable,                                         \
    "blind descent after the entry: this fraction of hover (below 1: keeps descending on a hover-thrust error)") \
  F(blind_descent_rate_mps, "m/s", 0.1, 2, 0.5, fsw::kTunable, "descent rate the blind entry aims for")  \
  F(blind_margin_s, "s", 0, 30, 2.0, fsw::kTunable,                                                   \
    "blind descent: motors cut at height / blind_descent_rate_mps + entry time + this")                 \
  F(blind_default_height_m, "m", 0.5, 20, 3.0, fsw::kTunable,                                         \
    "height above the take-off point assumed when no valid pose was seen since arming")                 \
  I(sink_error_cut_cycles, std::uint32_t, "cycles", 1, 1000, 20, fsw::kTunable,                      \
    "armed cycles in a row the inner loop refuses commands before control cuts the motors")              \
  I(pose_timeout_us, std::uint64_t, "us", 20000, 1000000, 100000, fsw::kTunable,                      \
    "no fresh valid POSE.STATE for this long: control flies its blind descent")                          \
  I(setpoint_timeout_us, std::uint64_t, "us", 50000, 2000000, 200000, fsw::kTunable,                     \
    "autonomy status older than this: blind response")                                                   \
  I(hk_period_us, std::uint64_t, "us", 100000, 10000000, 1000000, fsw::kTunable, "housekeeping period")

struct ControlGains {
  FSW_PARAM_FIELDS(CONTROL_GAINS_PARAMS)
};

struct ControlParams : ControlGains {
  FSW_PARAM_FIELDS(CONTROL_APP_PARAMS)
};

}  // namespace control

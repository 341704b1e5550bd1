#include "control_table.hpp"

#include <cstdio>
#include <iterator>

namespace control {

namespace {
bool rule_thrust(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const double hover = t.get_float("mass_kg") * t.get_float("gravity_mps2");
  if (t.get_float("thrust_min_n") < hover && t.get_float("thrust_max_n") > 1.3 * hover) return true;
  std::snprintf(msg, cap, "need thrust_min_n < hover (%.2f N) and thrust_max_n > 1.3 x hover", hover);
  return false;
}
bool rule_descent(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_float("max_accel_down_mps2") < t.get_float("gravity_mps2")) return true;
  std::snprintf(msg, cap, "max_accel_down_mps2 must be below g (thrust cannot pull down)");
  return false;
}

using P = fsw::ParamType;
const fsw::ParamDesc kParams[] = {
    {"kp_xy", P::kFloat, "1/s^2", 0, 20, true, "lateral proportional gain ((m/s^2) per m)"},
    {"ki_xy", P::kFloat, "1/s^3", 0, 10, true, "lateral integral gain"},
    {"kd_xy", P::kFloat, "1/s", 0, 20, true, "lateral derivative gain ((m/s^2) per m/s)"},
    {"kp_xy_precise", P::kFloat, "1/s^2", 0, 20, false,
     "lateral proportional gain while autonomy asks for a precise hold (ingress pass; 0 = kp_xy)", 8.0},
    {"kd_xy_precise", P::kFloat, "1/s", 0, 20, false,
     "lateral derivative gain while autonomy asks for a precise hold (ingress pass; 0 = kd_xy)", 5.6},
    {"kp_z", P::kFloat, "1/s^2", 0, 30, true, "vertical proportional gain"},
    {"ki_z", P::kFloat, "1/s^3", 0, 10, true, "vertical integral gain"},
    {"kd_z", P::kFloat, "1/s", 0, 30, true, "vertical derivative gain"},
    {"i_limit_xy_mps2", P::kFloat, "m/s^2", 0, 5, true, "lateral integrator clamp"},
    {"i_limit_z_mps2", P::kFloat, "m/s^2", 0, 8, true, "vertical integrator clamp"},
    {"i_zone_xy_m", P::kFloat, "m", 0.005, 1, false, "lateral integrator runs only within this horizontal error", 0.15},
    {"max_tilt_rad", P::kFloat, "rad", 0.05, 0.7, true, "tilt limit"},
    {"thrust_min_n", P::kFloat, "N", 0, 50, true, "lowest collective thrust in flight"},
    {"thrust_max_n", P::kFloat, "N", 1, 100, true, "highest collective thrust"},
    {"mass_kg", P::kFloat, "kg", 0.1, 10, true, "vehicle mass"},
    {"gravity_mps2", P::kFloat, "m/s^2", 9.7, 9.9, true, "gravity"},
    {"max_speed_xy_mps", P::kFloat, "m/s", 0.05, 5, true, "setpoint slew speed, horizontal"},
    {"max_speed_z_mps", P::kFloat, "m/s", 0.05, 3, true, "setpoint slew speed, vertical (default)"},
    {"slew_accel_mps2", P::kFloat, "m/s^2", 0.1, 10, true, "setpoint slew acceleration/braking"},
    {"max_accel_up_mps2", P::kFloat, "m/s^2", 0.5, 15, true, "vertical demand clamp, up"},
    {"max_accel_down_mps2", P::kFloat, "m/s^2", 0.5, 9.8, true, "vertical demand clamp, down"},
    {"max_yaw_rate_radps", P::kFloat, "rad/s", 0.05, 5, true, "yaw setpoint slew rate"},
    {"blind_hover_fraction", P::kFloat, "", 0.5, 1.0, true, "thrust fraction of hover flying blind (pose lost)"},
    {"setpoint_timeout_us", P::kInt, "us", 50000, 2000000, true, "autonomy status older than this: blind response"},
    {"hk_period_us", P::kInt, "us", 100000, 10000000, false, "housekeeping period", 1000000},
};
const fsw::CrossRule kRules[] = {
    {"thrust_range_brackets_hover", "thrust_min_n < hover < thrust_max_n / 1.3", rule_thrust},
    {"descent_below_g", "max_accel_down_mps2 < g", rule_descent},
};
}  // namespace

const fsw::TableSchema kControlTableSchema = {
    "control", "control.toml", "Outer-loop position PID: gains, limits, slew", kParams,
    std::size(kParams), kRules, std::size(kRules)};

ControlParams read_params(const fsw::TableImage& t) {
  ControlParams p;
  ControlGains& g = p.gains;
  g.kp_xy = t.get_float("kp_xy");
  g.ki_xy = t.get_float("ki_xy");
  g.kd_xy = t.get_float("kd_xy");
  g.kp_xy_precise = t.get_float("kp_xy_precise", 8.0);
  g.kd_xy_precise = t.get_float("kd_xy_precise", 5.6);
  g.kp_z = t.get_float("kp_z");
  g.ki_z = t.get_float("ki_z");
  g.kd_z = t.get_float("kd_z");
  g.i_limit_xy_mps2 = t.get_float("i_limit_xy_mps2");
  g.i_limit_z_mps2 = t.get_float("i_limit_z_mps2");
  g.i_zone_xy_m = t.get_float("i_zone_xy_m", 0.15);
  g.max_tilt_rad = t.get_float("max_tilt_rad");
  g.thrust_min_n = t.get_float("thrust_min_n");
  g.thrust_max_n = t.get_float("thrust_max_n");
  g.mass_kg = t.get_float("mass_kg");
  g.gravity_mps2 = t.get_float("gravity_mps2");
  g.max_speed_xy_mps = t.get_float("max_speed_xy_mps");
  g.max_speed_z_mps = t.get_float("max_speed_z_mps");
  g.slew_decel_mps2 = t.get_float("slew_accel_mps2");
  g.max_accel_up_mps2 = t.get_float("max_accel_up_mps2");
  g.max_accel_down_mps2 = t.get_float("max_accel_down_mps2");
  g.max_yaw_rate_radps = t.get_float("max_yaw_rate_radps");
  p.blind_hover_fraction = t.get_float("blind_hover_fraction");
  p.setpoint_timeout_us = static_cast<std::uint64_t>(t.get_int("setpoint_timeout_us"));
  p.hk_period_us = static_cast<std::uint64_t>(t.get_int("hk_period_us", 1000000));
  return p;
}

}  // namespace control

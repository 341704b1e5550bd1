#include "position_controller.hpp"

#include <cmath>

namespace control {

namespace {
double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }
}  // namespace

double wrap_pi(double a) {
  // Bounded: two fmod-like corrections suffice for any finite input after fmod.
  a = std::fmod(a, 2.0 * M_PI);
  if (a > M_PI) a -= 2.0 * M_PI;
  if (a < -M_PI) a += 2.0 * M_PI;
  return a;
}

void PositionController::set_gains(const ControlGains& g) {
  const double ki_old[3] = {g_.ki_xy, g_.ki_xy, g_.ki_z};
  const double ki_new[3] = {g.ki_xy, g.ki_xy, g.ki_z};
  for (int i = 0; i < 3; ++i) {
    if (ki_new[i] == ki_old[i]) continue;
    integ_[i] = ki_new[i] > 0 ? integ_[i] * ki_old[i] / ki_new[i] : 0.0;
  }
  g_ = g;
}

void PositionController::reset(const ControlInput& in) {
  for (int i = 0; i < 3; ++i) {
    tracked_m_[i] = in.position_m[i];
    integ_[i] = 0.0;
  }
  tracked_yaw_rad_ = in.yaw_rad;
  slew_speed_xy_ = 0.0;
  slew_speed_z_ = 0.0;
  diag_ = ControlDiag{};
  engaged_ = true;
}

void PositionController::slew_setpoint(const Setpoint& sp, double dt_s, double vel[3], double acc[3]) {
  // The tracked setpoint is a point mass with bounded speed and acceleration that brakes
  // into the target, so the PID sees a trajectory it can follow (velocity and acceleration
  // are fed forward) instead of a step.
  const double a_max = g_.slew_accel_mps2;
  const double dx = sp.position_m[0] - tracked_m_[0];
  const double dy = sp.position_m[1] - tracked_m_[1];
  const double dist = std::sqrt(dx * dx + dy * dy);
  const double v_cap = std::fmin(g_.max_speed_xy_mps, std::sqrt(2.0 * a_max * dist));
  const double v_prev = slew_speed_xy_;
  double v = std::fmin(v_cap, v_prev + a_max * dt_s);
  v = std::fmax(v, 0.0);
  if (dist < 1e-9 || v * dt_s >= dist) {
    tracked_m_[0] = sp.position_m[0];
    tracked_m_[1] = sp.position_m[1];
    vel[0] = vel[1] = acc[0] = acc[1] = 0.0;
    slew_speed_xy_ = 0.0;
  } else {
    const double ux = dx / dist, uy = dy / dist;
    tracked_m_[0] += ux * v * dt_s;
    tracked_m_[1] += uy * v * dt_s;
    vel[0] = ux * v;
    vel[1] = uy * v;
    const double a = (v - v_prev) / dt_s;
    acc[0] = ux * a;
    acc[1] = uy * a;
    slew_speed_xy_ = v;
  }
  const double dz = sp.position_m[2] - tracked_m_[2];
  const double vz_lim = sp.max_speed_z_mps > 0 ? sp.max_speed_z_mps : g_.max_speed_z_mps;
  const double sgn = dz >= 0 ? 1.0 : -1.0;
  const double vz_cap = std::fmin(vz_lim, std::sqrt(2.0 * a_max * std::fabs(dz)));
  const double vz_prev = slew_speed_z_ * sgn;  // speed toward the target (negative: moving away)
  const double vz = std::fmax(0.0, std::fmin(vz_cap, vz_prev + a_max * dt_s));
  if (std::fabs(dz) < 1e-9 || vz * dt_s >= std::fabs(dz)) {
    tracked_m_[2] = sp.position_m[2];
    vel[2] = acc[2] = 0.0;
    slew_speed_z_ = 0.0;
  } else {
    tracked_m_[2] += sgn * vz * dt_s;
    vel[2] = sgn * vz;
    acc[2] = sgn * (vz - vz_prev) / dt_s;
    slew_speed_z_ = sgn * vz;
  }
}

double PositionController::slew_yaw(double target_rad, double dt_s) {
  const double err = wrap_pi(target_rad - tracked_yaw_rad_);
  const double max_step = g_.max_yaw_rate_radps * dt_s;
  tracked_yaw_rad_ = wrap_pi(tracked_yaw_rad_ + clampd(err, -max_step, max_step));
  return tracked_yaw_rad_;
}

fsw::dev::AttitudeCommand PositionController::step(const ControlInput& in, const Setpoint& sp, double dt_s) {
  if (!engaged_) reset(in);
  double vff[3], aff[3];
  slew_setpoint(sp, dt_s, vff, aff);
  const double kp_xy = sp.precise_xy && g_.kp_xy_precise > 0 ? g_.kp_xy_precise : g_.kp_xy;
  const double kd_xy = sp.precise_xy && g_.kd_xy_precise > 0 ? g_.kd_xy_precise : g_.kd_xy;
  const double kp[3] = {kp_xy, kp_xy, g_.kp_z};
  const double ki[3] = {g_.ki_xy, g_.ki_xy, g_.ki_z};
  const double kd[3] = {kd_xy, kd_xy, g_.kd_z};
  const double ilim[3] = {g_.i_limit_xy_mps2, g_.i_limit_xy_mps2, g_.i_limit_z_mps2};
  double a[3];
  double err[3];
  for (int i = 0; i < 3; ++i) {
    err[i] = tracked_m_[i] - in.position_m[i];
    const double i_term = ki[i] * integ_[i];
    a[i] = aff[i] + kp[i] * err[i] + i_term + kd[i] * (vff[i] - in.velocity_mps[i]);
  }
  const double err_xy_m = std::sqrt(err[0] * err[0] + err[1] * err[1]);
  // Limits. Vertical first (it sets the tilt budget), then tilt on the lateral demand.
  const double az_raw = a[2];
  a[2] = clampd(a[2], -g_.max_accel_down_mps2, g_.max_accel_up_mps2);
  const double az_tot = g_.gravity_mps2 + a[2];
  const double a_lat = std::sqrt(a[0] * a[0] + a[1] * a[1]);
  const double a_lat_max = az_tot * std::tan(g_.max_tilt_rad);
  const bool tilt_lim = a_lat > a_lat_max;
  if (tilt_lim) {
    a[0] *= a_lat_max / a_lat;
    a[1] *= a_lat_max / a_lat;
  }
  // Rotate the lateral demand into the heading frame (x forward, y left at the current yaw).
  const double c = std::cos(in.yaw_rad), s = std::sin(in.yaw_rad);
  const double a_fwd = c * a[0] + s * a[1];
  const double a_left = -s * a[0] + c * a[1];
  // Body z in world for ZYX roll/pitch is (cos r sin p, -sin r, cos r cos p) in the heading frame.
  const double pitch = std::atan2(a_fwd, az_tot);
  const double roll = std::atan2(-a_left, std::sqrt(a_fwd * a_fwd + az_tot * az_tot));
  double thrust = g_.mass_kg * az_tot / (std::cos(roll) * std::cos(pitch));
  const bool thrust_lim = thrust > g_.thrust_max_n || thrust < g_.thrust_min_n;
  thrust = clampd(thrust, g_.thrust_min_n, g_.thrust_max_n);
  // Anti-windup: integrate only while the output is not pushed further into its limit.
  const bool z_sat = (az_raw != a[2]) || thrust_lim;
  for (int i = 0; i < 3; ++i) {
    const bool sat = (i < 2) ? tilt_lim : z_sat;
    const bool helps = (i < 2) ? false : ((az_raw > a[2] && err[i] < 0) || (az_raw < a[2] && err[i] > 0));
    // Only integrate on an axis whose setpoint is at rest: during a slew the tracking lag is
    // transient, and integrating it only buys overshoot and a slow settle.
    const bool slewing = vff[i] != 0.0;
    const bool outside_zone = (i < 2) && err_xy_m > g_.i_zone_xy_m;
    if ((!sat || helps) && !slewing && !outside_zone) integ_[i] += err[i] * dt_s;
    if (ki[i] > 0) integ_[i] = clampd(integ_[i], -ilim[i] / ki[i], ilim[i] / ki[i]);
    diag_.integrator_mps2[i] = ki[i] * integ_[i];
    diag_.tracked_setpoint_m[i] = tracked_m_[i];
    diag_.accel_demand_mps2[i] = a[i];
  }
  diag_.tilt_limited = tilt_lim;
  diag_.thrust_limited = thrust_lim;

  fsw::dev::AttitudeCommand cmd;
  cmd.time_us = in.time_us;
  cmd.roll_rad = static_cast<float>(roll);
  cmd.pitch_rad = static_cast<float>(pitch);
  cmd.yaw_rad = static_cast<float>(slew_yaw(sp.yaw_rad, dt_s));
  cmd.yaw_rate_mode = false;
  cmd.collective_thrust_n = static_cast<float>(thrust);
  return cmd;
}

}  // namespace control

// Outer-loop position controller: PID on lateral position and altitude with yaw hold.
//
// Pure logic. Input: vehicle state (world frame) and a position setpoint; output: the inner
// loop's roll/pitch/yaw/thrust command (fsw::dev::AttitudeCommand). The setpoint the PID
// tracks is slewed toward the commanded one at max speed, so a far waypoint never produces a
// saturated dash; the slew velocity is fed forward to the derivative term.
#pragma once

#include <cstdint>

#include "fsw/devices.hpp"

namespace control {

struct ControlGains {
  double kp_xy = 4.0;         // (m/s^2) per m
  double ki_xy = 0.6;         // (m/s^2) per (m s)
  double kd_xy = 4.0;         // (m/s^2) per (m/s)
  // Lateral gains while the setpoint asks for a precise hold (ingress through a wall opening;
  // 0: kp_xy / kd_xy). The table's loop (2 rad/s) lets gusts swing the vehicle +-50 mm, p95
  // 70 mm in transit (gusty seed 21); at 8 / 5.6 (2.8 rad/s, damping 1) p95 29 mm.
  double kp_xy_precise = 0;
  double kd_xy_precise = 0;
  double kp_z = 4.0;
  double ki_z = 1.0;
  double kd_z = 3.2;
  double i_limit_xy_mps2 = 1.5;   // integrator contribution clamp
  double i_limit_z_mps2 = 3.0;
  // Lateral integrator zone: integrate only while the horizontal tracking error is inside
  // it. The integrator is there for a steady push (wind, trim); integrating the transient of
  // a move winds it up and the vehicle overshoots and creeps back for seconds (it put a
  // landing_c touchdown 18 mm off the estimate with 12 mm of gear margin).
  double i_zone_xy_m = 0.15;  // > the P-only offset of a 0.5 m/s^2 push (0.125 m at kp 4)
  double max_tilt_rad = 0.35;
  double thrust_min_n = 1.0;
  double thrust_max_n = 24.0;
  double mass_kg = 1.2;
  double gravity_mps2 = 9.80665;
  double max_speed_xy_mps = 1.0;  // setpoint slew limit
  double max_speed_z_mps = 0.6;
  double slew_decel_mps2 = 1.0;   // tracked setpoint accel/brake limit (no overshoot)
  double max_accel_up_mps2 = 5.0;    // vertical demand clamp (before thrust limits)
  double max_accel_down_mps2 = 9.0;  // near free fall: the final drop must be able to unload the rotors
  double max_yaw_rate_radps = 1.0;
};

struct ControlInput {
  std::uint64_t time_us = 0;
  double position_m[3] = {0, 0, 0};
  double velocity_mps[3] = {0, 0, 0};
  double yaw_rad = 0;
};

struct Setpoint {
  double position_m[3] = {0, 0, 0};
  double yaw_rad = 0;
  // Vertical slew override (e.g. the fast final drop); 0 = use the table's max_speed_z_mps.
  double max_speed_z_mps = 0;
  // Precise lateral hold (autonomy's ingress align/transit): kp_xy_precise / kd_xy_precise.
  bool precise_xy = false;
};

struct ControlDiag {
  double tracked_setpoint_m[3] = {0, 0, 0};  // slewed setpoint the PID tracks
  double accel_demand_mps2[3] = {0, 0, 0};   // world frame, after limits
  double integrator_mps2[3] = {0, 0, 0};
  bool tilt_limited = false;
  bool thrust_limited = false;
};

class PositionController {
 public:
  explicit PositionController(const ControlGains& g = ControlGains{}) : g_(g) {}
  void set_gains(const ControlGains& g) { g_ = g; }
  const ControlGains& gains() const { return g_; }

  // Start tracking from the vehicle's present state: slewed setpoint = current position,
  // integrators cleared. Call when control is (re-)engaged.
  void reset(const ControlInput& in);
  // One control step of length dt_s (> 0, bounded by the caller).
  fsw::dev::AttitudeCommand step(const ControlInput& in, const Setpoint& sp, double dt_s);
  // Level attitude at a fraction of hover thrust: the response to lost pose.
  fsw::dev::AttitudeCommand blind_descent(std::uint64_t time_us, double yaw_rad, double hover_fraction) const;
  double hover_thrust_n() const { return g_.mass_kg * g_.gravity_mps2; }

  const ControlDiag& diag() const { return diag_; }

 private:
  void slew_setpoint(const Setpoint& sp, double dt_s, double slew_vel_mps[3], double slew_acc_mps2[3]);
  double slew_yaw(double target_rad, double dt_s);

  ControlGains g_;
  ControlDiag diag_;
  double tracked_m_[3] = {0, 0, 0};
  double tracked_yaw_rad_ = 0;
  double integ_[3] = {0, 0, 0};  // integral of position error, m s
  double slew_speed_xy_ = 0;     // speed of the tracked setpoint along its path
  double slew_speed_z_ = 0;      // signed vertical speed of the tracked setpoint
  bool engaged_ = false;
};

double wrap_pi(double a_rad);

}  // namespace control

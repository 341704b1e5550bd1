// Outer-loop position controller: PID on lateral position and altitude with yaw hold.
//
// Pure logic. Input: vehicle state (world frame) and a position setpoint; output: the inner
// loop's roll/pitch/yaw/thrust command (fsw::dev::AttitudeCommand). The setpoint the PID
// tracks is slewed toward the commanded one at max speed, so a far waypoint never produces a
// saturated dash; the slew velocity is fed forward to the derivative term.
#pragma once

#include <cstdint>

#include "control_params.hpp"
#include "fsw/devices.hpp"

namespace control {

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
  // New gains, bumpless: where an integral gain changes, the stored integral is rescaled so
  // the integrator's contribution (ki * integral, m/s^2) is the same before and after; a zero
  // gain clears it. Everything else takes effect at the next step.
  void set_gains(const ControlGains& g);
  const ControlGains& gains() const { return g_; }

  // Start tracking from the vehicle's present state: slewed setpoint = current position,
  // integrators cleared. Call when control is (re-)engaged.
  void reset(const ControlInput& in);
  // One control step of length dt_s (> 0, bounded by the caller).
  fsw::dev::AttitudeCommand step(const ControlInput& in, const Setpoint& sp, double dt_s);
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

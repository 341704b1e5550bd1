// Quadrotor rigid body, motors and the aircraft's own inner attitude loop (the low-level
// autopilot: it is part of the aircraft, not of our flight software).
//
// Plain class: no bus, no scene. World feeds it external forces (contact, wind) each sub-step.
#pragma once

#include <cstdint>

#include <Eigen/Dense>

#include "scenario.hpp"

namespace sim {

constexpr double kGravity_mps2 = 9.80665;

struct VehicleState {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();   // centre of mass, world, m
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();   // m/s
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();  // body-to-world
  Eigen::Vector3d w_b = Eigen::Vector3d::Zero();   // body rates, rad/s
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();   // acceleration over the last step, m/s^2
  double motor_thrust_n[4] = {0, 0, 0, 0};
};

// Attitude setpoint as the inner loop holds it (already validated and clamped).
struct InnerSetpoint {
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;
  bool yaw_rate_mode = false;
  double thrust_n = 0.0;
};

class Vehicle {
 public:
  void configure(const VehicleSpec& spec);
  void reset(const Eigen::Vector3d& p_w, double yaw_rad);

  // Inner loop, run once per 1 ms control step: setpoint -> motor thrust targets.
  void control(const InnerSetpoint& sp, bool motors_enabled, double dt_s);
  // Integrates motors and rigid body over dt with an external force (world) and torque (body)
  // that the caller computed at the start of the sub-step.
  void integrate(const Eigen::Vector3d& f_ext_w, const Eigen::Vector3d& tau_ext_b, const Eigen::Vector3d& wind_w,
                 double dt_s);

  // Spins the rotors up to a given thrust at once (scenarios that start hovering).
  void set_motor_thrusts(double each_n) {
    for (int i = 0; i < 4; ++i) s_.motor_thrust_n[i] = target_n_[i] = each_n;
  }
  const VehicleState& state() const { return s_; }
  VehicleState& mutable_state() { return s_; }
  const VehicleSpec& spec() const { return spec_; }
  double hover_thrust_n() const { return spec_.mass_kg * kGravity_mps2; }
  double max_total_thrust_n() const { return 4.0 * spec_.motor_max_thrust_n; }
  double motor_target_n(int i) const { return target_n_[i]; }
  // Rotor positions in the body frame (X configuration) and spin direction (+1 CCW).
  Eigen::Vector3d rotor_position_b(int i) const;
  double yaw_integrated_rad() const { return yaw_sp_rad_; }

 private:
  VehicleSpec spec_;
  VehicleState s_;
  Eigen::Matrix4d alloc_inv_ = Eigen::Matrix4d::Identity();
  Eigen::Vector3d J_ = Eigen::Vector3d::Ones();
  double target_n_[4] = {0, 0, 0, 0};
  bool enabled_ = false;
  double yaw_sp_rad_ = 0.0;
  bool was_rate_mode_ = false;
};

double yaw_of(const Eigen::Quaterniond& q);

}  // namespace sim

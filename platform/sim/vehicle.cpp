#include "vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "camera_model.hpp"

namespace sim {
namespace {

constexpr double kSpin[4] = {1.0, -1.0, 1.0, -1.0};

Eigen::Vector3d vee(const Eigen::Matrix3d& m) { return Eigen::Vector3d(m(2, 1), m(0, 2), m(1, 0)); }

double wrap_pi(double a) {
  // Bounded: the argument is a difference of two angles in (-3 pi, 3 pi).
  for (int i = 0; i < 4 && a > M_PI; ++i) a -= 2.0 * M_PI;
  for (int i = 0; i < 4 && a < -M_PI; ++i) a += 2.0 * M_PI;
  return a;
}

}  // namespace

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

Eigen::Vector3d Vehicle::rotor_position_b(int i) const {
  // Front-left, back-left, back-right, front-right (X configuration).
  const double ang = M_PI / 4.0 + M_PI / 2.0 * i;
  return Eigen::Vector3d(spec_.arm_length_m * std::cos(ang), spec_.arm_length_m * std::sin(ang), 0.0);
}

void Vehicle::configure(const VehicleSpec& spec) {
  spec_ = spec;
  J_ = Eigen::Vector3d(spec.inertia_kgm2[0], spec.inertia_kgm2[1], spec.inertia_kgm2[2]);
  // Rows: total thrust, roll torque, pitch torque, yaw torque as functions of the 4 thrusts.
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = rotor_position_b(i);
    A(0, i) = 1.0;
    A(1, i) = r.y();
    A(2, i) = -r.x();
    A(3, i) = kSpin[i] * spec.yaw_torque_per_thrust_m;
  }
  alloc_inv_ = A.inverse();
}

void Vehicle::reset(const Eigen::Vector3d& p_w, double yaw_rad) {
  s_ = VehicleState{};
  s_.p_w = p_w;
  s_.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  yaw_sp_rad_ = yaw_rad;
  for (double& t : target_n_) t = 0.0;
  enabled_ = false;
  was_rate_mode_ = false;
}

void Vehicle::control(const InnerSetpoint& sp, bool motors_enabled, double dt_s) {
  enabled_ = motors_enabled;
  if (!motors_enabled) {
    for (double& t : target_n_) t = 0.0;
    yaw_sp_rad_ = yaw_of(s_.q_wb);
    return;
  }
  const Eigen::Matrix3d R = s_.q_wb.toRotationMatrix();
  // Yaw-rate mode integrates its own yaw setpoint, starting from the current heading.
  if (sp.yaw_rate_mode) {
    if (!was_rate_mode_) yaw_sp_rad_ = yaw_of(s_.q_wb);
    yaw_sp_rad_ = wrap_pi(yaw_sp_rad_ + sp.yaw_rate_radps * dt_s);
  } else {
    yaw_sp_rad_ = sp.yaw_rad;
  }
  was_rate_mode_ = sp.yaw_rate_mode;
  const Eigen::Matrix3d Rd = rotation_from_euler_zyx(sp.roll_rad, sp.pitch_rad, yaw_sp_rad_);
  // Geometric attitude error (Lee et al.), PD per axis with gains from the inertia so the
  // closed loop has the configured natural frequency and damping.
  const Eigen::Vector3d e_R = 0.5 * vee(Rd.transpose() * R - R.transpose() * Rd);
  const Eigen::Vector3d w_d = sp.yaw_rate_mode ? Eigen::Vector3d(0, 0, sp.yaw_rate_radps) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d e_w = s_.w_b - R.transpose() * Rd * w_d;
  const double wn = spec_.att_natural_freq_radps, z = spec_.att_damping, wy = spec_.yaw_natural_freq_radps;
  const Eigen::Vector3d kp(J_.x() * wn * wn, J_.y() * wn * wn, J_.z() * wy * wy);
  const Eigen::Vector3d kd(J_.x() * 2 * z * wn, J_.y() * 2 * z * wn, J_.z() * 2 * 0.9 * wy);
  const Eigen::Vector3d tau = -kp.cwiseProduct(e_R) - kd.cwiseProduct(e_w) + s_.w_b.cross(J_.cwiseProduct(s_.w_b));
  const Eigen::Vector4d want(sp.thrust_n, tau.x(), tau.y(), tau.z());
  Eigen::Vector4d t = alloc_inv_ * want;
  // Saturation: keep the torque (attitude) and give up collective thrust, as the aircraft's
  // mixer does, by shifting all four rotors together into [0, max] where the spread allows.
  const double hi = t.maxCoeff(), lo = t.minCoeff(), tmax = spec_.motor_max_thrust_n;
  double shift = 0.0;
  if (hi > tmax) shift = tmax - hi;
  if (lo + shift < 0.0) shift = -lo;
  t.array() += shift;
  for (int i = 0; i < 4; ++i) target_n_[i] = std::clamp(t[i], 0.0, tmax);
}

void Vehicle::integrate(const Eigen::Vector3d& f_ext_w, const Eigen::Vector3d& tau_ext_b, const Eigen::Vector3d& wind_w,
                        double dt_s) {
  // Motors: first-order lag toward the target (exact discretisation); after a cut the rotors
  // free-wheel down with their own, slower, time constant.
  const double tau = enabled_ ? spec_.motor_tau_s : spec_.motor_spindown_tau_s;
  const double alpha = 1.0 - std::exp(-dt_s / tau);
  double total = 0.0;
  Eigen::Vector3d tau_b = tau_ext_b;
  for (int i = 0; i < 4; ++i) {
    s_.motor_thrust_n[i] += alpha * (target_n_[i] - s_.motor_thrust_n[i]);
    const double T = s_.motor_thrust_n[i];
    total += T;
    const Eigen::Vector3d r = rotor_position_b(i);
    tau_b += Eigen::Vector3d(r.y() * T, -r.x() * T, kSpin[i] * spec_.yaw_torque_per_thrust_m * T);
  }
  const Eigen::Matrix3d R = s_.q_wb.toRotationMatrix();
  const Eigen::Vector3d f_thrust_w = R * Eigen::Vector3d(0, 0, total);
  const Eigen::Vector3d f_drag_w = -spec_.drag_linear_n_per_mps * (s_.v_w - wind_w);
  const Eigen::Vector3d f_w = f_thrust_w + f_drag_w + f_ext_w + Eigen::Vector3d(0, 0, -spec_.mass_kg * kGravity_mps2);
  tau_b -= spec_.drag_rot_nm_per_radps * s_.w_b;
  // Semi-implicit Euler: velocities first, then positions with the new velocities.
  s_.a_w = f_w / spec_.mass_kg;
  s_.v_w += s_.a_w * dt_s;
  s_.p_w += s_.v_w * dt_s;
  const Eigen::Vector3d wdot = (tau_b - s_.w_b.cross(J_.cwiseProduct(s_.w_b))).cwiseQuotient(J_);
  s_.w_b += wdot * dt_s;
  const double ang = s_.w_b.norm() * dt_s;
  if (ang > 0.0) {
    s_.q_wb = s_.q_wb * Eigen::Quaterniond(Eigen::AngleAxisd(ang, s_.w_b.normalized()));
  }
  s_.q_wb.normalize();
}

}  // namespace sim

#include "blind_descent.hpp"

#include <cmath>

namespace control {

const char* to_string(BlindCause c) {
  switch (c) {
    case BlindCause::kNone: return "none";
    case BlindCause::kPoseInvalid: return "pose not valid";
    case BlindCause::kPoseStale: return "pose state stale";
    case BlindCause::kCommanded: return "autonomy emergency land";
    case BlindCause::kSetpointStale: return "autonomy status stale";
  }
  return "?";
}

BlindDescentConfig blind_config_from(const ControlParams& p) {
  BlindDescentConfig c;
  c.hover_thrust_n = p.mass_kg * p.gravity_mps2;
  c.gravity_mps2 = p.gravity_mps2;
  c.entry_fraction = p.blind_hover_fraction;
  c.hold_fraction = p.blind_hold_fraction;
  c.rate_mps = p.blind_descent_rate_mps;
  c.margin_s = p.blind_margin_s;
  c.default_height_m = p.blind_default_height_m;
  c.thrust_min_n = p.thrust_min_n;
  c.thrust_max_n = p.thrust_max_n;
  return c;
}

void BlindDescent::note_takeoff_point(bool valid, double z_m) {
  have_takeoff_ = valid;
  takeoff_z_m_ = valid ? z_m : 0.0;
  have_state_ = valid;
  last_z_m_ = takeoff_z_m_;
  last_vz_mps_ = 0.0;
}

void BlindDescent::note_valid_state(double z_m, double vz_mps) {
  have_state_ = true;
  last_z_m_ = z_m;
  last_vz_mps_ = vz_mps;
}

void BlindDescent::begin(std::uint64_t now_us, BlindCause cause) {
  if (active_) return;
  active_ = true;
  cause_ = cause;
  start_us_ = now_us;
  const bool known = have_takeoff_ && have_state_;
  height_m_ = known ? std::fmax(0.0, last_z_m_ - takeoff_z_m_) : cfg_.default_height_m;
  // Vertical speed change that makes the last known speed a descent at rate_mps (up +).
  const double vz = have_state_ ? last_vz_mps_ : 0.0;
  const double dv_mps = -cfg_.rate_mps - vz;
  const double accel_mps2 = cfg_.gravity_mps2 * (1.0 - cfg_.entry_fraction);
  entry_s_ = accel_mps2 > 0 ? std::fabs(dv_mps) / accel_mps2 : 0.0;
  entry_fraction_ = dv_mps < 0 ? cfg_.entry_fraction : 2.0 - cfg_.entry_fraction;
  bound_s_ = height_m_ / cfg_.rate_mps + entry_s_ + cfg_.margin_s;
}

double BlindDescent::elapsed_s(std::uint64_t now_us) const {
  return now_us > start_us_ ? static_cast<double>(now_us - start_us_) * 1e-6 : 0.0;
}

double BlindDescent::thrust_n(std::uint64_t now_us) const {
  const double f = elapsed_s(now_us) < entry_s_ ? entry_fraction_ : cfg_.hold_fraction;
  const double t = cfg_.hover_thrust_n * f;
  return t < cfg_.thrust_min_n ? cfg_.thrust_min_n : (t > cfg_.thrust_max_n ? cfg_.thrust_max_n : t);
}

}  // namespace control

// Blind descent with a bounded end: what control flies when it has no usable pose (lost,
// stale, or autonomy's status gone), and when it cuts the motors.
//
// Pure logic. While the pose is good the shell feeds note_valid_state() (height, vertical
// speed) and note_takeoff_point() at the motor-arm edge. When control goes blind, begin()
// fixes the bound from what was last known:
//
//   height_m = last valid height - take-off height (>= 0; no valid pose since arming:
//              blind_default_height_m)
//   bound_s  = height_m / blind_descent_rate_mps + entry_s + blind_margin_s
//
// The thrust law is open loop (nothing to close it on): level attitude, and for entry_s a
// thrust offset from hover of (1 - blind_hover_fraction) that turns the last known vertical
// speed into a descent at blind_descent_rate_mps (below hover if it was slower or climbing,
// above hover if it was already descending faster), then blind_hold_fraction of hover, below 1
// so the vehicle keeps accelerating down slowly and cannot hang in the air on a hover-thrust
// error. expired() says when the bound is reached: the shell then cuts the motors, on the
// ground or (if something held the vehicle up) wherever it is.
#pragma once

#include <cstdint>

#include "control_params.hpp"

namespace control {

// Why control flies blind (events say which).
enum class BlindCause : std::uint8_t {
  kNone = 0,
  kPoseInvalid = 1,    // POSE.STATE says not valid (pose app: stale or rejected)
  kPoseStale = 2,      // no fresh POSE.STATE within pose_timeout_us (control's own age check)
  kCommanded = 3,      // autonomy asked for the blind descent (its emergency land)
  kSetpointStale = 4,  // AUTONOMY.STATUS older than setpoint_timeout_us
};
const char* to_string(BlindCause c);

struct BlindDescentConfig {
  double hover_thrust_n = 11.77;
  double gravity_mps2 = 9.80665;
  double entry_fraction = 0.92;   // blind_hover_fraction
  double hold_fraction = 0.97;    // blind_hold_fraction
  double rate_mps = 0.5;          // blind_descent_rate_mps
  double margin_s = 2.0;          // blind_margin_s
  double default_height_m = 3.0;  // blind_default_height_m
  double thrust_min_n = 1.0;
  double thrust_max_n = 24.0;
};
BlindDescentConfig blind_config_from(const ControlParams& p);

class BlindDescent {
 public:
  void configure(const BlindDescentConfig& c) { cfg_ = c; }
  const BlindDescentConfig& config() const { return cfg_; }

  // Motor-arm edge: the take-off point the height is measured from (valid = a usable pose).
  void note_takeoff_point(bool valid, double z_m);
  // A usable pose while not blind.
  void note_valid_state(double z_m, double vz_mps);
  // Control goes blind at now_us: fixes height, entry time and bound. No effect if active.
  void begin(std::uint64_t now_us, BlindCause cause);
  // Control has a usable pose and setpoint again (or the motors are off): the descent ends.
  void end() { active_ = false; }

  bool active() const { return active_; }
  BlindCause cause() const { return cause_; }
  double height_m() const { return height_m_; }
  double entry_s() const { return entry_s_; }
  double bound_s() const { return bound_s_; }
  double elapsed_s(std::uint64_t now_us) const;
  bool expired(std::uint64_t now_us) const { return active_ && elapsed_s(now_us) >= bound_s_; }
  // Collective thrust for this instant of the descent, N (level attitude is the shell's).
  double thrust_n(std::uint64_t now_us) const;

 private:
  BlindDescentConfig cfg_;
  bool have_takeoff_ = false;
  double takeoff_z_m_ = 0;
  bool have_state_ = false;
  double last_z_m_ = 0;
  double last_vz_mps_ = 0;
  bool active_ = false;
  BlindCause cause_ = BlindCause::kNone;
  std::uint64_t start_us_ = 0;
  double height_m_ = 0;
  double entry_s_ = 0;
  double entry_fraction_ = 1.0;  // the entry phase's fraction of hover (below or above 1)
  double bound_s_ = 0;
};

}  // namespace control

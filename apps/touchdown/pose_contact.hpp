// Contact seen from the pose, the accelerometer detector's backup (a silent IMU, an impulse
// clipped by a saturated one): the vehicle has stopped going down although it is commanded
// below where it is.
//
// Pure logic. While the touchdown monitor is armed and the accelerometer has not fired, the
// shell feeds every pose with the commanded height. It fires when, for pose_contact_still_s, the height stayed within
// pose_contact_tol_m of where the window began and the setpoint stayed at least
// pose_contact_below_m below the vehicle: held up by something, not hovering where told.
// Any invalid pose, a setpoint not below, or a move beyond the tolerance restarts the window.
#pragma once

#include <cstdint>

namespace touchdown {

struct PoseContactConfig {
  double still_s = 1.0;   // pose_contact_still_s
  double tol_m = 0.02;    // pose_contact_tol_m
  double below_m = 0.1;   // pose_contact_below_m
};

class PoseContact {
 public:
  void configure(const PoseContactConfig& c) { cfg_ = c; }
  void reset() { open_ = false; fired_ = false; }
  // One pose sample; returns true on the sample that fires (latched until reset()).
  bool feed(std::uint64_t time_us, bool pose_valid, double z_m, double setpoint_z_m);
  bool fired() const { return fired_; }

 private:
  PoseContactConfig cfg_;
  bool open_ = false;
  bool fired_ = false;
  std::uint64_t start_us_ = 0;
  double start_z_m_ = 0;
};

}  // namespace touchdown

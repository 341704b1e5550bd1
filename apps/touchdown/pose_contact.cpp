#include "pose_contact.hpp"

#include <cmath>

namespace touchdown {

bool PoseContact::feed(std::uint64_t time_us, bool pose_valid, double z_m, double setpoint_z_m) {
  if (fired_) return false;
  const bool held_up = pose_valid && setpoint_z_m <= z_m - cfg_.below_m;
  if (!held_up || (open_ && std::fabs(z_m - start_z_m_) > cfg_.tol_m) || (open_ && time_us < start_us_)) {
    open_ = held_up;  // a move beyond the tolerance starts a new window here
    start_us_ = time_us;
    start_z_m_ = z_m;
    return false;
  }
  if (!open_) {
    open_ = true;
    start_us_ = time_us;
    start_z_m_ = z_m;
    return false;
  }
  if (static_cast<double>(time_us - start_us_) * 1e-6 < cfg_.still_s) return false;
  fired_ = true;
  return true;
}

}  // namespace touchdown

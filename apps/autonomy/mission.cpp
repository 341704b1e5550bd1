#include "mission.hpp"

#include <cmath>
#include <cstdarg>

#include "mission_core.hpp"

namespace autonomy {

double hdist(const double a[3], const double b[3]) {
  const double dx = a[0] - b[0], dy = a[1] - b[1];
  return std::sqrt(dx * dx + dy * dy);
}

const CommonConfig& Mission::common() const { return core_.cfg_; }
const AutonomyOutput& Mission::out() const { return core_.out_; }
Mode Mission::mode() const { return core_.out_.mode; }
void Mission::enter(Mode m, const AutonomyInput& in, const char* why) { core_.enter(m, in, why); }

void Mission::emit(std::uint16_t id, std::uint8_t sev, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  core_.vemit(id, sev, fmt, ap);
  va_end(ap);
}

void Mission::finish(Outcome o) { core_.finish(o); }
void Mission::set_sp(double x, double y, double z, double yaw) { core_.set_sp(x, y, z, yaw); }
void Mission::set_sp_z(double z) { core_.out_.setpoint_m[2] = z; }
void Mission::set_max_speed_z(double mps) { core_.out_.max_speed_z_mps = mps; }
double Mission::mode_time_s(const AutonomyInput& in) const { return core_.mode_time_s(in); }
double Mission::tick_dt_s(const AutonomyInput& in) const { return core_.tick_dt_s(in); }

double Mission::tick_step_m(const AutonomyInput& in, double speed_mps) const {
  return speed_mps * std::fmin(core_.tick_dt_s(in), 0.2);  // a late tick does not jump
}

bool Mission::arrived(const AutonomyInput& in, double tol_m) const { return core_.arrived(in, tol_m); }
void Mission::abort_climb(const AutonomyInput& in, const char* why) { core_.abort_climb(in, why); }
void Mission::hold_here(const AutonomyInput& in, const char* why) { core_.hold_here(in, why); }
void Mission::resume_search(const AutonomyInput& in, const char* why) { core_.resume_search(in, why); }
const double* Mission::search_center_m() const { return core_.search_center_m_; }
void Mission::phase_timeout(const AutonomyInput& in, std::uint8_t sev, const char* text, SafeResponse r,
                            const char* why) {
  core_.emit(kEvTimeout, sev, "%s", text);
  core_.finish(Outcome::kTimeout);
  if (r == SafeResponse::kAbortClimb) core_.abort_climb(in, why);
  else core_.hold_here(in, why);
}

const WaypointStats& Mission::stats() const { return core_.stats_; }
void Mission::restart_stats() { core_.stats_.reset(); }
Rng& Mission::rng() { return core_.rng_; }
const PositionHistory& Mission::history() const { return core_.history_; }
const double* Mission::final_m() const { return core_.final_m_; }
const double* Mission::vantage_m() const { return core_.vantage_m_; }

void Mission::set_vantage(double x, double y, double z) {
  core_.vantage_m_[0] = x;
  core_.vantage_m_[1] = y;
  core_.vantage_m_[2] = z;
}

void Mission::ramp_to_vantage(const AutonomyInput& in, double speed_mps, double yaw_rad) {
  const double* sp_m = core_.out_.setpoint_m;
  double sp[3] = {sp_m[0], sp_m[1], sp_m[2]};
  (void)step_toward(sp, core_.vantage_m_, tick_step_m(in, speed_mps));  // arrival is judged by the core
  set_sp(sp[0], sp[1], sp[2], yaw_rad);
}

std::uint64_t Mission::loss_clock_hold_us() const { return core_.hop_until_us_; }
void Mission::hold_loss_clock_until(std::uint64_t t_us) { core_.hop_until_us_ = t_us; }

}  // namespace autonomy

// The interface between the mission core and a mission (landing on the platform, flying
// through the opening). The core owns the modes, the commands, pose loss, the event queue, the
// phase timeouts and the refinement loop's bookkeeping; a mission decides what is particular
// to it: the heading, which waypoints it uses and what it learns from them, where the next
// vantage point is, the final estimate, and the modes after refinement.
//
// A mission reaches the core only through the protected services below, each a thin call on
// the core. Pure logic: no bus, no OS, no heap.
#pragma once

#include <cstdint>

#include "autonomy_params.hpp"
#include "estimators.hpp"
#include "mission_types.hpp"
#include "refinement.hpp"

namespace autonomy {

class MissionCore;

// Why a mission does not use a waypoint (the core counts each reason in housekeeping).
enum class WaypointUse : std::uint8_t {
  kUse = 0,
  kNoSize,      // ingress: no opening size measured (vision sees the opening: alive)
  kOutOfRange,  // ingress: not on a wall within ingress_max_range_m
  kUnsteady,    // the velocity changed between the pair's exposures (alive)
  kFast,        // landing refinement: vehicle faster than landing_max_speed_mps (alive)
  kAside,       // refinement, seen from aside (alive): landing beyond max_view_offset_m, ingress not level
  kFragment,    // landing refinement: the view's footprint covers only part of the top (alive)
  kCandidate,   // landing detection: kept as a view of a candidate target (not in the statistics)
};

class Mission {
 public:
  virtual ~Mission() = default;
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  // Heading held in detection and refinement.
  virtual double heading_rad() const = 0;
  // Detection flies the search line at a moving setpoint at most this fast (0: no cap but the
  // core's travel per vision frame, MissionCore::search_speed_mps).
  virtual double search_speed_mps() const = 0;
  // Refinement moves the setpoint along a leg to the vantage point instead of jumping.
  virtual bool ramped_legs() const = 0;
  // Takeoff and start commands: forget the estimates of the last mission flown.
  virtual void on_takeoff() = 0;
  virtual void on_start() = 0;
  // Waypoint screens of this mission, in mode m (detection or refinement); kUse when usable.
  virtual WaypointUse screen(const VisionWaypoint& w, Mode m) = 0;
  // A usable waypoint about to enter the statistics in mode m (the mission may restart them).
  virtual void before_use(Mode m) = 0;
  // A waypoint the statistics accepted.
  virtual void on_used(const VisionWaypoint& w) = 0;
  // Detection's first waypoint, before refinement starts.
  virtual void on_detected(const AutonomyInput& in) = 0;
  // Sets the next vantage point (setpoint or leg target); returns the draws discarded.
  virtual std::uint32_t plan_vantage(const AutonomyInput& in) = 0;
  // Refinement's vision loss (first strike), before the next vantage point is planned.
  virtual void on_vision_loss(const AutonomyInput& in) = 0;
  // Refinement tick: move the setpoint along the leg (ramped legs).
  virtual void fly_leg(const AutonomyInput& in) = 0;
  // The estimate converged: refine the running mean into the final estimate in place.
  virtual void final_estimate(double final_m[3]) const = 0;
  // After the final estimate: enter this mission's first post-refinement mode (or refuse).
  virtual void begin_approach(const AutonomyInput& in) = 0;
  // Ticks of this mission's own modes (approach, final descent, align, transit).
  virtual void run(const AutonomyInput& in) = 0;
  // Detection, every tick: a mission that keeps its own candidates (screen() returning
  // kCandidate) says here which target to refine, with its seed position; lap_complete is true
  // once every search point has been reached since the start command. false: none chosen yet
  // (the default: the first waypoint in the statistics starts refinement).
  virtual bool choose_target(const AutonomyInput& in, bool lap_complete, double seed_m[3]) {
    (void)in;
    (void)lap_complete;
    (void)seed_m;
    return false;
  }
  // Refinement: a view that saw part of the target at the image border (a sighting). True if
  // the mission acts on it (vision sees the target: not a vision loss). Default: ignored.
  virtual bool on_cut_view(const VisionWaypoint& w) {
    (void)w;
    return false;
  }
  // Measured opening size reported in status (0 when the mission measures none).
  virtual double opening_width_m() const = 0;
  virtual double opening_height_m() const = 0;

 protected:
  explicit Mission(MissionCore& core) : core_(core) {}

  // Services of the core (mission_core.cpp).
  const CommonConfig& common() const;
  const AutonomyOutput& out() const;
  Mode mode() const;
  void enter(Mode m, const AutonomyInput& in, const char* why);
  void emit(std::uint16_t id, std::uint8_t sev, const char* fmt, ...) __attribute__((format(printf, 4, 5)));
  void finish(Outcome o);
  void set_sp(double x, double y, double z, double yaw);
  void set_sp_z(double z);
  void set_max_speed_z(double mps);
  double mode_time_s(const AutonomyInput& in) const;
  double tick_dt_s(const AutonomyInput& in) const;  // since the last tick
  // Setpoint travel this tick at speed_mps (at most 0.2 s worth after a late tick).
  double tick_step_m(const AutonomyInput& in, double speed_mps) const;
  bool arrived(const AutonomyInput& in, double tol_m) const;
  // Climb abort_climb_m (at least to safe_alt_m) over the present position, then hold.
  void abort_climb(const AutonomyInput& in, const char* why);
  void hold_here(const AutonomyInput& in, const char* why);
  // Back to detection from where the vehicle is: the search goes on from its next point (the
  // refined target was refused); the statistics and the final estimate are dropped.
  void resume_search(const AutonomyInput& in, const char* why);
  // Centre of the search pattern's points (the search hint), m.
  const double* search_center_m() const;
  // A phase of this mission timed out: the timeout event (severity, text), outcome timeout,
  // then the safe response (an abort climb, or a hold where the vehicle is).
  enum class SafeResponse : std::uint8_t { kAbortClimb, kHoldHere };
  void phase_timeout(const AutonomyInput& in, std::uint8_t sev, const char* text, SafeResponse r, const char* why);
  const WaypointStats& stats() const;
  void restart_stats();  // the next accepted waypoint starts new statistics
  Rng& rng();
  const PositionHistory& history() const;
  const double* final_m() const;
  const double* vantage_m() const;
  void set_vantage(double x, double y, double z);
  void ramp_to_vantage(const AutonomyInput& in, double speed_mps, double yaw_rad);
  // The vision-loss clock does not run before this (a leg planned to be blind).
  std::uint64_t loss_clock_hold_us() const;
  void hold_loss_clock_until(std::uint64_t t_us);

 private:
  MissionCore& core_;
};

// Horizontal distance between two points, m.
double hdist(const double a[3], const double b[3]);

}  // namespace autonomy

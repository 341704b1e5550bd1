// Mission core (paper section 3.4): the modes, the operator commands, pose loss, the event
// queue, the phase timeouts and the detection / refinement loop, for either mission. What is
// particular to landing on the platform or flying through the opening is in LandingMission
// and IngressMission (mission.hpp's interface); configure() picks one.
//
// Pure logic. The autonomy app calls tick() at 20 Hz with the vehicle state, feeds vision
// waypoints through on_waypoint() and operator commands through command(); it publishes the
// output (setpoint, motor and touchdown-monitor requests) and drains the event queue.
//
// Safe responses (docs/autonomy.md):
//   operator abort        -> kAbort: climb abort_climb_m (at least to safe_alt_m) over the
//                            present position, then kHold. outcome = aborted.
//   pose lost (airborne)  -> kEmergencyLand: control flies level at a reduced thrust (blind
//                            descent) with the touchdown monitor armed; the motors are cut at
//                            contact. If the pose returns first: kHold.
//   vision lost (refine)  -> to a fresh vantage point to regain the view; a second loss in a
//                            row -> kAbort.
//   phase timeout         -> kAbort (detection timeout: kHold with outcome no_target).
//   final-descent timeout -> kAbort (no contact seen: never cut the motors blind in the air).
//   contact in approach   -> the touchdown monitor is armed for the whole approach (the
//                            vehicle is over the platform and descending): a detection cuts
//                            the motors and ends in kTouchdown, outcome landed, with an event
//                            saying it came early.
#pragma once

#include <cstdarg>
#include <cstdint>

#include "autonomy_params.hpp"
#include "estimators.hpp"
#include "ingress_mission.hpp"
#include "landing_mission.hpp"
#include "mission.hpp"
#include "mission_types.hpp"
#include "refinement.hpp"

namespace autonomy {

class MissionCore {
 public:
  static constexpr std::uint32_t kEventQueue = 16;

  explicit MissionCore(const AutonomyConfig& cfg = AutonomyConfig{});
  MissionCore(const MissionCore&) = delete;
  MissionCore& operator=(const MissionCore&) = delete;
  // New configuration (on the ground: the app refuses a table in flight); picks the mission.
  void configure(const AutonomyConfig& cfg);
  // Every part's checks (a landing table with a bad ingress part is refused too).
  static bool config_valid(const AutonomyConfig& cfg, const char** why);

  // Returns false (and queues an event) if the command is not allowed in this mode.
  bool command(Command c, const AutonomyInput& in);
  // The operator names the landing target (LandingMission::name_target): accepted before
  // refinement on a landing with choose_target, else false with an event.
  bool select_target(const double xy_m[2], bool clear);
  void on_waypoint(const VisionWaypoint& w, std::uint64_t now_us);
  // Every frame vision processed (valid waypoint or not): measures vision's frame period.
  void on_vision_frame(std::uint64_t exposure_us);
  // Part of a target seen at the image border (detection): the search turns toward it once
  // per place (sighting_separation_m), then resumes its pattern.
  void on_sighting(const VisionWaypoint& w, std::uint64_t now_us);
  bool sighting_detour() const { return detour_; }
  std::uint32_t sightings_flown() const { return sightings_flown_; }
  // Detection's setpoint speed along the search line: the mission's cap, and at most
  // search_travel_per_frame_m per measured vision frame period.
  double search_speed_mps() const;
  const FramePeriod& frame_period() const { return frame_period_; }
  const AutonomyOutput& tick(const AutonomyInput& in);

  Mode mode() const { return out_.mode; }
  Outcome outcome() const { return outcome_; }
  const AutonomyOutput& output() const { return out_; }
  const WaypointStats& stats() const { return stats_; }
  const LandingMission& landing() const { return landing_; }
  const IngressMission& ingress() const { return ingress_; }
  // The measured opening size of the active mission (ingress; 0 for landing).
  double opening_width_m() const { return active_->opening_width_m(); }
  double opening_height_m() const { return active_->opening_height_m(); }
  // Final estimate frozen at the end of refinement (valid once approach started).
  bool final_estimate(double out_m[3]) const;
  std::uint64_t mode_entry_us() const { return mode_entry_us_; }
  const PositionHistory& history() const { return history_; }

  // Waypoints not used, in total and by reason (housekeeping).
  std::uint32_t waypoints_ignored() const { return waypoints_ignored_; }
  std::uint32_t waypoints_unsteady() const { return waypoints_unsteady_; }
  std::uint32_t waypoints_out_of_range() const { return waypoints_out_of_range_; }
  std::uint32_t waypoints_aside() const { return waypoints_aside_; }
  std::uint32_t waypoints_fast() const { return waypoints_fast_; }
  std::uint32_t waypoints_too_old() const { return waypoints_too_old_; }
  std::uint32_t waypoints_no_size() const { return waypoints_no_size_; }
  std::uint32_t waypoints_vantage_full() const { return waypoints_vantage_full_; }
  std::uint32_t waypoints_fragment() const { return waypoints_fragment_; }
  // Zero the waypoint and event-drop counters (the app's RESET_COUNTERS); flight state is kept.
  void reset_counters();

  std::uint32_t pending_events() const { return ev_count_; }
  bool pop_event(AutonomyEvent& e);
  std::uint32_t events_dropped() const { return ev_dropped_; }

 protected:
  // For tests of the core with a fake mission: fly m instead of the configured one.
  void use_mission(Mission& m) { active_ = &m; }

 private:
  friend class Mission;  // the missions' services (mission.hpp)

  void enter(Mode m, const AutonomyInput& in, const char* why);
  // Time since the waypoint's frame was exposed, s (0 for a frame stamped after now).
  static double waypoint_age_s(const VisionWaypoint& w, std::uint64_t now_us);
  void emit(std::uint16_t id, std::uint8_t sev, const char* fmt, ...) __attribute__((format(printf, 4, 5)));
  void vemit(std::uint16_t id, std::uint8_t sev, const char* fmt, va_list ap);
  void finish(Outcome o);
  double mode_time_s(const AutonomyInput& in) const;
  double tick_dt_s(const AutonomyInput& in) const;
  bool arrived(const AutonomyInput& in, double tol_m) const;
  void set_sp(double x, double y, double z, double yaw);
  bool airborne() const;
  void abort_climb(const AutonomyInput& in, const char* why);
  void hold_here(const AutonomyInput& in, const char* why);
  void resume_search(const AutonomyInput& in, const char* why);
  // The mission's chosen target (Mission::choose_target): fly to it at the search altitude,
  // then refine from over it. True while it does.
  bool fly_to_chosen(const AutonomyInput& in);
  // Detection moves the setpoint toward target_m at the search speed; true once the setpoint is
  // on it and the vehicle has caught up (within arrive_tol_m).
  bool search_step_to(const AutonomyInput& in, const double target_m[3]);
  void enter_refinement(const AutonomyInput& in);
  bool check_pose(const AutonomyInput& in);
  void count_unused(WaypointUse use, std::uint64_t now_us);

  void run_takeoff(const AutonomyInput& in);
  void run_detection(const AutonomyInput& in);
  void run_refinement(const AutonomyInput& in);
  void run_abort(const AutonomyInput& in);
  void run_land_here(const AutonomyInput& in);
  void next_vantage(const AutonomyInput& in);
  bool vision_lost(const AutonomyInput& in);  // true if it changed the plan this tick

  CommonConfig cfg_;
  LandingMission landing_;
  IngressMission ingress_;
  Mission* active_ = &landing_;
  AutonomyOutput out_;
  Outcome outcome_ = Outcome::kNone;
  WaypointStats stats_;
  PositionHistory history_;
  FramePeriod frame_period_;
  std::uint64_t last_taken_exposure_us_ = 0;  // exposure of the last waypoint the statistics took
  Rng rng_;
  std::uint64_t mode_entry_us_ = 0;
  std::uint64_t last_tick_us_ = 0;
  std::uint64_t pose_lost_since_us_ = 0;
  bool pose_lost_ = false;
  std::uint32_t search_idx_ = 0;
  std::uint32_t search_points_reached_ = 0;  // since the start command (a lap: search_count)
  double search_center_m_[3] = {0, 0, 0};     // centre of the search points' bounding box
  // Sighting detours of the search (on_sighting): the target, and the places flown to.
  static constexpr std::uint32_t kMaxSightings = 8;
  bool detour_ = false;
  double detour_m_[2] = {0, 0};
  double sighted_m_[kMaxSightings][2] = {};
  std::uint32_t sightings_flown_ = 0;
  // Refinement: the vantage point (leg target), arrival there, waypoints taken from it, the
  // last accepted waypoint's arrival (vision alive), and the vision-loss strikes.
  double vantage_m_[3] = {0, 0, 0};
  std::uint64_t vantage_arrive_us_ = 0;
  bool vantage_arrived_ = false;
  std::uint32_t vantage_taken_ = 0;
  std::uint64_t last_waypoint_us_ = 0;
  std::uint32_t vision_strikes_ = 0;
  // The vision-loss clock does not run before this (a leg a mission planned to be blind).
  std::uint64_t hop_until_us_ = 0;
  bool new_waypoint_ = false;
  bool have_final_ = false;
  double final_m_[3] = {0, 0, 0};
  std::uint32_t waypoints_ignored_ = 0;
  std::uint32_t waypoints_unsteady_ = 0;
  std::uint32_t waypoints_out_of_range_ = 0;
  std::uint32_t waypoints_aside_ = 0;
  std::uint32_t waypoints_fast_ = 0;
  std::uint32_t waypoints_too_old_ = 0;
  std::uint32_t waypoints_no_size_ = 0;
  std::uint32_t waypoints_vantage_full_ = 0;
  std::uint32_t waypoints_fragment_ = 0;
  AutonomyEvent ev_[kEventQueue];
  std::uint32_t ev_head_ = 0, ev_count_ = 0, ev_dropped_ = 0;
};

}  // namespace autonomy

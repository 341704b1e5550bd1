#include "mission_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace autonomy {

const char* to_string(Mode m) {
  switch (m) {
    case Mode::kIdle: return "idle";
    case Mode::kTakeoff: return "takeoff";
    case Mode::kHold: return "hold";
    case Mode::kDetection: return "detection";
    case Mode::kRefinement: return "refinement";
    case Mode::kApproach: return "approach";
    case Mode::kFinalDescent: return "final_descent";
    case Mode::kTouchdown: return "touchdown";
    case Mode::kMotorsOff: return "motors_off";
    case Mode::kAbort: return "abort";
    case Mode::kEmergencyLand: return "emergency_land";
    case Mode::kLandHere: return "land_here";
    case Mode::kIngressAlign: return "ingress_align";
    case Mode::kIngressTransit: return "ingress_transit";
    case Mode::kIngressDone: return "ingress_done";
  }
  return "?";
}

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::kNone: return "none";
    case Outcome::kLanded: return "landed";
    case Outcome::kAborted: return "aborted";
    case Outcome::kNoTarget: return "no_target";
    case Outcome::kRefused: return "refused";
    case Outcome::kPassed: return "passed";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kEmergency: return "emergency";
  }
  return "?";
}

MissionCore::MissionCore(const AutonomyConfig& cfg) : landing_(*this), ingress_(*this) { configure(cfg); }

void MissionCore::configure(const AutonomyConfig& cfg) {
  cfg_ = cfg.common;
  landing_.configure(cfg.landing);
  ingress_.configure(cfg.ingress);
  active_ = cfg.common.mission == MissionKind::kIngress ? static_cast<Mission*>(&ingress_) : &landing_;
  rng_.seed(cfg.common.rng_seed);
  // The search hint: the middle of the pattern's bounding box (the pattern is laid round it).
  const std::uint32_t n = std::min(cfg_.search_count, kMaxSearchPoints);
  for (int k = 0; k < 3; ++k) {
    double lo = 0, hi = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      lo = i == 0 ? cfg_.search_m[i][k] : std::fmin(lo, cfg_.search_m[i][k]);
      hi = i == 0 ? cfg_.search_m[i][k] : std::fmax(hi, cfg_.search_m[i][k]);
    }
    search_center_m_[k] = 0.5 * (lo + hi);
  }
}

// Only what the schema cannot check. Every common key's range (takeoff altitude, refinement
// thresholds and sigmas, draws, vantage count, descent rate, phase and loss timeouts) is its
// row in autonomy_params.hpp, and the schema's rules (autonomy_table.cpp) hold the search
// arrays to one length of 1..kMaxSearchPoints and min_sigma_m <= max_sigma_m; a table has
// passed them before it gets here. What remains:
// - search_count: derived from the arrays, not a key; the search loop indexes search_m with it
//   and steps modulo it, so a configuration built without a table must not reach that with 0.
// - each mission's own consistency (LandingMission::invalid, which also compares
//   drop_speed_mps with the common v_des_mps; IngressMission::invalid).
bool MissionCore::config_valid(const AutonomyConfig& c, const char** why) {
  const char* w = nullptr;
  if (c.common.search_count < 1 || c.common.search_count > kMaxSearchPoints) w = "search pattern needs 1..16 points";
  if (w == nullptr) w = LandingMission::invalid(c.landing, c.common);
  if (w == nullptr) w = IngressMission::invalid(c.ingress);
  if (why) *why = w;
  return w == nullptr;
}

void MissionCore::vemit(std::uint16_t id, std::uint8_t sev, const char* fmt, va_list ap) {
  if (ev_count_ >= kEventQueue) {
    ++ev_dropped_;
    return;
  }
  AutonomyEvent& e = ev_[(ev_head_ + ev_count_) % kEventQueue];
  e.id = id;
  e.severity = sev;
  const int n = std::vsnprintf(e.text, sizeof(e.text), fmt, ap);
  if (n < 0) e.text[0] = '\0';
  ++ev_count_;
}

void MissionCore::emit(std::uint16_t id, std::uint8_t sev, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vemit(id, sev, fmt, ap);
  va_end(ap);
}

bool MissionCore::pop_event(AutonomyEvent& e) {
  if (ev_count_ == 0) return false;
  e = ev_[ev_head_];
  ev_head_ = (ev_head_ + 1) % kEventQueue;
  --ev_count_;
  return true;
}

void MissionCore::finish(Outcome o) {
  outcome_ = o;
  emit(kEvOutcome, o == Outcome::kLanded || o == Outcome::kPassed ? 1 : 2, "outcome %s", to_string(o));
}

void MissionCore::enter(Mode m, const AutonomyInput& in, const char* why) {
  emit(kEvTransition, 1, "%s -> %s (%s)", to_string(out_.mode), to_string(m), why);
  out_.mode = m;
  mode_entry_us_ = in.now_us;
  // Armed wherever the gear can meet the platform: the approach descends over it on an
  // estimate that may be wrong in height, so a contact there must be seen and cut too.
  out_.touchdown_armed = (m == Mode::kApproach || m == Mode::kFinalDescent || m == Mode::kEmergencyLand ||
                          m == Mode::kLandHere);
  out_.blind_descent = (m == Mode::kEmergencyLand);
  out_.precise_xy = (m == Mode::kIngressAlign || m == Mode::kIngressTransit);
  out_.max_speed_z_mps = 0;
  const bool on_ground = (m == Mode::kIdle || m == Mode::kMotorsOff || m == Mode::kTouchdown);
  out_.motors_enabled = !on_ground;
  out_.control_active = !on_ground && m != Mode::kEmergencyLand;
}

double MissionCore::mode_time_s(const AutonomyInput& in) const {
  return in.now_us > mode_entry_us_ ? static_cast<double>(in.now_us - mode_entry_us_) * 1e-6 : 0.0;
}

double MissionCore::tick_dt_s(const AutonomyInput& in) const {
  return in.now_us > last_tick_us_ ? static_cast<double>(in.now_us - last_tick_us_) * 1e-6 : 0.0;
}

bool MissionCore::arrived(const AutonomyInput& in, double tol_m) const {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = in.position_m[i] - out_.setpoint_m[i];
    d2 += d * d;
  }
  return std::sqrt(d2) <= tol_m;
}

void MissionCore::set_sp(double x, double y, double z, double yaw) {
  out_.setpoint_m[0] = x;
  out_.setpoint_m[1] = y;
  out_.setpoint_m[2] = z;
  out_.yaw_rad = yaw;
}

bool MissionCore::airborne() const {
  return !(out_.mode == Mode::kIdle || out_.mode == Mode::kMotorsOff || out_.mode == Mode::kTouchdown);
}

void MissionCore::abort_climb(const AutonomyInput& in, const char* why) {
  const double z = std::fmax(in.position_m[2] + cfg_.abort_climb_m, cfg_.safe_alt_m);
  set_sp(in.position_m[0], in.position_m[1], z, out_.yaw_rad);
  enter(Mode::kAbort, in, why);
}

void MissionCore::hold_here(const AutonomyInput& in, const char* why) {
  set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
  enter(Mode::kHold, in, why);
}

void MissionCore::resume_search(const AutonomyInput& in, const char* why) {
  stats_.reset();
  have_final_ = false;
  hop_until_us_ = 0;
  detour_ = false;
  set_sp(in.position_m[0], in.position_m[1], in.position_m[2], active_->heading_rad());
  enter(Mode::kDetection, in, why);
}

bool MissionCore::final_estimate(double o[3]) const {
  if (!have_final_) return false;
  for (int i = 0; i < 3; ++i) o[i] = final_m_[i];
  return true;
}

namespace {
// Pre-flight gate: what the mission needs that is missing (nullptr: nothing).
const char* preflight_missing(const AutonomyInput& in) {
  if (!in.pose_valid) return "no valid pose";
  if (!in.ready.imu_live) return "IMU silent (touchdown cannot be detected)";
  if (!in.ready.motor_link) return "no motor link (motor switch or inner-loop command path)";
  if (!in.ready.camera) return "no camera (the mission cannot see its target)";
  return nullptr;
}
}  // namespace

bool MissionCore::command(Command c, const AutonomyInput& in) {
  const Mode m = out_.mode;
  // TAKEOFF and START where the mode allows them, refused if the mission lacks what it needs;
  // nothing is latched, so the same command is taken once the cause has cleared.
  const bool gated = (c == Command::kTakeoff && (m == Mode::kIdle || m == Mode::kMotorsOff)) ||
                     (c == Command::kStart && m == Mode::kHold && outcome_ != Outcome::kPassed);
  const char* missing = gated ? preflight_missing(in) : nullptr;
  if (missing != nullptr) {
    emit(kEvCmdRejected, 2, "%s refused: %s", c == Command::kTakeoff ? "takeoff" : "start", missing);
    return false;
  }
  switch (c) {
    case Command::kTakeoff:
      if ((m == Mode::kIdle || m == Mode::kMotorsOff) && in.pose_valid) {
        outcome_ = Outcome::kNone;
        have_final_ = false;
        stats_.reset();
        active_->on_takeoff();
        set_sp(in.position_m[0], in.position_m[1], in.position_m[2] + cfg_.takeoff_alt_m, in.yaw_rad);
        enter(Mode::kTakeoff, in, "takeoff command");
        return true;
      }
      break;
    case Command::kStart:
      if (m == Mode::kHold && in.pose_valid && outcome_ != Outcome::kPassed) {
        stats_.reset();
        active_->on_start();
        hop_until_us_ = 0;
        have_final_ = false;
        outcome_ = Outcome::kNone;
        search_idx_ = 0;
        search_points_reached_ = 0;
        detour_ = false;
        sightings_flown_ = 0;
        // The search is flown at a set speed from the vehicle (run_detection moves it on).
        set_sp(in.position_m[0], in.position_m[1], in.position_m[2], active_->heading_rad());
        enter(Mode::kDetection, in, "start command");
        return true;
      }
      break;
    case Command::kAbort:
      if (airborne() && m != Mode::kAbort && m != Mode::kEmergencyLand) {
        finish(Outcome::kAborted);
        abort_climb(in, "operator abort");
        return true;
      }
      break;
    case Command::kHold:
      if (airborne() && m != Mode::kEmergencyLand && in.pose_valid) {
        hold_here(in, "operator hold");
        return true;
      }
      break;
    case Command::kLandHere:
      if (airborne() && m != Mode::kEmergencyLand && m != Mode::kFinalDescent && in.pose_valid) {
        set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
        enter(Mode::kLandHere, in, "operator land here");
        return true;
      }
      break;
  }
  emit(kEvCmdRejected, 2, "command %u rejected in mode %s", static_cast<unsigned>(c), to_string(m));
  return false;
}

bool MissionCore::select_target(const double xy_m[2], bool clear) {
  const Mode m = out_.mode;
  const bool before_refinement = m == Mode::kIdle || m == Mode::kMotorsOff || m == Mode::kTakeoff ||
                                 m == Mode::kHold || m == Mode::kDetection;
  const char* why = nullptr;
  if (active_ != &landing_) why = "not a landing mission";
  else if (!landing_.choosing()) why = "the landing table has choose_target off";
  else if (!before_refinement) why = "only before refinement";
  else if (!clear && !(std::isfinite(xy_m[0]) && std::isfinite(xy_m[1]))) why = "position not finite";
  if (why != nullptr) {
    emit(kEvCmdRejected, 2, "select target refused in %s: %s", to_string(m), why);
    return false;
  }
  landing_.name_target(xy_m, clear);
  return true;
}

void MissionCore::reset_counters() {
  waypoints_ignored_ = waypoints_unsteady_ = waypoints_out_of_range_ = waypoints_aside_ = waypoints_fast_ = 0;
  waypoints_too_old_ = waypoints_no_size_ = waypoints_vantage_full_ = waypoints_fragment_ = 0;
  ev_dropped_ = 0;
}

void MissionCore::count_unused(WaypointUse use, std::uint64_t now_us) {
  ++waypoints_ignored_;
  // Every reason but a wall out of range means vision still sees the target: not a loss.
  bool alive = out_.mode == Mode::kRefinement;
  switch (use) {
    case WaypointUse::kNoSize: ++waypoints_no_size_; break;
    case WaypointUse::kOutOfRange: ++waypoints_out_of_range_; alive = false; break;
    case WaypointUse::kUnsteady: ++waypoints_unsteady_; break;
    case WaypointUse::kFast: ++waypoints_fast_; break;
    case WaypointUse::kAside: ++waypoints_aside_; break;
    case WaypointUse::kFragment: ++waypoints_fragment_; break;
    case WaypointUse::kCandidate:
    case WaypointUse::kUse: break;
  }
  if (alive) last_waypoint_us_ = now_us;
}

double MissionCore::waypoint_age_s(const VisionWaypoint& w, std::uint64_t now_us) {
  return now_us > w.time_us ? static_cast<double>(now_us - w.time_us) * 1e-6 : 0.0;
}

void MissionCore::on_waypoint(const VisionWaypoint& w, std::uint64_t now_us) {
  const Mode m = out_.mode;
  if (m != Mode::kDetection && m != Mode::kRefinement) {
    ++waypoints_ignored_;  // estimate is frozen outside detection/refinement
    return;
  }
  const double age_s = waypoint_age_s(w, now_us);
  if (age_s > cfg_.waypoint_max_age_s) {
    ++waypoints_ignored_;
    ++waypoints_too_old_;
    emit(kEvWaypointRejected, 0, "waypoint too old (%.2f s)", age_s);
    return;
  }
  const WaypointUse use = active_->screen(w, m);
  if (use == WaypointUse::kCandidate) return;  // the mission keeps it (choose_target decides)
  if (use != WaypointUse::kUse) {
    count_unused(use, now_us);
    return;
  }
  // One vantage leg gives at most max_per_vantage waypoints, their exposures spaced in time:
  // a faster vision does not put more correlated samples of one view into the mean.
  const bool too_close = m == Mode::kRefinement && vantage_taken_ > 0 &&
                         w.time_us < last_taken_exposure_us_ + static_cast<std::uint64_t>(cfg_.vantage_sample_spacing_s * 1e6);
  if (m == Mode::kRefinement && (vantage_taken_ >= cfg_.max_per_vantage || too_close)) {
    ++waypoints_ignored_;  // enough from this viewpoint; wait for the next vantage point
    ++waypoints_vantage_full_;
    last_waypoint_us_ = now_us;  // vision is alive: not a vision loss
    return;
  }
  active_->before_use(m);
  if (!stats_.add(w.position_m, cfg_.refine)) {
    emit(kEvWaypointRejected, 0, "waypoint gated out (%.2f %.2f %.2f)", w.position_m[0], w.position_m[1],
         w.position_m[2]);
    return;
  }
  active_->on_used(w);
  last_waypoint_us_ = now_us;
  last_taken_exposure_us_ = w.time_us;
  new_waypoint_ = true;
  ++vantage_taken_;
}

bool MissionCore::check_pose(const AutonomyInput& in) {
  if (in.pose_valid) {
    if (pose_lost_) {
      pose_lost_ = false;
      if (out_.mode == Mode::kEmergencyLand) hold_here(in, "pose regained");
    }
    return true;
  }
  if (!pose_lost_) {
    pose_lost_ = true;
    pose_lost_since_us_ = in.now_us;
  }
  const double lost_s = static_cast<double>(in.now_us - pose_lost_since_us_) * 1e-6;
  if (airborne() && out_.mode != Mode::kEmergencyLand && lost_s >= cfg_.pose_loss_timeout_s) {
    emit(kEvPoseLost, 3, "pose lost for %.2f s in %s", lost_s, to_string(out_.mode));
    if (outcome_ == Outcome::kNone) outcome_ = Outcome::kEmergency;
    enter(Mode::kEmergencyLand, in, "pose lost");
  }
  return false;
}

const AutonomyOutput& MissionCore::tick(const AutonomyInput& in) {
  if (in.motors_cut_by_control && airborne() && out_.mode != Mode::kTouchdown) {
    // Control cut the motors (its blind-descent bound, or the inner loop lost): nothing flies.
    if (outcome_ == Outcome::kNone) outcome_ = Outcome::kEmergency;
    enter(Mode::kMotorsOff, in, "motors cut by control");
  }
  const bool pose_ok = check_pose(in);
  if (pose_ok) history_.record(in.now_us, in.position_m);
  if (in.touchdown_detected && out_.touchdown_armed) {
    if (out_.mode == Mode::kApproach) {
      emit(kEvEarlyContact, 2, "contact in approach at %.3f m above the estimate", in.position_m[2] - final_m_[2]);
    }
    if (out_.mode == Mode::kFinalDescent || out_.mode == Mode::kLandHere || out_.mode == Mode::kApproach) {
      finish(Outcome::kLanded);
    }
    enter(Mode::kTouchdown, in, "touchdown detected");
  }
  if (!pose_ok && out_.mode != Mode::kEmergencyLand && out_.mode != Mode::kTouchdown) {
    // Hold the last setpoint until the pose-loss timeout decides; nothing to steer with.
    last_tick_us_ = in.now_us;
    new_waypoint_ = false;
    return out_;
  }
  switch (out_.mode) {
    case Mode::kIdle: break;
    case Mode::kTakeoff: run_takeoff(in); break;
    case Mode::kHold: break;
    case Mode::kDetection: run_detection(in); break;
    case Mode::kRefinement: run_refinement(in); break;
    case Mode::kApproach:
    case Mode::kFinalDescent:
    case Mode::kIngressAlign:
    case Mode::kIngressTransit: active_->run(in); break;
    case Mode::kTouchdown: enter(Mode::kMotorsOff, in, "motors cut"); break;
    case Mode::kMotorsOff: break;
    case Mode::kAbort: run_abort(in); break;
    case Mode::kEmergencyLand: break;  // control flies level at reduced thrust; touchdown cuts the motors
    case Mode::kLandHere: run_land_here(in); break;
    case Mode::kIngressDone: break;
  }
  last_tick_us_ = in.now_us;
  new_waypoint_ = false;
  return out_;
}

void MissionCore::run_takeoff(const AutonomyInput& in) {
  if (arrived(in, cfg_.arrive_tol_m)) {
    enter(Mode::kHold, in, "takeoff complete");
  } else if (mode_time_s(in) > cfg_.takeoff_timeout_s) {
    emit(kEvTimeout, 2, "takeoff timeout");
    hold_here(in, "takeoff timeout");
  }
}

void MissionCore::enter_refinement(const AutonomyInput& in) {
  emit(kEvEstimate, 1, "first waypoint %.3f %.3f %.3f", stats_.mean()[0], stats_.mean()[1], stats_.mean()[2]);
  active_->on_detected(in);
  vision_strikes_ = 0;
  enter(Mode::kRefinement, in, "target detected");
  next_vantage(in);
}

bool MissionCore::search_step_to(const AutonomyInput& in, const double target_m[3]) {
  // The vehicle trails the moving setpoint by less than arrive_tol_m, so a point is reached
  // only when the setpoint is on it and the vehicle has caught up.
  double sp[3] = {out_.setpoint_m[0], out_.setpoint_m[1], out_.setpoint_m[2]};
  const bool at_point = step_toward(sp, target_m, search_speed_mps() * std::fmin(tick_dt_s(in), 0.2));
  set_sp(sp[0], sp[1], sp[2], out_.yaw_rad);
  return at_point && arrived(in, cfg_.arrive_tol_m);
}

bool MissionCore::fly_to_chosen(const AutonomyInput& in) {
  double seed_m[3];
  if (!active_->choose_target(in, search_points_reached_ >= cfg_.search_count, seed_m)) return false;
  const double over_m[3] = {seed_m[0], seed_m[1], out_.setpoint_m[2]};  // at the altitude the search flies
  if (search_step_to(in, over_m)) {
    stats_.reset();
    (void)stats_.add(seed_m, cfg_.refine);  // the first waypoint is never gated
    last_waypoint_us_ = in.now_us;  // the vision-loss clock starts over the chosen top
    enter_refinement(in);
  }
  return true;
}

void MissionCore::run_detection(const AutonomyInput& in) {
  if (stats_.n() >= 1) {
    enter_refinement(in);
    return;
  }
  if (mode_time_s(in) > cfg_.detection_timeout_s) {
    emit(kEvTimeout, 2, "detection timeout after %.1f s: no target", mode_time_s(in));
    finish(Outcome::kNoTarget);
    hold_here(in, "no target");
    return;
  }
  if (fly_to_chosen(in)) return;
  const double* point = cfg_.search_m[search_idx_];
  const double detour[3] = {detour_m_[0], detour_m_[1], point[2]};
  if (!search_step_to(in, detour_ ? detour : point)) return;
  if (detour_) {
    detour_ = false;  // over the sighting without a detection: the pattern goes on from here
    emit(kEvSighting, 0, "sighting at %.2f %.2f flown over: search resumes", detour_m_[0], detour_m_[1]);
    return;
  }
  search_idx_ = (search_idx_ + 1) % cfg_.search_count;
  if (search_points_reached_ < cfg_.search_count) ++search_points_reached_;
}

void MissionCore::on_sighting(const VisionWaypoint& w, std::uint64_t now_us) {
  if (waypoint_age_s(w, now_us) > cfg_.waypoint_max_age_s) return;
  if (out_.mode == Mode::kRefinement) {
    if (active_->on_cut_view(w)) last_waypoint_us_ = now_us;  // vision sees the target
    return;
  }
  if (out_.mode != Mode::kDetection || !(cfg_.sighting_separation_m > 0)) return;
  auto same_place = [&](const double xy[2]) {
    return std::hypot(w.position_m[0] - xy[0], w.position_m[1] - xy[1]) <= cfg_.sighting_separation_m;
  };
  if (detour_) {
    // Nearer views place the top better: the detour follows the newest sighting of it.
    if (same_place(detour_m_)) {
      detour_m_[0] = w.position_m[0];
      detour_m_[1] = w.position_m[1];
    }
    return;
  }
  const std::uint32_t known = std::min(sightings_flown_, kMaxSightings);
  for (std::uint32_t i = 0; i < known; ++i) {  // bounded: kMaxSightings
    if (same_place(sighted_m_[i])) return;  // flown to already
  }
  detour_ = true;
  detour_m_[0] = w.position_m[0];
  detour_m_[1] = w.position_m[1];
  double* slot = sighted_m_[sightings_flown_ % kMaxSightings];
  slot[0] = w.position_m[0];
  slot[1] = w.position_m[1];
  ++sightings_flown_;
  emit(kEvSighting, 1, "sighting at %.2f %.2f: search turns toward it", w.position_m[0], w.position_m[1]);
}

double MissionCore::search_speed_mps() const {
  // Consecutive processed frames must be at most search_travel_per_frame_m apart, whatever
  // rate vision runs at: the speed follows the measured frame period.
  const double period_s = frame_period_.period_s(cfg_.vision_period_assumed_s);
  const double frame_limit_mps = cfg_.search_travel_per_frame_m / std::fmax(period_s, 1e-3);
  const double cap_mps = active_->search_speed_mps();
  return cap_mps > 0 ? std::fmin(cap_mps, frame_limit_mps) : frame_limit_mps;
}

void MissionCore::on_vision_frame(std::uint64_t exposure_us) { frame_period_.record(exposure_us); }

void MissionCore::next_vantage(const AutonomyInput& in) {
  const std::uint32_t discarded = active_->plan_vantage(in);
  vantage_arrived_ = false;
  vantage_taken_ = 0;
  if (discarded > 0) emit(kEvEstimate, 0, "vantage draw: %u discarded past cutoff", discarded);
}

bool MissionCore::vision_lost(const AutonomyInput& in) {
  const std::uint64_t loss_ref_us = std::max(last_waypoint_us_, hop_until_us_);
  const double since_wp_s = in.now_us > loss_ref_us ? static_cast<double>(in.now_us - loss_ref_us) * 1e-6 : 0.0;
  if (!(since_wp_s > cfg_.vision_loss_timeout_s * (vision_strikes_ + 1))) return false;
  ++vision_strikes_;
  emit(kEvVisionLost, 2, "no waypoint for %.1f s (strike %u)", since_wp_s, vision_strikes_);
  if (vision_strikes_ >= 2) {
    finish(Outcome::kAborted);
    abort_climb(in, "vision lost");
    return true;
  }
  // Vision needs a moving camera (baseline): fly to a fresh vantage point where the target
  // was last seen (the mission may change how: a ring, a back-off from the wall).
  active_->on_vision_loss(in);
  next_vantage(in);
  return true;
}

void MissionCore::run_refinement(const AutonomyInput& in) {
  if (new_waypoint_) {
    vision_strikes_ = 0;
    if (stats_.converged(cfg_.refine)) {
      for (int i = 0; i < 3; ++i) final_m_[i] = stats_.mean()[i];
      active_->final_estimate(final_m_);
      have_final_ = true;
      emit(kEvEstimate, 1, "estimate stable n=%u: %.3f %.3f %.3f", stats_.n(), final_m_[0], final_m_[1], final_m_[2]);
      active_->begin_approach(in);
      return;
    }
  }
  if (mode_time_s(in) > cfg_.refinement_timeout_s) {
    emit(kEvTimeout, 2, "refinement timeout (n=%u)", stats_.n());
    finish(Outcome::kTimeout);
    set_sp(in.position_m[0], in.position_m[1], std::fmax(in.position_m[2], cfg_.safe_alt_m), out_.yaw_rad);
    enter(Mode::kAbort, in, "refinement timeout");
    return;
  }
  if (vision_lost(in)) return;
  active_->fly_leg(in);
  const bool ramped = active_->ramped_legs();
  if (!vantage_arrived_ && arrived(in, cfg_.arrive_tol_m) && (!ramped || hdist(out_.setpoint_m, vantage_m_) < 1e-6)) {
    vantage_arrived_ = true;
    vantage_arrive_us_ = in.now_us;
  }
  if (vantage_arrived_ && static_cast<double>(in.now_us - vantage_arrive_us_) * 1e-6 >= cfg_.refine_dwell_s) {
    next_vantage(in);
  }
}

void MissionCore::run_abort(const AutonomyInput& in) {
  if (arrived(in, cfg_.arrive_tol_m) || mode_time_s(in) > cfg_.abort_timeout_s) hold_here(in, "abort climb complete");
}

void MissionCore::run_land_here(const AutonomyInput& in) {
  // Keep the setpoint a bounded distance below the vehicle so contact stops it there.
  const double z = out_.setpoint_m[2] - cfg_.v_des_mps * tick_dt_s(in);
  out_.setpoint_m[2] = std::fmax(z, in.position_m[2] - 0.5);
  out_.max_speed_z_mps = cfg_.v_des_mps;
}

}  // namespace autonomy

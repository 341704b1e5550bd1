#include "state_machine.hpp"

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

namespace {
double hdist(const double a[3], const double b[3]) {
  const double dx = a[0] - b[0], dy = a[1] - b[1];
  return std::sqrt(dx * dx + dy * dy);
}
}  // namespace

void ScalarMedian::add(double v) {
  v_[n_ % kCap] = v;
  ++n_;
}

double ScalarMedian::median() const {
  const std::uint32_t m = n();
  if (m == 0) return 0.0;
  for (std::uint32_t i = 0; i < m; ++i) scratch_[i] = v_[i];
  double* mid = scratch_ + m / 2;
  std::nth_element(scratch_, mid, scratch_ + m);
  if (m % 2 == 1) return *mid;
  const double hi = *mid;
  const double lo = *std::max_element(scratch_, mid);
  return 0.5 * (lo + hi);
}

double ScalarMedian::mad() const {
  const std::uint32_t m = n();
  if (m == 0) return 0.0;
  const double med = median();  // fills scratch_ with a permutation of the samples
  for (std::uint32_t i = 0; i < m; ++i) scratch_[i] = std::fabs(v_[i] - med);
  double* mid = scratch_ + m / 2;
  std::nth_element(scratch_, mid, scratch_ + m);
  if (m % 2 == 1) return *mid;
  return 0.5 * (*std::max_element(scratch_, mid) + *mid);
}

StateMachine::StateMachine(const AutonomyConfig& cfg) { configure(cfg); }

void StateMachine::configure(const AutonomyConfig& cfg) {
  cfg_ = cfg;
  rng_.seed(cfg.rng_seed);
}

bool StateMachine::config_valid(const AutonomyConfig& c, const char** why) {
  const char* w = nullptr;
  if (c.takeoff_alt_m < 0.3 || c.takeoff_alt_m > 10) w = "takeoff_alt_m out of [0.3, 10]";
  else if (c.search_count < 1 || c.search_count > kMaxSearchPoints) w = "search pattern needs 1..16 points";
  else if (c.refine.n_min < 2) w = "n_min must be >= 2";
  else if (c.refine.eps_horz_m <= 0 || c.refine.eps_vert_m <= 0) w = "eps thresholds must be > 0";
  else if (c.refine.cutoff_m <= 0 || c.refine.min_sigma_m < 0 || c.refine.max_sigma_m < c.refine.min_sigma_m)
    w = "cutoff/sigma inconsistent";
  else if (c.refine.max_draws < 1 || c.refine.max_draws > 64) w = "max_draws out of [1, 64]";
  else if (c.max_per_vantage < 1) w = "max_per_vantage must be >= 1";
  else if (!(c.refine_speed_mps >= 0 && c.refine_speed_mps <= 2)) w = "refine_speed_mps out of [0, 2]";
  else if (!(c.landing_max_speed_mps >= 0) ||
           (c.landing_max_speed_mps > 0 && c.refine_speed_mps > 0 && c.landing_max_speed_mps <= c.refine_speed_mps))
    w = "landing_max_speed_mps must be 0 (off) or above refine_speed_mps";
  else if (c.v_des_mps <= 0 || c.v_des_mps > 1.0) w = "v_des_mps out of (0, 1]";
  else if (c.radial_tol_m <= 0) w = "radial_tol_m must be > 0";
  else if (c.drop_radial_tol_m <= 0 || c.drop_radial_tol_m > c.radial_tol_m)
    w = "drop_radial_tol_m must be in (0, radial_tol_m]";
  else if (c.drop_settle_s < 0) w = "drop_settle_s must be >= 0";
  else if (!(c.drop_relax_after_s >= 0) ||
           (c.drop_relax_after_s > 0 && (!(c.drop_gust_tol_m >= c.drop_radial_tol_m && c.drop_gust_tol_m <= c.radial_tol_m) ||
                                         !(c.drop_predict_s >= 0 && c.drop_predict_s <= 2) || c.drop_settle_s < 0.1)))
    w = "gust drop rule: drop_relax_after_s >= 0, drop_radial_tol_m <= drop_gust_tol_m <= radial_tol_m, "
        "drop_predict_s in [0, 2], drop_settle_s >= 0.1 s when relaxed";
  else if (c.threshold_height_m <= 0 || c.threshold_height_m >= c.refine_height_m)
    w = "threshold_height_m must be in (0, refine_height_m)";
  else if (c.drop_speed_mps < c.v_des_mps) w = "drop_speed_mps must be >= v_des_mps";
  else if (c.takeoff_timeout_s <= 0 || c.detection_timeout_s <= 0 || c.refinement_timeout_s <= 0 ||
           c.approach_timeout_s <= 0 || c.final_descent_timeout_s <= 0 || c.abort_timeout_s <= 0 ||
           c.ingress_timeout_s <= 0)
    w = "every phase timeout must be > 0";
  else if (c.pose_loss_timeout_s <= 0 || c.vision_loss_timeout_s <= 0) w = "loss timeouts must be > 0";
  else if (c.vehicle_width_m <= 0 || c.vehicle_height_m <= 0 || c.fit_margin_m < 0) w = "vehicle size invalid";
  else if (c.wall_standoff_m <= 0.3 || c.beyond_m <= 0 || c.transit_speed_mps <= 0) w = "ingress geometry invalid";
  else if (!(c.pass_hold_m >= 0 && c.pass_hold_m <= 1) || !(c.pass_tol_frac > 0 && c.pass_tol_frac <= 1) ||
           (c.pass_hold_m > 0 && c.wall_standoff_m < 0.5 * std::fmax(c.vehicle_width_m, c.vehicle_height_m) + c.pass_hold_m + 0.1))
    w = "ingress pass gate: pass_hold_m in [0, 1] and the hold point ahead of the standoff, pass_tol_frac in (0, 1]";
  else if (c.sweep_min_m < 0 || c.sweep_max_m < c.sweep_min_m || c.sweep_speed_mps <= 0 || c.sweep_speed_mps > 2)
    w = "ingress sweep invalid (0 <= sweep_min_m <= sweep_max_m, speed in (0, 2])";
  else if (!(c.ingress_max_dv_mps >= 0)) w = "ingress_max_dv_mps must be >= 0 (0: off)";
  else if (!(c.seed_ring_radius_m >= 0 && c.seed_ring_radius_m <= 0.5)) w = "seed_ring_radius_m must be in [0, 0.5] (0: off)";
  else if (!(c.search_speed_mps >= 0 && c.search_speed_mps <= 2)) w = "search_speed_mps out of [0, 2]";
  else if (!(c.ingress_max_range_m >= 0 && c.ingress_max_range_m <= 50)) w = "ingress_max_range_m out of [0, 50]";
  else if (!(c.view_tan_half_w > 0.05 && c.view_tan_half_w < 5 && c.view_tan_half_h > 0.05 && c.view_tan_half_h < 5) ||
           c.view_margin_m < 0)
    w = "ingress view geometry invalid";
  if (why) *why = w;
  return w == nullptr;
}

void StateMachine::emit(std::uint16_t id, std::uint8_t sev, const char* fmt, ...) {
  if (ev_count_ >= kEventQueue) {
    ++ev_dropped_;
    return;
  }
  AutonomyEvent& e = ev_[(ev_head_ + ev_count_) % kEventQueue];
  e.id = id;
  e.severity = sev;
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(e.text, sizeof(e.text), fmt, ap);
  va_end(ap);
  if (n < 0) e.text[0] = '\0';
  ++ev_count_;
}

bool StateMachine::pop_event(AutonomyEvent& e) {
  if (ev_count_ == 0) return false;
  e = ev_[ev_head_];
  ev_head_ = (ev_head_ + 1) % kEventQueue;
  --ev_count_;
  return true;
}

void StateMachine::finish(Outcome o) {
  outcome_ = o;
  emit(kEvOutcome, o == Outcome::kLanded || o == Outcome::kPassed ? 1 : 2, "outcome %s", to_string(o));
}

void StateMachine::enter(Mode m, const AutonomyInput& in, const char* why) {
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

double StateMachine::mode_time_s(const AutonomyInput& in) const {
  return in.now_us > mode_entry_us_ ? static_cast<double>(in.now_us - mode_entry_us_) * 1e-6 : 0.0;
}

bool StateMachine::arrived(const AutonomyInput& in, double tol_m) const {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double d = in.position_m[i] - out_.setpoint_m[i];
    d2 += d * d;
  }
  return std::sqrt(d2) <= tol_m;
}

void StateMachine::set_sp(double x, double y, double z, double yaw) {
  out_.setpoint_m[0] = x;
  out_.setpoint_m[1] = y;
  out_.setpoint_m[2] = z;
  out_.yaw_rad = yaw;
}

bool StateMachine::airborne() const {
  return !(out_.mode == Mode::kIdle || out_.mode == Mode::kMotorsOff || out_.mode == Mode::kTouchdown);
}

bool StateMachine::final_estimate(double o[3]) const {
  if (!have_final_) return false;
  for (int i = 0; i < 3; ++i) o[i] = final_m_[i];
  return true;
}

bool StateMachine::command(Command c, const AutonomyInput& in) {
  const Mode m = out_.mode;
  switch (c) {
    case Command::kTakeoff:
      if ((m == Mode::kIdle || m == Mode::kMotorsOff) && in.pose_valid) {
        outcome_ = Outcome::kNone;
        have_final_ = false;
        stats_.reset();
        reset_landing_medians();
        set_sp(in.position_m[0], in.position_m[1], in.position_m[2] + cfg_.takeoff_alt_m, in.yaw_rad);
        enter(Mode::kTakeoff, in, "takeoff command");
        return true;
      }
      break;
    case Command::kStart:
      if (m == Mode::kHold && in.pose_valid && outcome_ != Outcome::kPassed) {
        stats_.reset();
        reset_landing_medians();
        width_.reset();
        height_.reset();
        width_med_.reset();
        height_med_.reset();
        reset_ingress_edges();
        sweep_side_ = 1.0;
        seed_only_ = false;
        hop_until_us_ = 0;
        ring_idx_ = kSeedRingPoints;
        reset_platform_yaw();
        standoff_m_ = cfg_.wall_standoff_m;
        backoff_m_ = 0;
        have_final_ = false;
        outcome_ = Outcome::kNone;
        search_idx_ = 0;
        set_sp(cfg_.search_m[0][0], cfg_.search_m[0][1], cfg_.search_m[0][2],
               cfg_.mission == Mission::kIngress ? cfg_.ingress_yaw_rad : cfg_.search_yaw_rad);
        // A search flown at a set speed starts at the vehicle (run_detection moves it on).
        if (ramped_search()) set_sp(in.position_m[0], in.position_m[1], in.position_m[2], cfg_.ingress_yaw_rad);
        enter(Mode::kDetection, in, "start command");
        return true;
      }
      break;
    case Command::kAbort:
      if (airborne() && m != Mode::kAbort && m != Mode::kEmergencyLand) {
        finish(Outcome::kAborted);
        const double z = std::fmax(in.position_m[2] + cfg_.abort_climb_m, cfg_.safe_alt_m);
        set_sp(in.position_m[0], in.position_m[1], z, out_.yaw_rad);
        enter(Mode::kAbort, in, "operator abort");
        return true;
      }
      break;
    case Command::kHold:
      if (airborne() && m != Mode::kEmergencyLand && in.pose_valid) {
        set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
        enter(Mode::kHold, in, "operator hold");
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

void StateMachine::reset_counters() {
  waypoints_ignored_ = waypoints_unsteady_ = waypoints_out_of_range_ = waypoints_aside_ = waypoints_fast_ = 0;
  waypoints_too_old_ = waypoints_no_size_ = waypoints_vantage_full_ = 0;
  ev_dropped_ = 0;
}

void StateMachine::on_waypoint(const VisionWaypoint& w, std::uint64_t now_us) {
  const Mode m = out_.mode;
  if (m != Mode::kDetection && m != Mode::kRefinement) {
    ++waypoints_ignored_;  // estimate is frozen outside detection/refinement
    return;
  }
  const double age_s = now_us > w.time_us ? static_cast<double>(now_us - w.time_us) * 1e-6 : 0.0;
  if (age_s > cfg_.waypoint_max_age_s) {
    ++waypoints_ignored_;
    ++waypoints_too_old_;
    emit(kEvWaypointRejected, 0, "waypoint too old (%.2f s)", age_s);
    return;
  }
  if (cfg_.mission == Mission::kIngress && !w.has_size) {
    ++waypoints_ignored_;
    ++waypoints_no_size_;
    if (m == Mode::kRefinement) last_waypoint_us_ = now_us;  // vision sees the opening: alive
    return;
  }
  if (cfg_.mission == Mission::kIngress && !ingress_in_range(w)) {
    ++waypoints_ignored_;
    ++waypoints_out_of_range_;
    emit(kEvWaypointRejected, 1, "opening waypoint not on a wall in range (%.2f %.2f %.2f)", w.position_m[0],
         w.position_m[1], w.position_m[2]);
    return;
  }
  // A pose-latency error in the pair's baseline is latency x velocity change: depth scale,
  // the platform height and, from aside, the aim point. Landing has its own threshold.
  const double max_dv_mps = cfg_.mission == Mission::kIngress ? cfg_.ingress_max_dv_mps : cfg_.landing_max_dv_mps;
  if (max_dv_mps > 0 && !steady_pair(w, max_dv_mps)) {
    ++waypoints_ignored_;
    ++waypoints_unsteady_;
    if (m == Mode::kRefinement) last_waypoint_us_ = now_us;  // vision sees the opening: alive
    return;
  }
  if (cfg_.mission == Mission::kLanding && m == Mode::kRefinement && cfg_.landing_max_speed_mps > 0 &&
      !slow_pair(w, cfg_.landing_max_speed_mps)) {
    ++waypoints_ignored_;
    ++waypoints_fast_;
    last_waypoint_us_ = now_us;  // vision sees the platform: alive
    return;
  }
  if (cfg_.mission == Mission::kLanding && m == Mode::kRefinement && seen_from_aside(w)) {
    ++waypoints_ignored_;
    ++waypoints_aside_;
    last_waypoint_us_ = now_us;  // vision sees the platform: alive
    return;
  }
  if (m == Mode::kRefinement && vantage_taken_ >= cfg_.max_per_vantage) {
    ++waypoints_ignored_;  // enough from this viewpoint; wait for the next vantage point
    ++waypoints_vantage_full_;
    last_waypoint_us_ = now_us;  // vision is alive: not a vision loss
    return;
  }
  if (seed_only_ && m == Mode::kRefinement) {
    stats_.reset();  // the first near view: the search line's views only seeded the vantage point
    reset_landing_medians();
    reset_platform_yaw();
    seed_only_ = false;
    if (ring_idx_ < kSeedRingPoints) {  // the seed ring found the top: back to draws and the usual loss clock
      ring_idx_ = kSeedRingPoints;
      hop_until_us_ = 0;
    }
  }
  if (!stats_.add(w.position_m, cfg_.refine)) {
    emit(kEvWaypointRejected, 0, "waypoint gated out (%.2f %.2f %.2f)", w.position_m[0], w.position_m[1],
         w.position_m[2]);
    return;
  }
  if (cfg_.mission == Mission::kLanding) {
    x_med_.add(w.position_m[0]);
    y_med_.add(w.position_m[1]);
    z_med_.add(w.position_m[2]);
  }
  if (w.has_platform_yaw && std::isfinite(w.platform_yaw_rad)) {
    yaw4_c_ += std::cos(4.0 * w.platform_yaw_rad);
    yaw4_s_ += std::sin(4.0 * w.platform_yaw_rad);
    yaw4_[yaw_n_ % kYawCap] = std::remainder(4.0 * w.platform_yaw_rad, 2.0 * M_PI);
    ++yaw_n_;
  }
  if (w.has_size) {
    width_.add(w.width_m);
    height_.add(w.height_m);
    width_med_.add(w.width_m);
    height_med_.add(w.height_m);
    if (cfg_.mission == Mission::kIngress) add_ingress_edges(w);
  }
  last_waypoint_us_ = now_us;
  new_waypoint_ = true;
  ++vantage_taken_;
}

void StateMachine::record_position(const AutonomyInput& in) {
  if (pos_n_ > 0 && in.now_us <= pos_[(pos_head_ + kPosRing - 1) % kPosRing].t_us) return;  // one per time
  PosSample& s = pos_[pos_head_];
  s.t_us = in.now_us;
  for (int i = 0; i < 3; ++i) s.p_m[i] = in.position_m[i];
  pos_head_ = (pos_head_ + 1) % kPosRing;
  if (pos_n_ < kPosRing) ++pos_n_;
}

bool StateMachine::velocity_at(std::uint64_t t_us, double v[3]) const {
  // Central difference over +-kHalfUs (two ticks): one tick's difference carries the pose
  // noise twice over 50 ms (0.5 mm -> 14 mm/s), too much for a 0.05 m/s gate.
  constexpr std::uint64_t kHalfUs = 100000;
  const PosSample* a = nullptr;  // newest sample at or before t - h
  const PosSample* b = nullptr;  // oldest sample at or after t + h, else the newest one
  for (std::uint32_t k = 0; k < pos_n_; ++k) {  // bounded: the ring, oldest first
    const PosSample& s = pos_[(pos_head_ + kPosRing - pos_n_ + k) % kPosRing];
    if (s.t_us + kHalfUs <= t_us) a = &s;
    if (b == nullptr && s.t_us >= t_us + kHalfUs) b = &s;
  }
  if (b == nullptr && pos_n_ > 0) b = &pos_[(pos_head_ + kPosRing - 1) % kPosRing];
  // The newest position may predate a fresh frame's exposure by a tick: up to h is accepted.
  if (a == nullptr || b == nullptr || b->t_us + kHalfUs < t_us || b->t_us - a->t_us < kHalfUs) return false;
  const double dt_s = static_cast<double>(b->t_us - a->t_us) * 1e-6;
  for (int i = 0; i < 3; ++i) v[i] = (b->p_m[i] - a->p_m[i]) / dt_s;
  return true;
}

void StateMachine::add_ingress_edges(const VisionWaypoint& w) {
  const double c = std::cos(cfg_.ingress_yaw_rad), s = std::sin(cfg_.ingress_yaw_rad);
  const double along_m = -s * w.position_m[0] + c * w.position_m[1];  // wall tangent: heading + 90 deg
  edge_lo_.add(along_m - 0.5 * w.width_m);
  edge_hi_.add(along_m + 0.5 * w.width_m);
  edge_bottom_.add(w.position_m[2] - 0.5 * w.height_m);
  edge_top_.add(w.position_m[2] + 0.5 * w.height_m);
  depth_med_.add(c * w.position_m[0] + s * w.position_m[1]);
}

bool StateMachine::ingress_edge_centre(double out_m[3]) const {
  if (edge_lo_.n() == 0) return false;
  const double c = std::cos(cfg_.ingress_yaw_rad), s = std::sin(cfg_.ingress_yaw_rad);
  const double along_m = 0.5 * (edge_lo_.median() + edge_hi_.median()), depth_m = depth_med_.median();
  out_m[0] = c * depth_m - s * along_m;
  out_m[1] = s * depth_m + c * along_m;
  out_m[2] = 0.5 * (edge_bottom_.median() + edge_top_.median());
  return true;
}

double StateMachine::opening_width_m() const {
  if (cfg_.ingress_edge_median && edge_lo_.n() > 0) return edge_hi_.median() - edge_lo_.median();
  return width_med_.median();
}

double StateMachine::opening_height_m() const {
  if (cfg_.ingress_edge_median && edge_lo_.n() > 0) return edge_top_.median() - edge_bottom_.median();
  return height_med_.median();
}

bool StateMachine::ingress_in_range(const VisionWaypoint& w) const {
  if (!(cfg_.ingress_max_range_m > 0)) return true;
  if (pos_n_ == 0) return false;  // no vehicle position yet: nothing to measure the range from
  const PosSample& s = pos_[(pos_head_ + kPosRing - 1) % kPosRing];
  const double ahead_m = (w.position_m[0] - s.p_m[0]) * std::cos(cfg_.ingress_yaw_rad) +
                         (w.position_m[1] - s.p_m[1]) * std::sin(cfg_.ingress_yaw_rad);
  return ahead_m > 0 && ahead_m <= cfg_.ingress_max_range_m;
}

bool StateMachine::steady_pair(const VisionWaypoint& w, double max_dv_mps) const {
  double va[3], vb[3];
  if (w.ref_time_us == 0 || w.ref_time_us >= w.time_us || !velocity_at(w.ref_time_us, va) || !velocity_at(w.time_us, vb))
    return false;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += (vb[i] - va[i]) * (vb[i] - va[i]);
  return std::sqrt(d2) <= max_dv_mps;
}

bool StateMachine::slow_pair(const VisionWaypoint& w, double max_speed_mps) const {
  double va[3], vb[3];
  // An exposure outside the kept history has no known speed: not used.
  if (w.ref_time_us == 0 || !velocity_at(w.ref_time_us, va) || !velocity_at(w.time_us, vb)) return false;
  return std::hypot(va[0], va[1]) <= max_speed_mps && std::hypot(vb[0], vb[1]) <= max_speed_mps;
}

bool StateMachine::gear_yaw(double from_yaw_rad, double& out_rad) const {
  if (yaw_n_ == 0 || (!cfg_.gear_yaw_robust && std::hypot(yaw4_c_, yaw4_s_) < 1e-9)) return false;
  const double plat = 0.25 * (cfg_.gear_yaw_robust ? robust_yaw4() : std::atan2(yaw4_s_, yaw4_c_));
  // Nearest equivalent heading: the smallest turn, at most pi/4 either way.
  const double q = M_PI / 2;
  double d = std::fmod(plat - from_yaw_rad, q);
  if (d < -q / 2) d += q;
  if (d >= q / 2) d -= q;
  out_rad = from_yaw_rad + d;
  return true;
}

double StateMachine::robust_yaw4() const {
  const std::uint32_t n = yaw_n_ < kYawCap ? yaw_n_ : kYawCap;
  // Medoid: the sample with the least summed circular distance to the others (n <= 128, once
  // per approach).
  std::uint32_t best = 0;
  double best_cost = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    double cost = 0;
    for (std::uint32_t j = 0; j < n; ++j) cost += std::fabs(std::remainder(yaw4_[j] - yaw4_[i], 2.0 * M_PI));
    if (i == 0 || cost < best_cost) {
      best = i;
      best_cost = cost;
    }
  }
  const double m = yaw4_[best];
  double c = 0, s = 0;
  for (std::uint32_t j = 0; j < n; ++j) {
    const double d = std::remainder(yaw4_[j] - m, 2.0 * M_PI);
    if (std::fabs(d) <= kYawInlier4Rad) {
      c += std::cos(d);
      s += std::sin(d);
    }
  }
  return m + std::atan2(s, c);  // the medoid itself is an inlier: c >= 1
}

bool StateMachine::seen_from_aside(const VisionWaypoint& w) const {
  if (!(cfg_.max_view_offset_m > 0) || pos_n_ == 0) return false;
  const PosSample& s = pos_[(pos_head_ + kPosRing - 1) % kPosRing];
  // A cut view's waypoint lies between the platform and the camera (about half-way), so the
  // distance to it understates the offset: the running mean of near views is the better
  // reference once there is one.
  const bool have_mean = !seed_only_ && stats_.n() > 0;
  const auto offset_from = [&](const double p_m[3]) {
    return std::fmax(hdist(p_m, w.position_m), have_mean ? hdist(p_m, stats_.mean()) : 0.0);
  };
  return offset_from(s.p_m) > cfg_.max_view_offset_m;
}

bool StateMachine::check_pose(const AutonomyInput& in) {
  if (in.pose_valid) {
    if (pose_lost_) {
      pose_lost_ = false;
      if (out_.mode == Mode::kEmergencyLand) {
        set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
        enter(Mode::kHold, in, "pose regained");
      }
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

const AutonomyOutput& StateMachine::tick(const AutonomyInput& in) {
  const bool pose_ok = check_pose(in);
  if (pose_ok) record_position(in);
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
    case Mode::kApproach: run_approach(in); break;
    case Mode::kFinalDescent: run_final_descent(in); break;
    case Mode::kTouchdown: enter(Mode::kMotorsOff, in, "motors cut"); break;
    case Mode::kMotorsOff: break;
    case Mode::kAbort: run_abort(in); break;
    case Mode::kEmergencyLand: run_emergency(in); break;
    case Mode::kLandHere: run_land_here(in); break;
    case Mode::kIngressAlign: run_align(in); break;
    case Mode::kIngressTransit: run_transit(in); break;
    case Mode::kIngressDone: break;
  }
  last_tick_us_ = in.now_us;
  new_waypoint_ = false;
  return out_;
}

void StateMachine::run_takeoff(const AutonomyInput& in) {
  if (arrived(in, cfg_.arrive_tol_m)) {
    enter(Mode::kHold, in, "takeoff complete");
  } else if (mode_time_s(in) > cfg_.takeoff_timeout_s) {
    emit(kEvTimeout, 2, "takeoff timeout");
    set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
    enter(Mode::kHold, in, "takeoff timeout");
  }
}

void StateMachine::run_detection(const AutonomyInput& in) {
  if (stats_.n() >= 1) {
    emit(kEvEstimate, 1, "first waypoint %.3f %.3f %.3f", stats_.mean()[0], stats_.mean()[1], stats_.mean()[2]);
    seed_only_ = cfg_.mission == Mission::kLanding && cfg_.max_view_offset_m > 0;
    seed_from_m_[0] = in.position_m[0];
    seed_from_m_[1] = in.position_m[1];
    ring_idx_ = kSeedRingPoints;
    vision_strikes_ = 0;
    enter(Mode::kRefinement, in, "target detected");
    next_vantage(in);
    return;
  }
  if (mode_time_s(in) > cfg_.detection_timeout_s) {
    emit(kEvTimeout, 2, "detection timeout after %.1f s: no target", mode_time_s(in));
    finish(Outcome::kNoTarget);
    set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
    enter(Mode::kHold, in, "no target");
    return;
  }
  if (ramped_search()) {
    // The vehicle trails the moving setpoint by less than arrive_tol_m, so a search point is
    // reached only when the setpoint is on it and the vehicle has caught up.
    double sp[3] = {out_.setpoint_m[0], out_.setpoint_m[1], out_.setpoint_m[2]};
    const bool at_point = step_toward(sp, cfg_.search_m[search_idx_], tick_step_m(in, cfg_.search_speed_mps));
    set_sp(sp[0], sp[1], sp[2], out_.yaw_rad);
    if (at_point && arrived(in, cfg_.arrive_tol_m)) search_idx_ = (search_idx_ + 1) % cfg_.search_count;
    return;
  }
  if (arrived(in, cfg_.arrive_tol_m)) {
    search_idx_ = (search_idx_ + 1) % cfg_.search_count;
    const double* p = cfg_.search_m[search_idx_];
    set_sp(p[0], p[1], p[2], out_.yaw_rad);
  }
}

void StateMachine::next_vantage(const AutonomyInput& in) {
  const double* mu = stats_.mean();
  std::uint32_t discarded = 0;
  if (cfg_.mission == Mission::kLanding) {
    double xy[2];
    if (!next_ring_point(xy)) {
      discarded = draw_vantage_xy(stats_, cfg_.refine, rng_, xy);
    }
    if (cfg_.refine_speed_mps > 0) {
      vantage_m_[0] = xy[0];
      vantage_m_[1] = xy[1];
      vantage_m_[2] = mu[2] + cfg_.refine_height_m;
      // Legs join end to end at constant speed; from detection (a search point far ahead) or
      // far off after a vision loss, the leg starts at the vehicle instead.
      if (out_.mode != Mode::kRefinement || !arrived(in, cfg_.arrive_tol_m)) {
        set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
      }
    } else {
      set_sp(xy[0], xy[1], mu[2] + cfg_.refine_height_m, out_.yaw_rad);
    }
  } else {
    // Along the wall: tangent is the heading rotated +90 deg; stand off along the normal.
    const double c = std::cos(cfg_.ingress_yaw_rad), s = std::sin(cfg_.ingress_yaw_rad);
    const double tx = -s, ty = c;
    const double var_t = stats_.cov(0, 0) * tx * tx + 2 * stats_.cov(0, 1) * tx * ty + stats_.cov(1, 1) * ty * ty;
    // The draw sets the leg's length; the side alternates so the camera keeps crossing in
    // front of the opening (a steady baseline across the forward camera's axis), and the cap
    // keeps the opening and the wall around it in view.
    const double o_draw = draw_vantage_along(var_t, cfg_.refine, rng_, &discarded);
    const double cap_m = sweep_cap_m();
    const double o = sweep_side_ * std::clamp(std::fabs(o_draw), std::fmin(cfg_.sweep_min_m, cap_m), cap_m);
    sweep_side_ = -sweep_side_;
    vantage_m_[0] = mu[0] - c * standoff_m_ + o * tx;
    vantage_m_[1] = mu[1] - s * standoff_m_ + o * ty;
    vantage_m_[2] = mu[2];
    // Legs join end to end: the setpoint ramps on from where it is (ramp_to_vantage) while the
    // vehicle is within arrive_tol_m of it, else (from far off) from the vehicle. Restarting
    // every leg at the vehicle, which trails the setpoint and rises 5-12 cm at each reversal,
    // carried its height error into every leg: 60 cm seed 29 run0 swept 6-15 cm above the
    // opening's centre, the bottom edges of those views read 20-170 mm inside and the measured
    // height was 0.550 m (true 0.600).
    if (!arrived(in, cfg_.arrive_tol_m)) set_sp(in.position_m[0], in.position_m[1], in.position_m[2], cfg_.ingress_yaw_rad);
    // A leg mostly along the camera's axis (the one from the search line, the back-off after a
    // loss) gives vision no reference: its baseline must be across the axis (vision's
    // ingress.max_axial_baseline_ratio 0.5). From the search line that is 1.1-1.4 m, 4.5-6 s at
    // sweep_speed_mps, and the loss declared on arrival backed the vehicle off just as the
    // opening came back (60 cm seed 29 runs 8 and 12). The vision-loss clock starts at such a
    // leg's planned end (bounded by the leg; refinement_timeout_s still runs). Sweep legs along
    // the wall leave it alone, so a loss while sweeping is still seen.
    const double* from_m = out_.setpoint_m;  // the leg's start
    const double dx = vantage_m_[0] - from_m[0], dy = vantage_m_[1] - from_m[1];
    const double axial_m = std::fabs(dx * c + dy * s);
    const double across_m = std::hypot(-dx * s + dy * c, vantage_m_[2] - from_m[2]);
    if (axial_m > kBlindLegAxialRatio * across_m) {
      const double leg_m = std::hypot(axial_m, across_m);
      hop_until_us_ = in.now_us + static_cast<std::uint64_t>(std::fmin(leg_m / cfg_.sweep_speed_mps, 60.0) * 1e6);
    }
  }
  vantage_arrived_ = false;
  vantage_taken_ = 0;
  if (discarded > 0) emit(kEvEstimate, 0, "vantage draw: %u discarded past cutoff", discarded);
}

void StateMachine::run_refinement(const AutonomyInput& in) {
  if (new_waypoint_) {
    vision_strikes_ = 0;
    if (stats_.converged(cfg_.refine)) {
      for (int i = 0; i < 3; ++i) final_m_[i] = stats_.mean()[i];
      // Height: the median. A few waypoints from a pair whose pose-derived baseline is off
      // (pose latency x velocity change) are 5-10 cm off in depth; campaign 30 at 6a5e3fa:
      // median p95 4.5 mm against the mean's 34 mm. Laterally the mean stays (the paper's).
      if (cfg_.mission == Mission::kLanding && z_med_.n() > 0) final_m_[2] = z_med_.median();
      // Laterally too with median_xy: campaign 20 (seeds 5, 7) with constant-speed legs, per
      // waypoint p50 5 mm / p95 65 mm; the mean's p95 14-22 mm, the median's 9-10 mm.
      if (cfg_.mission == Mission::kLanding && cfg_.median_xy && x_med_.n() > 0) {
        final_m_[0] = x_med_.median();
        final_m_[1] = y_med_.median();
      }
      if (cfg_.mission == Mission::kIngress && cfg_.ingress_edge_median) (void)ingress_edge_centre(final_m_);
      have_final_ = true;
      emit(kEvEstimate, 1, "estimate stable n=%u: %.3f %.3f %.3f", stats_.n(), final_m_[0], final_m_[1], final_m_[2]);
      begin_approach(in);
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
  const std::uint64_t loss_ref_us = std::max(last_waypoint_us_, hop_until_us_);
  const double since_wp_s = in.now_us > loss_ref_us ? static_cast<double>(in.now_us - loss_ref_us) * 1e-6 : 0.0;
  if (since_wp_s > cfg_.vision_loss_timeout_s * (vision_strikes_ + 1)) {
    ++vision_strikes_;
    emit(kEvVisionLost, 2, "no waypoint for %.1f s (strike %u)", since_wp_s, vision_strikes_);
    if (vision_strikes_ >= 2) {
      finish(Outcome::kAborted);
      set_sp(in.position_m[0], in.position_m[1], std::fmax(in.position_m[2] + cfg_.abort_climb_m, cfg_.safe_alt_m),
             out_.yaw_rad);
      enter(Mode::kAbort, in, "vision lost");
      return;
    }
    // Vision needs a moving camera (baseline): fly to a fresh vantage point around the
    // running mean, where the target was last seen. Ingress also backs off from the wall.
    if (cfg_.mission == Mission::kIngress) backoff_m_ = std::fmin(backoff_m_ + kVisionLossBackoffM, cfg_.wall_standoff_m);
    if (cfg_.mission == Mission::kLanding && start_seed_ring(in)) {
      emit(kEvEstimate, 1, "seed ring: %u points at %.2f m around the seed", kSeedRingPoints, cfg_.seed_ring_radius_m);
    }
    next_vantage(in);
    return;
  }
  if (cfg_.mission == Mission::kIngress) ramp_to_vantage(in, cfg_.sweep_speed_mps, cfg_.ingress_yaw_rad);
  else if (ramped_legs()) ramp_to_vantage(in, cfg_.refine_speed_mps, out_.yaw_rad);
  if (!vantage_arrived_ && arrived(in, cfg_.arrive_tol_m) &&
      (!ramped_legs() || hdist(out_.setpoint_m, vantage_m_) < 1e-6)) {
    vantage_arrived_ = true;
    vantage_arrive_us_ = in.now_us;
  }
  if (vantage_arrived_ && static_cast<double>(in.now_us - vantage_arrive_us_) * 1e-6 >= cfg_.refine_dwell_s) {
    next_vantage(in);
  }
}

bool StateMachine::start_seed_ring(const AutonomyInput& in) {
  if (!seed_only_ || !(cfg_.seed_ring_radius_m > 0) || ring_idx_ < kSeedRingPoints) return false;
  const double* mu = stats_.mean();
  const double dx = mu[0] - seed_from_m_[0], dy = mu[1] - seed_from_m_[1];
  ring_start_rad_ = std::hypot(dx, dy) > 1e-6 ? std::atan2(dy, dx) : 0.0;
  ring_idx_ = 0;
  // The second loss is not declared before the ring is flown: its legs (the first from the
  // vehicle, then the ring's chords) plus one loss timeout. Bounded by the ring's size.
  if (cfg_.refine_speed_mps > 0) {
    const double r_m = cfg_.seed_ring_radius_m;
    const double chord_m = 2.0 * r_m * std::sin(M_PI / kSeedRingPoints);
    const double ring_m = hdist(in.position_m, mu) + r_m + (kSeedRingPoints - 1) * chord_m;
    const double ring_s = std::fmin(ring_m / cfg_.refine_speed_mps, 60.0);
    const std::uint64_t until_us = in.now_us + static_cast<std::uint64_t>(ring_s * 1e6);
    const std::uint64_t loss_us = static_cast<std::uint64_t>(cfg_.vision_loss_timeout_s * 1e6);
    // Strike 2 fires vision_loss_timeout_s x 2 after the loss reference: one timeout after the ring.
    if (until_us > loss_us) hop_until_us_ = std::max(hop_until_us_, until_us - loss_us);
  }
  return true;
}

bool StateMachine::next_ring_point(double xy[2]) {
  if (!seed_only_ || ring_idx_ >= kSeedRingPoints) return false;
  const double a = ring_start_rad_ + 2.0 * M_PI * ring_idx_ / kSeedRingPoints;
  xy[0] = stats_.mean()[0] + cfg_.seed_ring_radius_m * std::cos(a);
  xy[1] = stats_.mean()[1] + cfg_.seed_ring_radius_m * std::sin(a);
  ++ring_idx_;
  return true;
}

double StateMachine::sweep_cap_m() {
  // Until a size is measured, assume the opening just fills the configured sweep.
  const double w_m = width_med_.n() > 0 ? opening_width_m() : 0.0;
  const double h_m = height_med_.n() > 0 ? opening_height_m() : 0.0;
  const double need_w = (0.5 * w_m + cfg_.view_margin_m + cfg_.sweep_min_m) / cfg_.view_tan_half_w;
  const double need_h = std::fmax((0.5 * h_m + cfg_.view_margin_m) / cfg_.view_tan_half_h,
                                  0.5 * h_m / (kMaxViewFill * cfg_.view_tan_half_h));
  // Bounded: a bad size cannot send the vehicle far from the wall (at most twice the table's).
  standoff_m_ = std::fmin(std::fmax(cfg_.wall_standoff_m + backoff_m_, std::fmax(need_w, need_h)), 2.0 * cfg_.wall_standoff_m);
  const double cap_m = standoff_m_ * cfg_.view_tan_half_w - 0.5 * w_m - cfg_.view_margin_m;
  return std::clamp(cap_m, 0.0, cfg_.sweep_max_m);
}

double StateMachine::tick_step_m(const AutonomyInput& in, double speed_mps) const {
  const double dt_s = in.now_us > last_tick_us_ ? static_cast<double>(in.now_us - last_tick_us_) * 1e-6 : 0.0;
  return speed_mps * std::fmin(dt_s, 0.2);  // a late tick does not jump
}

void StateMachine::ramp_to_vantage(const AutonomyInput& in, double speed_mps, double yaw_rad) {
  double sp[3] = {out_.setpoint_m[0], out_.setpoint_m[1], out_.setpoint_m[2]};
  (void)step_toward(sp, vantage_m_, tick_step_m(in, speed_mps));  // arrival is judged by the caller
  set_sp(sp[0], sp[1], sp[2], yaw_rad);
}

void StateMachine::begin_approach(const AutonomyInput& in) {
  if (cfg_.mission == Mission::kLanding) {
    drop_ok_ = false;
    at_threshold_ = false;
    approach_yaw_rad_ = out_.yaw_rad;
    double gy = 0;
    if (cfg_.align_gear_yaw && gear_yaw(out_.yaw_rad, gy)) {
      approach_yaw_rad_ = gy;
      emit(kEvEstimate, 1, "platform yaw: gear squared at %.1f deg (%u views)", gy * 180.0 / M_PI, yaw_n_);
    }
    set_sp(final_m_[0], final_m_[1], in.position_m[2], approach_yaw_rad_);
    enter(Mode::kApproach, in, "estimate stable");
    return;
  }
  const double need_w = cfg_.vehicle_width_m + 2 * cfg_.fit_margin_m;
  const double need_h = cfg_.vehicle_height_m + 2 * cfg_.fit_margin_m;
  const double w_m = opening_width_m(), h_m = opening_height_m();
  if (width_med_.n() == 0 || w_m < need_w || h_m < need_h) {
    emit(kEvNoFit, 2, "opening %.3f x %.3f m (%u views, spread %.3f %.3f) < needed %.3f x %.3f m", w_m, h_m,
         width_med_.n(), width_med_.mad(), height_med_.mad(), need_w, need_h);
    finish(Outcome::kRefused);
    set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
    enter(Mode::kHold, in, "opening too small");
    return;
  }
  const double c = std::cos(cfg_.ingress_yaw_rad), s = std::sin(cfg_.ingress_yaw_rad);
  set_sp(final_m_[0] - c * standoff_m_, final_m_[1] - s * standoff_m_, final_m_[2], cfg_.ingress_yaw_rad);
  enter(Mode::kIngressAlign, in, "estimate stable, opening fits");
}

void StateMachine::run_approach(const AutonomyInput& in) {
  if (mode_time_s(in) > cfg_.approach_timeout_s) {
    emit(kEvTimeout, 2, "approach timeout");
    finish(Outcome::kTimeout);
    set_sp(in.position_m[0], in.position_m[1], std::fmax(in.position_m[2] + cfg_.abort_climb_m, cfg_.safe_alt_m),
           out_.yaw_rad);
    enter(Mode::kAbort, in, "approach timeout");
    return;
  }
  const double dt_s = in.now_us > last_tick_us_ ? static_cast<double>(in.now_us - last_tick_us_) * 1e-6 : 0.0;
  const double e_r = hdist(in.position_m, final_m_);
  const double floor_z = final_m_[2] + cfg_.threshold_height_m;
  if (e_r <= cfg_.radial_tol_m && out_.setpoint_m[2] > floor_z) {
    // Descend only inside the radial tolerance (the paper's prescribed volume).
    out_.setpoint_m[2] = std::fmax(out_.setpoint_m[2] - cfg_.v_des_mps * dt_s, floor_z);
  }
  out_.max_speed_z_mps = cfg_.v_des_mps;
  // The drop is short (~0.2 s) and cannot correct laterally: start it only from a settled hover.
  if (e_r > cfg_.drop_radial_tol_m) {
    drop_ok_ = false;
  } else if (!drop_ok_) {
    drop_ok_ = true;
    drop_ok_since_us_ = in.now_us;
  }
  // Yaw error wrapped to (-pi, pi]: the drop also waits for the gear to be squared.
  const double yaw_err = std::remainder(in.yaw_rad - approach_yaw_rad_, 2.0 * M_PI);
  const bool yaw_ok = !cfg_.align_gear_yaw || std::fabs(yaw_err) <= cfg_.yaw_tol_rad;
  const bool low_enough = in.position_m[2] - final_m_[2] <= cfg_.threshold_height_m + 0.02;
  if (low_enough && !at_threshold_) {
    at_threshold_ = true;
    at_threshold_since_us_ = in.now_us;
  }
  bool settled = yaw_ok && drop_ok_ && static_cast<double>(in.now_us - drop_ok_since_us_) * 1e-6 >= cfg_.drop_settle_s;
  // Bounded wait for the strict rule, then a gust lull will do (safe either way: the approach
  // timeout still aborts if neither comes).
  const bool relaxed = cfg_.drop_relax_after_s > 0 && at_threshold_ &&
                       static_cast<double>(in.now_us - at_threshold_since_us_) * 1e-6 >= cfg_.drop_relax_after_s;
  if (!settled && relaxed && yaw_ok && gust_lull(in)) {
    settled = true;
    emit(kEvEstimate, 1, "drop in a gust lull after %.1f s at the threshold height",
         static_cast<double>(in.now_us - at_threshold_since_us_) * 1e-6);
  }
  if (low_enough && settled) {
    set_sp(final_m_[0], final_m_[1], final_m_[2] - cfg_.drop_below_m, out_.yaw_rad);
    enter(Mode::kFinalDescent, in, "threshold height reached");
    out_.max_speed_z_mps = cfg_.drop_speed_mps;
  }
}

bool StateMachine::gust_lull(const AutonomyInput& in) const {
  // Mean horizontal offset over the last drop_settle_s (the ring holds 6.4 s at 20 Hz).
  const std::uint64_t window_us = static_cast<std::uint64_t>(cfg_.drop_settle_s * 1e6);
  double sx = 0, sy = 0;
  std::uint32_t n = 0;
  std::uint64_t oldest_us = in.now_us;
  for (std::uint32_t k = 0; k < pos_n_; ++k) {  // bounded: the ring
    const PosSample& s = pos_[(pos_head_ + kPosRing - 1 - k) % kPosRing];
    if (s.t_us + window_us < in.now_us) break;  // newest first: the rest is older
    sx += s.p_m[0] - final_m_[0];
    sy += s.p_m[1] - final_m_[1];
    oldest_us = s.t_us;
    ++n;
  }
  // The window must be covered (no averaging over a single sample after a gap).
  if (n < 2 || in.now_us - oldest_us + 60000 < window_us) return false;
  if (std::hypot(sx / n, sy / n) > cfg_.drop_radial_tol_m) return false;
  double v[3];
  if (!velocity_at(in.now_us, v)) return false;
  const double px = in.position_m[0] + v[0] * cfg_.drop_predict_s - final_m_[0];
  const double py = in.position_m[1] + v[1] * cfg_.drop_predict_s - final_m_[1];
  return std::hypot(px, py) <= cfg_.drop_gust_tol_m && hdist(in.position_m, final_m_) <= cfg_.drop_gust_tol_m;
}

void StateMachine::run_final_descent(const AutonomyInput& in) {
  out_.max_speed_z_mps = cfg_.drop_speed_mps;
  if (mode_time_s(in) > cfg_.final_descent_timeout_s) {
    emit(kEvTimeout, 3, "final descent timeout: no touchdown detected");
    finish(Outcome::kTimeout);
    set_sp(in.position_m[0], in.position_m[1], std::fmax(in.position_m[2] + cfg_.abort_climb_m, cfg_.safe_alt_m),
           out_.yaw_rad);
    enter(Mode::kAbort, in, "final descent timeout");
  }
}

void StateMachine::run_abort(const AutonomyInput& in) {
  if (arrived(in, cfg_.arrive_tol_m) || mode_time_s(in) > cfg_.abort_timeout_s) {
    set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
    enter(Mode::kHold, in, "abort climb complete");
  }
}

void StateMachine::run_emergency(const AutonomyInput& in) {
  // Nothing to steer: control flies level at reduced thrust; touchdown cuts the motors.
}

void StateMachine::run_land_here(const AutonomyInput& in) {
  const double dt_s = in.now_us > last_tick_us_ ? static_cast<double>(in.now_us - last_tick_us_) * 1e-6 : 0.0;
  // Keep the setpoint a bounded distance below the vehicle so contact stops it there.
  const double z = out_.setpoint_m[2] - cfg_.v_des_mps * dt_s;
  out_.setpoint_m[2] = std::fmax(z, in.position_m[2] - 0.5);
  out_.max_speed_z_mps = cfg_.v_des_mps;
}

void StateMachine::run_align(const AutonomyInput& in) {
  if (mode_time_s(in) > cfg_.ingress_timeout_s) {
    emit(kEvTimeout, 2, "ingress align timeout");
    finish(Outcome::kTimeout);
    set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
    enter(Mode::kHold, in, "align timeout");
    return;
  }
  if (arrived(in, cfg_.corridor_tol_m)) {
    transit_s_m_ = 0;
    pass_committed_ = false;
    pass_backoffs_ = 0;
    enter(Mode::kIngressTransit, in, "aligned with opening");
  }
}

double StateMachine::pass_margin_m(bool vertical) const {
  return vertical ? 0.5 * (opening_height_m() - cfg_.vehicle_height_m) : 0.5 * (opening_width_m() - cfg_.vehicle_width_m);
}

bool StateMachine::pass_gate(const AutonomyInput& in, double along_m, double cross_m, double vert_m) {
  const double r_m = vehicle_radius_m();
  const double hold_s_m = pass_hold_s_m();
  const double to_plane_m = standoff_m_ - along_m;               // centre before the wall plane
  if (pass_committed_ && to_plane_m <= r_m - kPassStopM) return true;  // in the plane: through, never stopping
  if (transit_s_m_ < hold_s_m) {
    // On the way to the hold point: the corridor rule (the carrot waits while far off the line).
    return std::fabs(cross_m) <= cfg_.corridor_tol_m && std::fabs(vert_m) <= cfg_.corridor_tol_m;
  }
  const double c = std::cos(cfg_.ingress_yaw_rad), s = std::sin(cfg_.ingress_yaw_rad);
  double v[3];
  const bool have_v = velocity_at(in.now_us, v);
  const double v_cross = have_v ? -v[0] * s + v[1] * c : 0.0, v_vert = have_v ? v[2] : 0.0;
  const double pc_m = cross_m + v_cross * kPassPredictS, pv_m = vert_m + v_vert * kPassPredictS;
  // ... and the drift until the carrot reaches the plane: a small offset swinging fast is the
  // middle of a sway, not a lull (gusty truth: with this term the offset 1 s after a commit at
  // tol 15 mm was p95 26 / max 30 mm, without it p95 31 / max 50 mm).
  const double t_plane_s = std::fmax(to_plane_m, 0.0) / cfg_.transit_speed_mps;
  const double qc_m = cross_m + v_cross * t_plane_s, qv_m = vert_m + v_vert * t_plane_s;
  const double m_w = pass_margin_m(false), m_h = pass_margin_m(true);
  if (!pass_committed_) {
    const double tol_w = std::fmin(cfg_.corridor_tol_m, cfg_.pass_tol_frac * m_w);
    const double tol_h = std::fmin(cfg_.corridor_tol_m, cfg_.pass_tol_frac * m_h);
    const bool at_hold = along_m >= hold_s_m - kPassAtHoldM;
    const bool lull = have_v && at_hold && std::fabs(cross_m) <= tol_w && std::fabs(pc_m) <= tol_w &&
                      std::fabs(qc_m) <= tol_w && std::fabs(vert_m) <= tol_h && std::fabs(pv_m) <= tol_h &&
                      std::fabs(qv_m) <= tol_h;
    if (!lull) return false;
    pass_committed_ = true;
    emit(kEvEstimate, 1, "pass committed: off %.3f %.3f m, at the plane %.3f %.3f (tol %.3f %.3f)", cross_m, vert_m,
         qc_m, qv_m, tol_w, tol_h);
    return true;
  }
  // Committed, and the vehicle can still stop short of the plane: off by the whole margin
  // (now or predicted) means contact at the plane, so back off to the hold point and wait.
  // (gusty seed 21 run6: committed 7 mm off, drifting 15 mm/s, then 36 mm off at the plane
  // with a 35 mm margin; the drift to the plane, 0.5 s out, said so at 0.19 m).
  if (std::fabs(cross_m) > m_w || std::fabs(pc_m) > m_w || std::fabs(qc_m) > m_w || std::fabs(vert_m) > m_h ||
      std::fabs(pv_m) > m_h || std::fabs(qv_m) > m_h) {
    pass_committed_ = false;
    ++pass_backoffs_;
    transit_s_m_ = hold_s_m;
    emit(kEvEstimate, 2, "pass backed off (%u): off %.3f %.3f m, at the plane %.3f %.3f, margin %.3f %.3f", pass_backoffs_,
         cross_m, vert_m, qc_m, qv_m, m_w, m_h);
    return false;
  }
  return true;
}

void StateMachine::run_transit(const AutonomyInput& in) {
  const double c = std::cos(cfg_.ingress_yaw_rad), s = std::sin(cfg_.ingress_yaw_rad);
  const double total_m = standoff_m_ + cfg_.beyond_m;
  // Cross-track error from the centre line through the opening.
  const double sx = final_m_[0] - c * standoff_m_, sy = final_m_[1] - s * standoff_m_;
  const double rx = in.position_m[0] - sx, ry = in.position_m[1] - sy;
  const double along = rx * c + ry * s;
  const double cross = -rx * s + ry * c;
  const double vert = in.position_m[2] - final_m_[2];
  // The timeout holds the vehicle where it is, so not while its body is in the wall plane.
  const double r_m = vehicle_radius_m();
  const bool in_plane = std::fabs(standoff_m_ - along) < r_m + 0.05;
  if (mode_time_s(in) > cfg_.ingress_timeout_s && (!in_plane || mode_time_s(in) > 2 * cfg_.ingress_timeout_s)) {
    emit(kEvTimeout, 2, "ingress transit timeout (%u back-offs, committed %d)", pass_backoffs_, pass_committed_ ? 1 : 0);
    finish(Outcome::kTimeout);
    set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out_.yaw_rad);
    enter(Mode::kHold, in, "transit timeout");
    return;
  }
  const double dt_s = in.now_us > last_tick_us_ ? static_cast<double>(in.now_us - last_tick_us_) * 1e-6 : 0.0;
  // Advance the carrot only while the gate allows (without the pass gate: inside the corridor)
  // and not too far ahead of the vehicle.
  const bool go = cfg_.pass_hold_m > 0
                      ? pass_gate(in, along, cross, vert)
                      : std::fabs(cross) <= cfg_.corridor_tol_m && std::fabs(vert) <= cfg_.corridor_tol_m;
  if (go && transit_s_m_ - along < 0.3) {
    transit_s_m_ = std::fmin(transit_s_m_ + cfg_.transit_speed_mps * dt_s, total_m);
  }
  // Not committed: the carrot waits at the hold point (a gust that pushes the vehicle past it
  // is pulled back, not taken as a commit).
  if (cfg_.pass_hold_m > 0 && !pass_committed_) transit_s_m_ = std::fmin(transit_s_m_, pass_hold_s_m());
  set_sp(sx + c * transit_s_m_, sy + s * transit_s_m_, final_m_[2], cfg_.ingress_yaw_rad);
  if (transit_s_m_ >= total_m && arrived(in, cfg_.arrive_tol_m)) {
    finish(Outcome::kPassed);
    enter(Mode::kIngressDone, in, "through the opening");
  }
}

}  // namespace autonomy

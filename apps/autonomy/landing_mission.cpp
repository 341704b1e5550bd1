#include "landing_mission.hpp"

#include <algorithm>
#include <cmath>

namespace autonomy {

const char* LandingMission::invalid(const LandingConfig& c, const CommonConfig& common) {
  // Only what relates keys to each other: each key's own range is its schema row's
  // (autonomy_params.hpp), checked when a table is loaded.
  if (c.landing_max_speed_mps > 0 && c.refine_speed_mps > 0 && c.landing_max_speed_mps <= c.refine_speed_mps)
    return "landing_max_speed_mps must be 0 (off) or above refine_speed_mps";
  if (c.drop_radial_tol_m > c.radial_tol_m) return "drop_radial_tol_m must be in (0, radial_tol_m]";
  if (c.drop_relax_after_s > 0 &&
      (!(c.drop_gust_tol_m >= c.drop_radial_tol_m && c.drop_gust_tol_m <= c.radial_tol_m) || c.drop_settle_s < 0.1))
    return "gust drop rule: drop_radial_tol_m <= drop_gust_tol_m <= radial_tol_m and drop_settle_s >= 0.1 s when "
           "drop_relax_after_s > 0";
  if (!threshold_below_refine(c)) return "threshold_height_m must be in (0, refine_height_m)";
  if (!drop_faster_than_descent(c, common)) return "drop_speed_mps must be >= v_des_mps";
  return nullptr;
}

void LandingMission::reset_medians() {
  z_med_.reset();
  x_med_.reset();
  y_med_.reset();
  taken_n_ = 0;
}

void LandingMission::on_takeoff() {
  reset_medians();
  top_size_.reset();
}

void LandingMission::on_start() {
  candidates_.reset();
  forget_target();
}

void LandingMission::forget_target() {
  reset_medians();
  top_size_.reset();
  yaw_.reset();
  chosen_ = -1;
  cut_views_ = 0;
  climb_scale_ = 1.0;
  size_wait_ = false;
  seed_only_ = false;
  ring_idx_ = kSeedRingPoints;
}

WaypointUse LandingMission::screen(const VisionWaypoint& w, Mode m) {
  const bool choosing = cfg_.choose_target && m == Mode::kDetection;
  // Every view's footprint teaches the top's size, whatever the waypoint's use (the fragment
  // gate and the gear-fit check read it: with both off the O(kCap^2) update is not paid per
  // view). Choosing a target, only views of the chosen top count.
  const bool sized = cfg_.max_fragment_bias_m > 0 || cfg_.gear_fit_margin_m > 0;
  const bool of_target = !choosing && (!cfg_.choose_target || of_chosen_top(w));
  if (sized && of_target) top_size_.add(w.footprint_long_m, w.footprint_short_m, w.time_us);
  if (of_target && m == Mode::kRefinement) cut_views_ = 0;  // the whole top was in this view
  // A pose-latency error in the pair's baseline is latency x velocity change: the platform
  // height and, from aside, the aim point.
  if (cfg_.landing_max_dv_mps > 0 && !steady_pair(history(), w, cfg_.landing_max_dv_mps)) return WaypointUse::kUnsteady;
  if (choosing) {
    // Every top any view shows is a candidate; a view of none starts one (min_join_m: a top
    // the gear can land on is at least the gear wide).
    if (w.platform_height_m >= cfg_.min_platform_height_m) (void)candidates_.add(w, cfg_.gear_width_m);
    return WaypointUse::kCandidate;
  }
  if (m != Mode::kRefinement) return WaypointUse::kUse;
  // Views taken while the vehicle is still fast (decelerating into a leg) are tilted.
  if (cfg_.landing_max_speed_mps > 0 && !slow_pair(history(), w, cfg_.landing_max_speed_mps)) return WaypointUse::kFast;
  if (seen_from_aside(w)) return WaypointUse::kAside;
  if (fragment(w.footprint_long_m, w.footprint_short_m)) return WaypointUse::kFragment;
  return WaypointUse::kUse;
}

bool LandingMission::fragment(double long_m, double short_m) const {
  if (!(cfg_.max_fragment_bias_m > 0) || !(long_m > 0) || !(short_m > 0)) return false;
  // An aim error costs only what the gear's margin to the top's edge can take: on a top much
  // wider than the gear, half that margin is allowed, never less than max_fragment_bias_m.
  double top_long_m = 0, top_short_m = 0;
  double limit_m = cfg_.max_fragment_bias_m;
  if (top_size_.size(top_long_m, top_short_m)) {
    limit_m = std::fmax(limit_m, 0.25 * (top_short_m - cfg_.gear_width_m));
  }
  return top_size_.fragment_bias_m(long_m, short_m) > limit_m;
}

void LandingMission::restart_estimate() {
  restart_stats();
  reset_medians();
  yaw_.reset();
}

bool LandingMission::drop_fragments() {
  std::uint32_t dropped = 0;
  for (std::uint32_t i = 0; i < taken_n_ && i < kTakenCap; ++i) {
    if (fragment(taken_long_m_[i], taken_short_m_[i])) ++dropped;
  }
  if (dropped == 0) return false;
  double top_long_m = 0, top_short_m = 0;
  top_size_.size(top_long_m, top_short_m);
  emit(kEvEstimate, 1, "estimate restarted: %u of %u waypoints saw part of the %.2f x %.2f m top", dropped, taken_n_,
       top_long_m, top_short_m);
  restart_estimate();
  return true;
}

void LandingMission::before_use(Mode m) {
  if (m != Mode::kRefinement) return;
  // Waypoints taken before the top's size was known may come from views of part of it.
  if (!seed_only_) {
    drop_fragments();
    return;
  }
  restart_estimate();  // the first near view: the search line's views only seeded the vantage point
  seed_only_ = false;
  if (ring_idx_ < kSeedRingPoints) {  // the seed ring found the top: back to draws and the usual loss clock
    ring_idx_ = kSeedRingPoints;
    hold_loss_clock_until(0);
  }
}

void LandingMission::on_used(const VisionWaypoint& w) {
  cut_views_ = 0;
  if (taken_n_ < kTakenCap) {
    taken_long_m_[taken_n_] = w.footprint_long_m;
    taken_short_m_[taken_n_] = w.footprint_short_m;
    ++taken_n_;
  }
  x_med_.add(w.position_m[0]);
  y_med_.add(w.position_m[1]);
  z_med_.add(w.position_m[2]);
  if (w.has_platform_yaw && std::isfinite(w.platform_yaw_rad)) yaw_.add(w.platform_yaw_rad);
}

bool LandingMission::seen_from_aside(const VisionWaypoint& w) const {
  // Where the vehicle was at the frame's exposure: a waypoint is as old as its frame.
  double p_m[3];
  if (!(cfg_.max_view_offset_m > 0) || !history().position_at(w.time_us, p_m)) return false;
  // A cut view's waypoint lies between the platform and the camera (about half-way), so the
  // distance to it understates the offset: the running mean of near views is the better
  // reference once there is one.
  const bool have_mean = !seed_only_ && stats().n() > 0;
  const double offset_m = std::fmax(hdist(p_m, w.position_m), have_mean ? hdist(p_m, stats().mean()) : 0.0);
  return offset_m > cfg_.max_view_offset_m;
}

void LandingMission::on_detected(const AutonomyInput& in) {
  // With the aside gate, the detection waypoints (seen from the search line) only seed the
  // first vantage point.
  seed_only_ = cfg_.max_view_offset_m > 0;
  seed_from_m_[0] = in.position_m[0];
  seed_from_m_[1] = in.position_m[1];
  ring_idx_ = kSeedRingPoints;
}

std::uint32_t LandingMission::plan_vantage(const AutonomyInput& in) {
  const double* mu = stats().mean();
  std::uint32_t discarded = 0;
  double xy[2];
  if (!next_ring_point(xy)) discarded = draw_vantage_xy(stats(), common().refine, rng(), xy);
  if (cfg_.refine_speed_mps > 0) {
    set_vantage(xy[0], xy[1], mu[2] + vantage_height_m());
    // Legs join end to end at constant speed; from detection (a search point far ahead) or
    // far off after a vision loss, the leg starts at the vehicle instead.
    if (mode() != Mode::kRefinement || !arrived(in, common().arrive_tol_m)) {
      set_sp(in.position_m[0], in.position_m[1], in.position_m[2], out().yaw_rad);
    }
  } else {
    set_sp(xy[0], xy[1], mu[2] + vantage_height_m(), out().yaw_rad);
  }
  return discarded;
}

void LandingMission::on_vision_loss(const AutonomyInput& in) {
  // A top larger than the view at this height shows no edge at all (no sighting either), and a
  // seed that is off leaves the top outside it: a higher vantage sees more of the ground.
  // Only while no near view has been taken: once the top was seen whole from a vantage point,
  // a loss is not the height's doing.
  if (cfg_.refine_view_fill > 0 && seed_only_ && vantage_height_m() < cfg_.refine_max_height_m) {
    const double before_m = vantage_height_m();
    climb_scale_ *= kLossClimbFactor;
    emit(kEvEstimate, 1, "vision lost: vantage %.2f -> %.2f m above the top", before_m, vantage_height_m());
  }
  if (start_seed_ring(in)) {
    emit(kEvEstimate, 1, "seed ring: %u points at %.2f m around the seed", kSeedRingPoints, cfg_.seed_ring_radius_m);
  }
}

bool LandingMission::start_seed_ring(const AutonomyInput& in) {
  // With only the seed (no near view accepted), draws that stay on the seed's far side can
  // keep the top cut by the frame border in every view. The ring starts beyond the seed as
  // seen from where it was taken (a cut view aims toward the camera) and goes round.
  if (!seed_only_ || !(cfg_.seed_ring_radius_m > 0) || ring_idx_ < kSeedRingPoints) return false;
  const double* mu = stats().mean();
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
    const std::uint64_t loss_us = static_cast<std::uint64_t>(common().vision_loss_timeout_s * 1e6);
    // Strike 2 fires vision_loss_timeout_s x 2 after the loss reference: one timeout after the ring.
    if (until_us > loss_us) hold_loss_clock_until(std::max(loss_clock_hold_us(), until_us - loss_us));
  }
  return true;
}

bool LandingMission::next_ring_point(double xy[2]) {
  if (!seed_only_ || ring_idx_ >= kSeedRingPoints) return false;
  const double a = ring_start_rad_ + 2.0 * M_PI * ring_idx_ / kSeedRingPoints;
  xy[0] = stats().mean()[0] + cfg_.seed_ring_radius_m * std::cos(a);
  xy[1] = stats().mean()[1] + cfg_.seed_ring_radius_m * std::sin(a);
  ++ring_idx_;
  return true;
}

void LandingMission::fly_leg(const AutonomyInput& in) {
  if (ramped_legs()) ramp_to_vantage(in, cfg_.refine_speed_mps, out().yaw_rad);
}

void LandingMission::final_estimate(double f[3]) const {
  // Height: the median (a pair whose pose-derived baseline is off puts a waypoint centimetres
  // off in depth). Laterally the mean stays (the paper's) unless median_xy.
  if (z_med_.n() > 0) f[2] = z_med_.median();
  if (cfg_.median_xy && x_med_.n() > 0) {
    f[0] = x_med_.median();
    f[1] = y_med_.median();
  }
}

bool LandingMission::of_chosen_top(const VisionWaypoint& w) const {
  const double* ref_m = (!seed_only_ && stats().n() > 0) ? stats().mean() : candidates_.position_m(chosen_);
  const double join_m = std::fmax(cfg_.gear_width_m, 0.5 * std::fmax(w.footprint_long_m, candidates_.long_m(chosen_)));
  return hdist(w.position_m, ref_m) <= join_m;
}

double LandingMission::vantage_height_m() const {
  if (!(cfg_.refine_view_fill > 0)) return cfg_.refine_height_m;
  // The top's size: what near views agree on, or the chosen candidate's largest view, the
  // larger (a view of part of the top reads it small; a top cut by the frame gives none).
  double long_m = 0, short_m = 0;
  if (!top_size_.size(long_m, short_m)) long_m = short_m = 0;
  const double r_top_m = 0.5 * std::fmax(std::hypot(long_m, short_m),
                                         std::hypot(candidates_.long_m(chosen_), candidates_.short_m(chosen_)));
  const double tan_half = std::fmin(cfg_.view_tan_half_w, cfg_.view_tan_half_h);
  const double fit_m = (cfg_.max_view_offset_m + r_top_m) / (cfg_.refine_view_fill * tan_half);
  return std::fmin(std::fmax(cfg_.refine_height_m, fit_m) * climb_scale_, cfg_.refine_max_height_m);
}

bool LandingMission::on_cut_view(const VisionWaypoint& w) {
  if (!(cfg_.refine_view_fill > 0)) return false;
  if (cfg_.choose_target && !of_chosen_top(w)) return false;  // part of another top
  // Once a near view saw the top whole, a cut one is the vantage point's offset, not the height.
  if (!seed_only_) return false;
  // Seen from aside the top is cut by the frame whatever the height; seen from over the
  // estimate (within max_view_offset_m) it is cut because it is too large for the height.
  double p_m[3];
  if (!history().position_at(w.time_us, p_m) || hdist(p_m, stats().mean()) > cfg_.max_view_offset_m) return false;
  // Only views from the vantage itself: not while the leg (or the last climb) is under way.
  if (std::fabs(p_m[2] - vantage_m()[2]) > common().arrive_tol_m || hdist(p_m, vantage_m()) > common().arrive_tol_m) {
    return true;
  }
  const double before_m = vantage_height_m();
  if (!(before_m < cfg_.refine_max_height_m)) return false;  // as high as it goes: the loss clock decides
  if (++cut_views_ < kCutViewsToClimb) return true;
  cut_views_ = 0;
  climb_scale_ *= kClimbFactor;
  const double* mu = stats().mean();
  if (cfg_.refine_speed_mps > 0) {
    const double* v = vantage_m();
    set_vantage(v[0], v[1], mu[2] + vantage_height_m());
  } else {
    set_sp(out().setpoint_m[0], out().setpoint_m[1], mu[2] + vantage_height_m(), out().yaw_rad);
  }
  emit(kEvEstimate, 1, "top cut by the frame: vantage %.2f -> %.2f m above it", before_m, vantage_height_m());
  return true;
}

void LandingMission::name_target(const double xy_m[2], bool clear) {
  named_ = !clear;
  if (named_) {
    named_xy_m_[0] = xy_m[0];
    named_xy_m_[1] = xy_m[1];
    emit(kEvTarget, 1, "operator names the target at %.2f %.2f", xy_m[0], xy_m[1]);
  } else {
    emit(kEvTarget, 1, "named target cleared: the choice rule picks");
  }
  chosen_ = -1;
}

bool LandingMission::choose_target(const AutonomyInput& in, bool lap_complete, double seed_m[3]) {
  (void)in;
  if (!cfg_.choose_target) return false;
  // A named top is taken on sight; the rule waits for the whole pattern.
  const int pick = named_ ? candidates_.nearest(named_xy_m_, cfg_.gear_width_m)
                   : lap_complete ? candidates_.choose(search_center_m(), min_top_short_m())
                                  : -1;
  if (pick < 0) return false;  // nothing seen (or every top refused): the search goes on
  if (pick != chosen_) {
    const double* p = candidates_.position_m(pick);
    const double* c = search_center_m();
    emit(kEvTarget, 1, "target %d of %u: %.2f %.2f, %.2f m from the search centre, top %.2f x %.2f m", pick,
         candidates_.count(), p[0], p[1], std::hypot(p[0] - c[0], p[1] - c[1]), candidates_.long_m(pick),
         candidates_.short_m(pick));
    chosen_ = pick;
  }
  for (int k = 0; k < 3; ++k) seed_m[k] = candidates_.position_m(pick)[k];
  return true;
}

bool LandingMission::gear_fits(const AutonomyInput& in) {
  if (!(cfg_.gear_fit_margin_m > 0)) return true;
  double top_long_m = 0, top_short_m = 0;
  if (!top_size_.size(top_long_m, top_short_m)) {
    // Refinement goes on (to its timeout at most) until views spread over time agree on a size.
    if (!size_wait_) emit(kEvTarget, 1, "stable estimate: waiting for the top's size (%u views)", top_size_.views());
    size_wait_ = true;
    return false;
  }
  if (top_short_m >= min_top_short_m()) return true;
  emit(kEvTarget, 2, "top refused: %.3f x %.3f m, the gear needs %.3f m across", top_long_m, top_short_m,
       min_top_short_m());
  if (cfg_.choose_target) {
    candidates_.refuse(chosen_);
    forget_target();
    resume_search(in, "top refused");
  } else {
    finish(Outcome::kRefused);
    hold_here(in, "top refused");
  }
  return false;
}

void LandingMission::begin_approach(const AutonomyInput& in) {
  if (!gear_fits(in)) return;
  size_wait_ = false;
  drop_ok_ = false;
  at_threshold_ = false;
  approach_yaw_rad_ = out().yaw_rad;
  double gy = 0;
  // The gear's square (feet at +-w, +-w in body x/y) squared to the top's sides leaves the
  // most room to each edge of a small top; the drop waits for the yaw (yaw_tol_rad).
  if (cfg_.align_gear_yaw && gear_yaw(out().yaw_rad, gy)) {
    approach_yaw_rad_ = gy;
    emit(kEvEstimate, 1, "platform yaw: gear squared at %.1f deg (%u views)", gy * 180.0 / M_PI, yaw_.n());
  }
  set_sp(final_m()[0], final_m()[1], in.position_m[2], approach_yaw_rad_);
  enter(Mode::kApproach, in, "estimate stable");
}

void LandingMission::run(const AutonomyInput& in) {
  if (mode() == Mode::kApproach) run_approach(in);
  else if (mode() == Mode::kFinalDescent) run_final_descent(in);
}

void LandingMission::run_approach(const AutonomyInput& in) {
  if (mode_time_s(in) > cfg_.approach_timeout_s) {
    phase_timeout(in, 2, "approach timeout", SafeResponse::kAbortClimb, "approach timeout");
    return;
  }
  const double* fin = final_m();
  const double dt_s = tick_dt_s(in);
  const double e_r = hdist(in.position_m, fin);
  const double floor_z = fin[2] + cfg_.threshold_height_m;
  if (e_r <= cfg_.radial_tol_m && out().setpoint_m[2] > floor_z) {
    // Descend only inside the radial tolerance (the paper's prescribed volume).
    set_sp_z(std::fmax(out().setpoint_m[2] - common().v_des_mps * dt_s, floor_z));
  }
  set_max_speed_z(common().v_des_mps);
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
  const bool low_enough = in.position_m[2] - fin[2] <= cfg_.threshold_height_m + 0.02;
  if (low_enough && !at_threshold_) {
    at_threshold_ = true;
    at_threshold_since_us_ = in.now_us;
  }
  bool settled = yaw_ok && drop_ok_ && static_cast<double>(in.now_us - drop_ok_since_us_) * 1e-6 >= cfg_.drop_settle_s;
  // In gusts the position loop holds the vehicle farther from the estimate than the strict
  // rule allows: after a bounded wait at the threshold height a gust lull will do (safe either
  // way: the approach timeout still aborts if neither comes).
  const bool relaxed = cfg_.drop_relax_after_s > 0 && at_threshold_ &&
                       static_cast<double>(in.now_us - at_threshold_since_us_) * 1e-6 >= cfg_.drop_relax_after_s;
  if (!settled && relaxed && yaw_ok && gust_lull(in)) {
    settled = true;
    emit(kEvEstimate, 1, "drop in a gust lull after %.1f s at the threshold height",
         static_cast<double>(in.now_us - at_threshold_since_us_) * 1e-6);
  }
  if (low_enough && settled) {
    set_sp(fin[0], fin[1], fin[2] - cfg_.drop_below_m, out().yaw_rad);
    enter(Mode::kFinalDescent, in, "threshold height reached");
    set_max_speed_z(cfg_.drop_speed_mps);
  }
}

bool LandingMission::gust_lull(const AutonomyInput& in) const {
  // Mean horizontal offset over the last drop_settle_s (the history holds 6.4 s at 20 Hz); the
  // window must be covered (no averaging over a single sample after a gap).
  const double* fin = final_m();
  const std::uint64_t window_us = static_cast<std::uint64_t>(cfg_.drop_settle_s * 1e6);
  double sum_m[2];
  std::uint64_t oldest_us = in.now_us;
  const std::uint32_t n = history().window_offset(in.now_us, window_us, fin, sum_m, &oldest_us);
  if (n < 2 || in.now_us - oldest_us + 60000 < window_us) return false;
  if (std::hypot(sum_m[0] / n, sum_m[1] / n) > cfg_.drop_radial_tol_m) return false;
  // The short drop cannot correct laterally: the offset predicted drop_predict_s ahead is
  // where it takes the gear.
  double v[3];
  if (!history().velocity_at(in.now_us, v)) return false;
  const double px = in.position_m[0] + v[0] * cfg_.drop_predict_s - fin[0];
  const double py = in.position_m[1] + v[1] * cfg_.drop_predict_s - fin[1];
  return std::hypot(px, py) <= cfg_.drop_gust_tol_m && hdist(in.position_m, fin) <= cfg_.drop_gust_tol_m;
}

void LandingMission::run_final_descent(const AutonomyInput& in) {
  set_max_speed_z(cfg_.drop_speed_mps);
  if (mode_time_s(in) > cfg_.final_descent_timeout_s) {
    // No contact seen: never cut the motors blind in the air.
    phase_timeout(in, 3, "final descent timeout: no touchdown detected", SafeResponse::kAbortClimb,
                  "final descent timeout");
  }
}

}  // namespace autonomy

#include "ingress_mission.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace autonomy {

namespace {
double radius_of(const IngressConfig& c) { return 0.5 * std::fmax(c.vehicle_width_m, c.vehicle_height_m); }
double wrap_pi(double a) { return std::remainder(a, 2.0 * M_PI); }
}  // namespace

const char* IngressMission::invalid(const IngressConfig& c) {
  // Only what relates keys to each other, what the logic divides by, and the field of view
  // (derived from the camera table, not a key): each key's own range is its schema row's.
  if ((c.pass_hold_m > 0 && c.wall_standoff_m < radius_of(c) + c.pass_hold_m + 0.1) || !(c.pass_tol_frac > 0))
    return "ingress pass gate: the hold point ahead of the standoff, pass_tol_frac > 0";
  if (c.beyond_m < radius_of(c) + kMinClearPastWallM)
    return "ingress beyond_m must put the whole vehicle past the wall plane (half size + 0.05 m)";
  if (c.sweep_max_m < c.sweep_min_m || !(c.sweep_speed_mps > 0))
    return "ingress sweep invalid (sweep_min_m <= sweep_max_m, sweep_speed_mps > 0)";
  if (!(c.view_tan_half_w > 0.05 && c.view_tan_half_w < 5 && c.view_tan_half_h > 0.05 && c.view_tan_half_h < 5))
    return "ingress view geometry invalid (the camera table's field of view)";
  return nullptr;
}

double IngressMission::vehicle_radius_m() const { return radius_of(cfg_); }

void IngressMission::on_start() {
  width_.reset();
  height_.reset();
  width_med_.reset();
  height_med_.reset();
  seen_width_med_.reset();
  seen_height_med_.reset();
  edges_.reset();
  wall_yaw_off_.reset();
  leg_yaw_rad_ = cfg_.ingress_yaw_rad;
  pass_yaw_rad_ = cfg_.ingress_yaw_rad;
  off_level_views_ = 0;
  newest_off_level_ = false;
  off_level_z_m_ = 0;
  sweep_side_ = 1.0;
  standoff_m_ = cfg_.wall_standoff_m;
  backoff_m_ = 0;
}

bool IngressMission::wall_yaw_offset(const VisionWaypoint& w, double& off_rad) const {
  if (!w.has_wall_normal || std::fabs(w.wall_normal[2]) > kMaxWallNormalZ) return false;
  // The camera faces the wall looking against its normal (the normal points toward the camera).
  const double facing_rad = std::atan2(-w.wall_normal[1], -w.wall_normal[0]);
  off_rad = wrap_pi(facing_rad - cfg_.ingress_yaw_rad);
  return std::fabs(off_rad) <= kMaxWallYawOffRad;
}

double IngressMission::wall_yaw_rad() const {
  if (wall_yaw_off_.n() == 0) return cfg_.ingress_yaw_rad;
  return wrap_pi(cfg_.ingress_yaw_rad + wall_yaw_off_.median());
}

bool IngressMission::level_view(const VisionWaypoint& w) const {
  double p_m[3];
  if (!w.has_size || !history().position_at(w.time_us, p_m)) return false;
  return std::fabs(p_m[2] - w.position_m[2]) <= kLevelFrac * 0.5 * w.height_m;
}

bool IngressMission::in_range(const VisionWaypoint& w) const {
  if (!(cfg_.ingress_max_range_m > 0)) return true;
  // The range from where the vehicle was at the frame's exposure (a waypoint is as old as its
  // frame); none known: nothing to measure the range from.
  double p_m[3];
  if (!history().position_at(w.time_us, p_m)) return false;
  const double ahead_m = (w.position_m[0] - p_m[0]) * std::cos(leg_yaw_rad_) +
                         (w.position_m[1] - p_m[1]) * std::sin(leg_yaw_rad_);
  return ahead_m > 0 && ahead_m <= cfg_.ingress_max_range_m;
}

WaypointUse IngressMission::screen(const VisionWaypoint& w, Mode m) {
  if (!w.has_size) return WaypointUse::kNoSize;
  if (!in_range(w)) {
    emit(kEvWaypointRejected, 1, "opening waypoint not on a wall in range (%.2f %.2f %.2f)", w.position_m[0],
         w.position_m[1], w.position_m[2]);
    return WaypointUse::kOutOfRange;
  }
  // A pose-latency error in the pair's baseline is latency x velocity change: the wall's
  // depth and so the opening's scale.
  if (cfg_.ingress_max_dv_mps > 0 && !steady_pair(history(), w, cfg_.ingress_max_dv_mps)) return WaypointUse::kUnsteady;
  // Refinement flies level with the estimate; a view from above or below it (the first legs
  // from the search height) stays out of the estimate. Detection takes the first sighting
  // wherever the search line is.
  if (m == Mode::kRefinement && !level_view(w)) {
    off_level_z_m_ = w.position_m[2];  // where the next leg goes to be level with it
    newest_off_level_ = true;
    seen_width_med_.add(w.width_m);
    seen_height_med_.add(w.height_m);
    return WaypointUse::kAside;
  }
  return WaypointUse::kUse;
}

void IngressMission::on_used(const VisionWaypoint& w) {
  if (!w.has_size) return;
  seen_width_med_.add(w.width_m);
  seen_height_med_.add(w.height_m);
  double off_rad = 0;
  if (wall_yaw_offset(w, off_rad)) wall_yaw_off_.add(off_rad);
  if (!level_view(w)) {
    ++off_level_views_;  // the wall's normal is kept, its size and centre are not
    off_level_z_m_ = w.position_m[2];
    newest_off_level_ = true;
    return;
  }
  newest_off_level_ = false;
  width_.add(w.width_m);
  height_.add(w.height_m);
  width_med_.add(w.width_m);
  height_med_.add(w.height_m);
  edges_.add(w, cfg_.ingress_yaw_rad);
}

double IngressMission::opening_width_m() const {
  if (cfg_.ingress_edge_median && edges_.n() > 0) return edges_.width_m();
  return width_med_.median();
}

double IngressMission::opening_height_m() const {
  if (cfg_.ingress_edge_median && edges_.n() > 0) return edges_.height_m();
  return height_med_.median();
}

double IngressMission::sweep_cap_m() {
  // The level views' size; before there is one, the size any view saw (a view from above or
  // below reads the height somewhat low, but a tall opening must still fit the view); before
  // any, assume the opening just fills the configured sweep.
  const double w_m = width_med_.n() > 0 ? opening_width_m() : seen_width_med_.median();
  const double h_m = height_med_.n() > 0 ? opening_height_m() : seen_height_med_.median();
  const double need_w = (0.5 * w_m + cfg_.view_margin_m + cfg_.sweep_min_m) / cfg_.view_tan_half_w;
  const double need_h = std::fmax((0.5 * h_m + cfg_.view_margin_m) / cfg_.view_tan_half_h,
                                  0.5 * h_m / (kMaxViewFill * cfg_.view_tan_half_h));
  // Bounded: a bad size cannot send the vehicle far from the wall (at most twice the table's).
  standoff_m_ = std::fmin(std::fmax(cfg_.wall_standoff_m + backoff_m_, std::fmax(need_w, need_h)), 2.0 * cfg_.wall_standoff_m);
  const double cap_m = standoff_m_ * cfg_.view_tan_half_w - 0.5 * w_m - cfg_.view_margin_m;
  return std::clamp(cap_m, 0.0, cfg_.sweep_max_m);
}

std::uint32_t IngressMission::plan_vantage(const AutonomyInput& in) {
  const double* mu = stats().mean();
  std::uint32_t discarded = 0;
  // Turn toward the measured wall, a bounded step per leg; the vantage point lies on the
  // camera's axis through the estimate, so the opening stays in the middle of the view.
  leg_yaw_rad_ = wrap_pi(leg_yaw_rad_ + std::clamp(wrap_pi(wall_yaw_rad() - leg_yaw_rad_), -kMaxLegYawStepRad,
                                                   kMaxLegYawStepRad));
  // Along the wall: tangent is the leg's yaw rotated +90 deg; stand off along the normal.
  const double c = std::cos(leg_yaw_rad_), s = std::sin(leg_yaw_rad_);
  const double tx = -s, ty = c;
  const WaypointStats& st = stats();
  const double var_t = st.cov(0, 0) * tx * tx + 2 * st.cov(0, 1) * tx * ty + st.cov(1, 1) * ty * ty;
  // The draw sets the leg's length; the side alternates so the camera keeps crossing in
  // front of the opening (a steady baseline across the forward camera's axis), and the cap
  // keeps the opening and the wall around it in view.
  const double o_draw = draw_vantage_along(var_t, common().refine, rng(), &discarded);
  const double cap_m = sweep_cap_m();
  const double o = sweep_side_ * std::clamp(std::fabs(o_draw), std::fmin(cfg_.sweep_min_m, cap_m), cap_m);
  sweep_side_ = -sweep_side_;
  set_vantage(mu[0] - c * standoff_m_ + o * tx, mu[1] - s * standoff_m_ + o * ty, vantage_z_m(mu[2]));
  const double* vantage = vantage_m();
  // Legs join end to end: the setpoint ramps on from where it is while the vehicle is within
  // arrive_tol_m of it, else (from far off) from the vehicle. Restarting every leg at the
  // vehicle, which trails the setpoint and rises at each reversal, would carry its height
  // error into every leg (views above the centre read the bottom edge inside).
  if (!arrived(in, common().arrive_tol_m)) {
    set_sp(in.position_m[0], in.position_m[1], in.position_m[2], leg_yaw_rad_);
  }
  // A leg mostly along the camera's axis (the one from the search line, the back-off after a
  // loss) gives vision no reference: its baseline must be across the axis. The vision-loss
  // clock starts at such a leg's planned end (bounded by the leg; refinement_timeout_s still
  // runs), so that a loss is not declared just as the opening comes back into view. Sweep legs
  // along the wall leave it alone, so a loss while sweeping is still seen.
  const double* from_m = out().setpoint_m;  // the leg's start
  const double dx = vantage[0] - from_m[0], dy = vantage[1] - from_m[1];
  const double axial_m = std::fabs(dx * c + dy * s);
  const double across_m = std::hypot(-dx * s + dy * c, vantage[2] - from_m[2]);
  if (axial_m > kBlindLegAxialRatio * across_m) {
    const double leg_m = std::hypot(axial_m, across_m);
    hold_loss_clock_until(in.now_us + static_cast<std::uint64_t>(std::fmin(leg_m / cfg_.sweep_speed_mps, 60.0) * 1e6));
  }
  return discarded;
}

double IngressMission::vantage_z_m(double mean_z_m) const {
  // Level with the opening: while the newest sized view was not level, at that view's centre
  // (the estimate may hold only a detection view from far below or above, and a leg to its
  // height may never see the opening level); else at the level views' edge medians.
  if (newest_off_level_) return off_level_z_m_;
  double centre_m[3];
  if (edges_.n() > 0 && edges_.centre(cfg_.ingress_yaw_rad, centre_m)) return centre_m[2];
  return mean_z_m;
}

void IngressMission::on_vision_loss(const AutonomyInput&) {
  backoff_m_ = std::fmin(backoff_m_ + kVisionLossBackoffM, cfg_.wall_standoff_m);
}

void IngressMission::fly_leg(const AutonomyInput& in) { ramp_to_vantage(in, cfg_.sweep_speed_mps, leg_yaw_rad_); }

void IngressMission::final_estimate(double f[3]) const {
  if (cfg_.ingress_edge_median) (void)edges_.centre(cfg_.ingress_yaw_rad, f);
}

void IngressMission::begin_approach(const AutonomyInput& in) {
  const double need_w = cfg_.vehicle_width_m + 2 * cfg_.fit_margin_m;
  const double need_h = cfg_.vehicle_height_m + 2 * cfg_.fit_margin_m;
  const double w_m = opening_width_m(), h_m = opening_height_m();
  if (width_med_.n() == 0 || w_m < need_w || h_m < need_h) {
    emit(kEvNoFit, 2, "opening %.3f x %.3f m (%u views, spread %.3f %.3f) < needed %.3f x %.3f m", w_m, h_m,
         width_med_.n(), width_med_.mad(), height_med_.mad(), need_w, need_h);
    finish(Outcome::kRefused);
    hold_here(in, "opening too small");
    return;
  }
  // The pass line: through the opening's centre along the measured wall normal.
  pass_yaw_rad_ = wall_yaw_rad();
  emit(kEvEstimate, 1, "wall faces %.1f deg from the heading hint (%u views); %u views not level left out",
       wrap_pi(pass_yaw_rad_ - cfg_.ingress_yaw_rad) * 180.0 / M_PI, wall_yaw_off_.n(), off_level_views_);
  const double c = std::cos(pass_yaw_rad_), s = std::sin(pass_yaw_rad_);
  const double* fin = final_m();
  set_sp(fin[0] - c * standoff_m_, fin[1] - s * standoff_m_, fin[2], pass_yaw_rad_);
  enter(Mode::kIngressAlign, in, "estimate stable, opening fits");
}

void IngressMission::run(const AutonomyInput& in) {
  if (mode() == Mode::kIngressAlign) run_align(in);
  else if (mode() == Mode::kIngressTransit) run_transit(in);
}

void IngressMission::run_align(const AutonomyInput& in) {
  if (mode_time_s(in) > cfg_.ingress_timeout_s) {
    phase_timeout(in, 2, "ingress align timeout", SafeResponse::kHoldHere, "align timeout");
    return;
  }
  if (arrived(in, cfg_.corridor_tol_m)) {
    transit_s_m_ = 0;
    pass_committed_ = false;
    pass_backoffs_ = 0;
    enter(Mode::kIngressTransit, in, "aligned with opening");
  }
}

double IngressMission::pass_margin_m(bool vertical) const {
  return vertical ? 0.5 * (opening_height_m() - cfg_.vehicle_height_m) : 0.5 * (opening_width_m() - cfg_.vehicle_width_m);
}

bool IngressMission::pass_gate(const AutonomyInput& in, double along_m, double cross_m, double vert_m) {
  const double r_m = vehicle_radius_m();
  const double hold_s_m = pass_hold_s_m();
  const double to_plane_m = standoff_m_ - along_m;                     // centre before the wall plane
  if (pass_committed_ && to_plane_m <= r_m - kPassStopM) return true;  // in the plane: through, never stopping
  if (transit_s_m_ < hold_s_m) {
    // On the way to the hold point: the corridor rule (the carrot waits while far off the line).
    return std::fabs(cross_m) <= cfg_.corridor_tol_m && std::fabs(vert_m) <= cfg_.corridor_tol_m;
  }
  const double c = std::cos(pass_yaw_rad_), s = std::sin(pass_yaw_rad_);
  double v[3];
  const bool have_v = history().velocity_at(in.now_us, v);
  const double v_cross = have_v ? -v[0] * s + v[1] * c : 0.0, v_vert = have_v ? v[2] : 0.0;
  const double pc_m = cross_m + v_cross * kPassPredictS, pv_m = vert_m + v_vert * kPassPredictS;
  // ... and the drift until the carrot reaches the plane: a small offset swinging fast is the
  // middle of a sway, not a lull.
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
  // (now, predicted, or drifting there by the plane) means contact at the plane, so back off
  // to the hold point and wait.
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

void IngressMission::run_transit(const AutonomyInput& in) {
  const double c = std::cos(pass_yaw_rad_), s = std::sin(pass_yaw_rad_);
  const double total_m = standoff_m_ + cfg_.beyond_m;
  const double* fin = final_m();
  // Cross-track error from the centre line through the opening.
  const double sx = fin[0] - c * standoff_m_, sy = fin[1] - s * standoff_m_;
  const double rx = in.position_m[0] - sx, ry = in.position_m[1] - sy;
  const double along = rx * c + ry * s;
  const double cross = -rx * s + ry * c;
  const double vert = in.position_m[2] - fin[2];
  // The timeout holds the vehicle where it is, so not while its body is in the wall plane.
  const double r_m = vehicle_radius_m();
  const bool in_plane = std::fabs(standoff_m_ - along) < r_m + 0.05;
  if (mode_time_s(in) > cfg_.ingress_timeout_s && (!in_plane || mode_time_s(in) > 2 * cfg_.ingress_timeout_s)) {
    char text[sizeof(AutonomyEvent::text)];
    std::snprintf(text, sizeof text, "ingress transit timeout (%u back-offs, committed %d)", pass_backoffs_,
                  pass_committed_ ? 1 : 0);
    phase_timeout(in, 2, text, SafeResponse::kHoldHere, "transit timeout");
    return;
  }
  const double dt_s = tick_dt_s(in);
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
  set_sp(sx + c * transit_s_m_, sy + s * transit_s_m_, fin[2], pass_yaw_rad_);
  if (transit_s_m_ >= total_m && arrived(in, common().arrive_tol_m)) {
    finish(Outcome::kPassed);
    enter(Mode::kIngressDone, in, "through the opening");
  }
}

}  // namespace autonomy

#include "run_scoring.hpp"

#include <cmath>

namespace sil {

void FlightWatch::set_target_opening(const sim::OpeningTruth& o, double body_radius_m) {
  opening_ = o;
  body_radius_m_ = body_radius_m;
}

void FlightWatch::on_step(std::uint64_t t_us, bool armed, const Eigen::Vector3d& p_w, const Eigen::Quaterniond& q_wb) {
  if (armed) was_armed_ = true;
  if (was_armed_ && !armed && motor_cut_us_ == sim::kNever) motor_cut_us_ = t_us;
  const Eigen::Vector3d body_up_w = q_wb * Eigen::Vector3d::UnitZ();
  if (was_armed_ && body_up_w.z() < std::cos(kTippedOverDeg * M_PI / 180.0)) tipped_over_ = true;
  note_wall_crossing(p_w);
}

void FlightWatch::on_touchdown_fired(std::uint64_t first_contact_us, std::uint64_t fired_at_us) {
  touchdown_detected_ = true;
  if (first_contact_us == sim::kNever || first_contact_us > fired_at_us) false_touchdown_ = true;
}

// First crossing of the target wall plane, interpolated between the two steps around it.
void FlightWatch::note_wall_crossing(const Eigen::Vector3d& p_w) {
  if (!opening_.exists || wall_crossed_) return;
  const double side_m = (p_w - opening_.center_w).dot(opening_.normal_w);
  const double prev_m = prev_side_m_;
  const Eigen::Vector3d prev_p = prev_p_w_;
  prev_side_m_ = side_m;
  prev_p_w_ = p_w;
  if (prev_m == 0.0 || prev_m * side_m > 0.0) return;  // first step, or still on one side
  const double f = prev_m / (prev_m - side_m);
  const Eigen::Vector3d q = prev_p + f * (p_w - prev_p) - opening_.center_w;
  const Eigen::Vector3d along(std::cos(opening_.wall_yaw_rad), std::sin(opening_.wall_yaw_rad), 0.0);
  wall_crossed_ = true;
  crossing_along_m_ = q.dot(along);
  crossing_vertical_m_ = q.z();
  crossing_clearance_m_ = std::fmin(0.5 * opening_.width_m - std::fabs(crossing_along_m_),
                                    0.5 * opening_.height_m - std::fabs(crossing_vertical_m_)) -
                          body_radius_m_;
}

namespace {

bool aborted(autonomy::Outcome o) { return o == autonomy::Outcome::kAborted || o == autonomy::Outcome::kEmergency; }

// Timing and estimate figures common to both missions.
void score_common(const FlightWatch& w, const RunEnd& e, RunScore& s) {
  for (int i = 0; i < 3; ++i) s.touchdown_pos_m[i] = e.p_w[i];
  s.touchdown_detected = w.touchdown_detected();
  s.false_touchdown = w.false_touchdown();
  s.estimate_valid = e.have_final_estimate;
  for (int i = 0; i < 3; ++i) s.final_estimate_m[i] = e.have_final_estimate ? e.final_m[i] : 0.0;
  const bool contact = e.first_contact_us != sim::kNever;
  const bool cut = w.motor_cut_us() != sim::kNever;
  s.first_contact_s = contact ? Measured::of(e.first_contact_us * 1e-6) : Measured::none(why::kNoContact);
  if (cut) s.motor_cut_s = Measured::of(w.motor_cut_us() * 1e-6);
  else s.motor_cut_s = Measured::none(w.was_armed() ? why::kNotCut : why::kNeverArmed);
  if (!contact) s.touchdown_detect_latency_s = Measured::none(why::kNoContact);
  else if (!cut) s.touchdown_detect_latency_s = Measured::none(why::kNotCut);
  else if (!w.touchdown_detected()) s.touchdown_detect_latency_s = Measured::none(why::kNotDetected);
  else s.touchdown_detect_latency_s = Measured::of(s.motor_cut_s.value - s.first_contact_s.value);
}

void score_landing(const FlightWatch& w, const RunEnd& e, RunScore& s) {
  s.mission = "landing";
  const sim::BoxTruth& b = e.target_box;
  s.have_target = true;
  for (int i = 0; i < 3; ++i) s.target_center_m[i] = b.top_center_w[i];
  s.platform_height_true_m = Measured::of(b.top_height_m);
  if (e.have_final_estimate) {
    s.platform_height_est_m = Measured::of(e.final_m[2]);
    s.estimate_lateral_err_m = Measured::of(std::hypot(e.final_m[0] - b.top_center_w.x(), e.final_m[1] - b.top_center_w.y()));
    s.estimate_vertical_err_m = Measured::of(e.final_m[2] - b.top_height_m);
  } else {
    s.platform_height_est_m = s.estimate_lateral_err_m = s.estimate_vertical_err_m = Measured::none(why::kNoFinalEstimate);
  }
  // Where it came down: at rest on something, or cut and not at rest (fell off an edge,
  // tipped over) -- the campaign's error statistics must see how far off that was too.
  const bool down = e.on_box || e.on_floor || !e.armed;
  if (!w.was_armed()) s.touchdown_lateral_err_m = Measured::none(why::kNeverTookOff);
  else if (!down) s.touchdown_lateral_err_m = Measured::none(why::kStillInTheAir);
  else s.touchdown_lateral_err_m = Measured::of(std::hypot(e.p_w.x() - b.top_center_w.x(), e.p_w.y() - b.top_center_w.y()));
  const autonomy::Outcome ao = e.autonomy_outcome;
  const bool cut_after_flight = !e.armed && w.was_armed();
  if (!e.have_status) s.outcome = "no_telemetry";
  else if (w.tipped_over()) s.outcome = "crashed";
  else if (!w.was_armed()) s.outcome = "never_took_off";
  else if (!e.armed && e.on_target_box) s.outcome = "landed_on_target";
  else if (!e.armed && (e.on_box || e.on_floor) && ao != autonomy::Outcome::kNone) s.outcome = "landed_off_target";
  else if (cut_after_flight && w.touchdown_detected()) s.outcome = "crashed";  // cut, but not at rest: fell off
  else if (ao == autonomy::Outcome::kNoTarget) s.outcome = "no_target";
  else if (aborted(ao)) s.outcome = "aborted";
  else s.outcome = "timeout";
  s.opening_width_est_m = s.opening_height_est_m = s.opening_width_true_m = s.opening_height_true_m =
      s.opening_center_err_m = s.min_clearance_m = s.wall_crossing_along_m = s.wall_crossing_vertical_m =
          s.wall_crossing_clearance_m = Measured::none(why::kNotIngress);
}

void score_ingress(const FlightWatch& w, const RunEnd& e, RunScore& s) {
  s.mission = "ingress";
  const sim::OpeningTruth& o = e.opening;
  const sim::PassageTruth& pt = e.passage;
  s.have_target = o.exists;
  for (int i = 0; i < 3; ++i) s.target_center_m[i] = o.center_w[i];
  if (o.exists) {
    s.opening_width_true_m = Measured::of(o.width_m);
    s.opening_height_true_m = Measured::of(o.height_m);
  } else {
    s.opening_width_true_m = s.opening_height_true_m = Measured::none(why::kNoOpening);
  }
  if (e.opening_width_est_m > 0.0) {
    s.opening_width_est_m = Measured::of(e.opening_width_est_m);
    s.opening_height_est_m = Measured::of(e.opening_height_est_m);
  } else {
    s.opening_width_est_m = s.opening_height_est_m = Measured::none(why::kNoOpeningEstimate);
  }
  if (!o.exists) s.opening_center_err_m = Measured::none(why::kNoOpening);
  else if (!e.have_final_estimate) s.opening_center_err_m = Measured::none(why::kNoFinalEstimate);
  else s.opening_center_err_m = Measured::of((Eigen::Vector3d(e.final_m[0], e.final_m[1], e.final_m[2]) - o.center_w).norm());
  s.passed_through = pt.crossed_through_opening;
  s.collided = pt.wall_collisions > 0 || pt.box_side_collisions > 0;
  if (std::isfinite(pt.min_opening_clearance_m)) s.min_clearance_m = Measured::of(pt.min_opening_clearance_m);
  else s.min_clearance_m = Measured::none(o.exists ? why::kNotNearOpening : why::kNoOpening);
  s.wall_crossed = w.wall_crossed();
  if (w.wall_crossed()) {
    s.wall_crossing_along_m = Measured::of(w.crossing_along_m());
    s.wall_crossing_vertical_m = Measured::of(w.crossing_vertical_m());
    s.wall_crossing_clearance_m = Measured::of(w.crossing_clearance_m());
  } else {
    s.wall_crossing_along_m = s.wall_crossing_vertical_m = s.wall_crossing_clearance_m =
        Measured::none(o.exists ? why::kNoCrossing : why::kNoOpening);
  }
  const autonomy::Outcome ao = e.autonomy_outcome;
  if (!e.have_status) s.outcome = "no_telemetry";
  else if (w.tipped_over() || s.collided) s.outcome = "crashed";
  else if (!w.was_armed()) s.outcome = "never_took_off";
  else if (ao == autonomy::Outcome::kPassed && s.passed_through) s.outcome = "passed_through";
  else if (ao == autonomy::Outcome::kNoTarget) s.outcome = "no_target";
  else if (ao == autonomy::Outcome::kRefused) s.outcome = "refused";
  else if (aborted(ao)) s.outcome = "aborted";
  else s.outcome = "timeout";
  s.touchdown_lateral_err_m = s.estimate_lateral_err_m = s.estimate_vertical_err_m = s.platform_height_est_m =
      s.platform_height_true_m = Measured::none(why::kNotLanding);
}

}  // namespace

bool mission_over(const autonomy::AutonomyStatusPkt& s, bool start_sent, const FlightWatch& watch) {
  const auto m = static_cast<autonomy::Mode>(s.mode);
  const auto o = static_cast<autonomy::Outcome>(s.outcome);
  const bool terminal_hold =
      (m == autonomy::Mode::kHold || m == autonomy::Mode::kIngressDone) && o != autonomy::Outcome::kNone;
  return m == autonomy::Mode::kMotorsOff || (start_sent && terminal_hold) || watch.tipped_over();
}

RunEnd end_of_run(const sim::World& world, const sim::Scenario& sc, const autonomy::AutonomyStatusPkt* last_status) {
  RunEnd end;
  end.mission = sc.mission.kind;
  if (last_status != nullptr) {
    const autonomy::AutonomyStatusPkt& s = *last_status;
    end.have_status = true;
    end.autonomy_outcome = static_cast<autonomy::Outcome>(s.outcome);
    end.have_final_estimate = (s.flags & autonomy::kStFinalEstimate) != 0;
    for (int i = 0; i < 3; ++i) end.final_m[i] = s.final_m[i];
    end.opening_width_est_m = s.width_m;
    end.opening_height_est_m = s.height_m;
  }
  end.armed = world.armed();
  end.p_w = world.truth().p_w;
  int box = -1;
  end.on_box = world.resting_on_box(&box);
  end.on_target_box = end.on_box && box == sim::find_box(sc, sc.mission.target_box);
  end.on_floor = world.resting_on_floor();
  end.first_contact_us = world.first_touchdown_us();
  if (sc.mission.kind == sim::MissionKind::kLanding) end.target_box = world.target_box_truth();
  else end.opening = world.opening_truth();
  end.passage = world.passage();
  return end;
}

RunScore score_run(const FlightWatch& watch, const RunEnd& end) {
  RunScore s;
  score_common(watch, end, s);
  if (end.mission == sim::MissionKind::kLanding) score_landing(watch, end, s);
  else score_ingress(watch, end, s);
  return s;
}

}  // namespace sil

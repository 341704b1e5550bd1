// The one scoring of a landing or ingress run, shared by the SIL runner (make sim, campaigns)
// and the HIL bench (bench_sim). No bus, no OS: both feed it the same observations.
//
//   FlightWatch   what the world's truth shows along the run (armed, tipped over, motor cut,
//                 touchdown detection against first contact, crossing of the target wall);
//                 fed once per world step by the runner.
//   RunEnd        what is known at the end: the flight software's last AUTONOMY.STATUS and
//                 the world's final truth.
//   score_run()   the outcome and every scored figure. A figure that does not apply to the
//                 run (a touchdown error for a vehicle that never took off) is not a number
//                 but a reason (Measured), so no report prints a placeholder as a result.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "msg/autonomy_msgs.hpp"
#include "apps/autonomy/mission_types.hpp"
#include "scenario.hpp"
#include "world.hpp"

namespace sil {

// A scored figure: a value, or the reason the run has none.
struct Measured {
  double value = 0.0;
  std::string reason = "not measured";  // empty when value holds
  bool ok() const { return reason.empty(); }
  static Measured of(double v) {
    Measured m;
    m.value = v;
    m.reason.clear();
    return m;
  }
  static Measured none(const char* why) {
    Measured m;
    m.reason = why;
    return m;
  }
};

// Reasons a figure does not apply (the report and the summary print them as they are).
namespace why {
constexpr const char* kNeverTookOff = "never took off";
constexpr const char* kStillInTheAir = "still in the air";
constexpr const char* kNoFinalEstimate = "no final estimate";
constexpr const char* kNoContact = "no contact";
constexpr const char* kNotCut = "motors not cut";
constexpr const char* kNeverArmed = "never armed";
constexpr const char* kNotDetected = "touchdown not detected";
constexpr const char* kNotLanding = "not a landing mission";
constexpr const char* kNotIngress = "not an ingress mission";
constexpr const char* kNoOpening = "no opening in the target wall";
constexpr const char* kNoOpeningEstimate = "no opening measured";
constexpr const char* kNotNearOpening = "never straddled the target wall plane";
constexpr const char* kNoCrossing = "did not cross the target wall plane";
constexpr const char* kNoTelemetry = "no telemetry";
}  // namespace why

// Truth along the run. The wall crossing is interpolated between steps (the step is 1-5 ms:
// a few mm of travel at the transit speed).
class FlightWatch {
 public:
  // Ingress: the target opening (exists = false: no crossing is scored) and the body radius
  // the clearance at the plane is taken against.
  void set_target_opening(const sim::OpeningTruth& o, double body_radius_m);
  // One world step at t_us: motors armed, vehicle position and attitude (truth).
  void on_step(std::uint64_t t_us, bool armed, const Eigen::Vector3d& p_w, const Eigen::Quaterniond& q_wb);
  // A "fired" edge of the touchdown monitor at fired_at_us on the world's clock, and the
  // world's first foot contact (sim::kNever if none). Any detection before contact is false.
  void on_touchdown_fired(std::uint64_t first_contact_us, std::uint64_t fired_at_us);

  bool was_armed() const { return was_armed_; }
  bool tipped_over() const { return tipped_over_; }
  std::uint64_t motor_cut_us() const { return motor_cut_us_; }  // sim::kNever: not cut
  bool touchdown_detected() const { return touchdown_detected_; }
  bool false_touchdown() const { return false_touchdown_; }
  bool wall_crossed() const { return wall_crossed_; }
  double crossing_along_m() const { return crossing_along_m_; }
  double crossing_vertical_m() const { return crossing_vertical_m_; }
  double crossing_clearance_m() const { return crossing_clearance_m_; }

  // Tilt beyond which an armed vehicle has tipped over (a crash), deg.
  static constexpr double kTippedOverDeg = 60.0;

 private:
  void note_wall_crossing(const Eigen::Vector3d& p_w);

  bool was_armed_ = false;
  bool tipped_over_ = false;
  std::uint64_t motor_cut_us_ = sim::kNever;
  bool touchdown_detected_ = false;
  bool false_touchdown_ = false;
  sim::OpeningTruth opening_{};
  double body_radius_m_ = 0.0;
  bool have_prev_side_ = false;
  double prev_side_m_ = 0.0;
  Eigen::Vector3d prev_p_w_ = Eigen::Vector3d::Zero();
  bool wall_crossed_ = false;
  double crossing_along_m_ = 0.0, crossing_vertical_m_ = 0.0, crossing_clearance_m_ = 0.0;
};

// What is known at the end of the run.
struct RunEnd {
  sim::MissionKind mission = sim::MissionKind::kLanding;
  // The flight software's last AUTONOMY.STATUS (have_status false: none ever arrived).
  bool have_status = false;
  autonomy::Outcome autonomy_outcome = autonomy::Outcome::kNone;
  bool have_final_estimate = false;
  double final_m[3] = {0, 0, 0};
  double opening_width_est_m = 0.0;  // 0: no opening measured
  double opening_height_est_m = 0.0;
  // The world at the end.
  bool armed = false;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  bool on_target_box = false;  // resting on the mission's target box
  bool on_box = false;         // resting on any box
  bool on_floor = false;       // resting on the floor
  std::uint64_t first_contact_us = sim::kNever;
  sim::BoxTruth target_box{};
  sim::OpeningTruth opening{};
  sim::PassageTruth passage{};
};

// Outcomes: landed_on_target, landed_off_target, crashed, never_took_off, aborted, timeout,
// no_target, passed_through, refused, no_telemetry.
struct RunScore {
  std::string mission = "landing";
  std::string outcome = "timeout";
  bool estimate_valid = false;  // refinement produced a final estimate
  double final_estimate_m[3] = {0, 0, 0};  // meaningful only with estimate_valid
  bool have_target = false;                // false: an ingress wall without an opening
  double target_center_m[3] = {0, 0, 0};   // landing: top centre of the box; ingress: opening centre
  double touchdown_pos_m[3] = {0, 0, 0};   // truth position at the end
  // From the start of detection to the first waypoint (the start of refinement), s.
  Measured detection_time_s;
  // Landing.
  Measured touchdown_lateral_err_m;        // end position to the target top centre, horizontal
  Measured estimate_lateral_err_m;
  Measured estimate_vertical_err_m;
  Measured platform_height_est_m;
  Measured platform_height_true_m;
  Measured touchdown_detect_latency_s;     // first contact -> motor cut
  bool touchdown_detected = false;
  bool false_touchdown = false;
  Measured first_contact_s;
  Measured motor_cut_s;
  // Ingress.
  Measured opening_width_est_m;
  Measured opening_height_est_m;
  Measured opening_width_true_m;
  Measured opening_height_true_m;
  Measured opening_center_err_m;
  bool passed_through = false;
  bool collided = false;
  // Minimum over the time the body straddled the target wall plane of (in-plane distance to
  // the nearest opening edge - body radius); stricter than the clearance at the crossing.
  Measured min_clearance_m;
  // Where the vehicle's centre first crossed the target wall plane: offset from the opening
  // centre along the wall and in height, and the clearance there.
  bool wall_crossed = false;
  Measured wall_crossing_along_m;
  Measured wall_crossing_vertical_m;
  Measured wall_crossing_clearance_m;
};

// Whether the mission is over (the runner then settles a little and stops): motors off after
// a landing, a terminal hold with an outcome once START was sent, or a crash.
bool mission_over(const autonomy::AutonomyStatusPkt& last_status, bool start_sent, const FlightWatch& watch);

// The end of a run as the world shows it, with the flight software's last AUTONOMY.STATUS
// (nullptr: none ever arrived). SIL and the bench both take their RunEnd from here.
RunEnd end_of_run(const sim::World& world, const sim::Scenario& sc, const autonomy::AutonomyStatusPkt* last_status);

RunScore score_run(const FlightWatch& watch, const RunEnd& end);

}  // namespace sil

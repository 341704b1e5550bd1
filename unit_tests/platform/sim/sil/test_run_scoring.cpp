// The one scoring of a run (platform/sim/sil/run_scoring.hpp), on the cases a user reads in a
// report: where a landing ended and why, what an ingress did, and that a figure which does
// not apply is a reason, never a number (in the JSON report and in the summary text).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "run_scoring.hpp"
#include "sil_report.hpp"

namespace {

using autonomy::Outcome;
using sil::FlightWatch;
using sil::RunEnd;
using sil::RunScore;

const Eigen::Quaterniond kLevel = Eigen::Quaterniond::Identity();
constexpr std::uint64_t kMs = 1000;

// A landing target: top centre at (2, 0.5), 0.109 m high.
RunEnd landing_end() {
  RunEnd e;
  e.mission = sim::MissionKind::kLanding;
  e.have_status = true;
  e.target_box.top_center_w = Eigen::Vector3d(2.0, 0.5, 0.109);
  e.target_box.top_height_m = 0.109;
  return e;
}

// Flies the watch: motors armed from 1 s to cut_ms (0: never cut), level throughout.
void fly(FlightWatch& w, std::uint64_t cut_ms, std::uint64_t end_ms, const Eigen::Vector3d& p) {
  for (std::uint64_t t = 0; t <= end_ms; t += 5) {
    const bool armed = t >= 1000 && (cut_ms == 0 || t < cut_ms);
    w.on_step(t * kMs, armed, p, kLevel);
  }
}

void land_at(RunEnd& e, const Eigen::Vector3d& p, bool on_target, bool on_floor) {
  e.p_w = p;
  e.on_box = on_target;
  e.on_target_box = on_target;
  e.on_floor = on_floor;
  e.armed = false;
}

std::string read_text(const char* path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_GROUP(RunScoring) {};

TEST(RunScoring, LandedOnTargetHasEveryLandingFigure) {
  FlightWatch w;
  const Eigen::Vector3d p(2.01, 0.5, 0.109);
  fly(w, 30000, 32000, p);
  w.on_touchdown_fired(29950 * kMs, 29980 * kMs);
  RunEnd e = landing_end();
  land_at(e, p, true, false);
  e.autonomy_outcome = Outcome::kLanded;
  e.have_final_estimate = true;
  e.final_m[0] = 2.003;
  e.final_m[1] = 0.5;
  e.final_m[2] = 0.112;
  e.first_contact_us = 29950 * kMs;
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("landed_on_target", s.outcome.c_str());
  CHECK(s.touchdown_lateral_err_m.ok());
  DOUBLES_EQUAL(0.01, s.touchdown_lateral_err_m.value, 1e-9);
  CHECK(s.estimate_lateral_err_m.ok());
  DOUBLES_EQUAL(0.003, s.estimate_lateral_err_m.value, 1e-6);
  DOUBLES_EQUAL(0.003, s.estimate_vertical_err_m.value, 1e-6);
  CHECK(s.touchdown_detect_latency_s.ok());
  DOUBLES_EQUAL(0.05, s.touchdown_detect_latency_s.value, 1e-9);  // contact 29.95 s, cut 30.0 s
  CHECK_FALSE(s.false_touchdown);
  STRCMP_EQUAL(sil::why::kNotIngress, s.opening_center_err_m.reason.c_str());
}

TEST(RunScoring, LandedOffTargetOnTheFloor) {
  FlightWatch w;
  const Eigen::Vector3d p(2.6, 0.5, 0.0);
  fly(w, 30000, 32000, p);
  w.on_touchdown_fired(29950 * kMs, 29980 * kMs);
  RunEnd e = landing_end();
  land_at(e, p, false, true);
  e.autonomy_outcome = Outcome::kLanded;
  e.first_contact_us = 29950 * kMs;
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("landed_off_target", s.outcome.c_str());
  DOUBLES_EQUAL(0.6, s.touchdown_lateral_err_m.value, 1e-9);
  STRCMP_EQUAL(sil::why::kNoFinalEstimate, s.estimate_lateral_err_m.reason.c_str());
}

TEST(RunScoring, TippedOverWhileArmedIsACrash) {
  FlightWatch w;
  const Eigen::Vector3d p(1.0, 0.0, 0.5);
  fly(w, 0, 10000, p);
  const Eigen::Quaterniond tipped(Eigen::AngleAxisd(70.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()));
  w.on_step(10005 * kMs, true, p, tipped);
  RunEnd e = landing_end();
  e.armed = true;
  e.p_w = p;
  CHECK(w.tipped_over());
  STRCMP_EQUAL("crashed", sil::score_run(w, e).outcome.c_str());
}

// Motors cut after a detection, but the vehicle is not at rest on anything: it fell off the
// platform. That is a crash, and how far off it came down is still measured.
TEST(RunScoring, CutAfterADetectionButNotAtRestFellOff) {
  FlightWatch w;
  const Eigen::Vector3d p(2.25, 0.5, 0.05);  // sliding off the platform's edge
  fly(w, 30000, 32000, p);
  w.on_touchdown_fired(29950 * kMs, 29980 * kMs);
  RunEnd e = landing_end();
  land_at(e, p, false, false);
  e.first_contact_us = 29950 * kMs;
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("crashed", s.outcome.c_str());
  CHECK(s.touchdown_lateral_err_m.ok());
  DOUBLES_EQUAL(0.25, s.touchdown_lateral_err_m.value, 1e-9);
}

TEST(RunScoring, StillFlyingAtTheEndIsATimeoutWithNoTouchdownFigures) {
  FlightWatch w;
  fly(w, 0, 180000, Eigen::Vector3d(1.0, 0.0, 1.0));
  RunEnd e = landing_end();
  e.armed = true;
  e.p_w = Eigen::Vector3d(1.0, 0.0, 1.0);
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("timeout", s.outcome.c_str());
  STRCMP_EQUAL(sil::why::kStillInTheAir, s.touchdown_lateral_err_m.reason.c_str());
  STRCMP_EQUAL(sil::why::kNoContact, s.touchdown_detect_latency_s.reason.c_str());
  STRCMP_EQUAL(sil::why::kNotCut, s.motor_cut_s.reason.c_str());
}

// Heavy pose drop-out: TAKEOFF refused, the vehicle sits at its start on the floor. Its
// distance to the platform is not a touchdown error.
TEST(RunScoring, NeverTookOffHasNoTouchdownError) {
  FlightWatch w;
  for (std::uint64_t t = 0; t <= 180000; t += 5) w.on_step(t * kMs, false, Eigen::Vector3d::Zero(), kLevel);
  RunEnd e = landing_end();
  land_at(e, Eigen::Vector3d::Zero(), false, true);
  e.first_contact_us = 0;  // standing on its feet from the start
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("never_took_off", s.outcome.c_str());
  CHECK_FALSE(s.touchdown_lateral_err_m.ok());
  STRCMP_EQUAL("never took off", s.touchdown_lateral_err_m.reason.c_str());
  STRCMP_EQUAL(sil::why::kNeverArmed, s.motor_cut_s.reason.c_str());
  STRCMP_EQUAL("n/a (never took off)", sil::format_measured(s.touchdown_lateral_err_m, 1000, "%.1f mm").c_str());
}

TEST(RunScoring, AbortedAndEmergencyLandingsAreAborted) {
  FlightWatch w;
  fly(w, 0, 20000, Eigen::Vector3d(1.0, 0.0, 1.0));
  RunEnd e = landing_end();
  e.armed = true;
  e.autonomy_outcome = Outcome::kAborted;
  STRCMP_EQUAL("aborted", sil::score_run(w, e).outcome.c_str());
  e.autonomy_outcome = Outcome::kEmergency;
  STRCMP_EQUAL("aborted", sil::score_run(w, e).outcome.c_str());
}

TEST(RunScoring, HoldingWithNoTargetFound) {
  FlightWatch w;
  fly(w, 0, 90000, Eigen::Vector3d(1.0, 0.0, 1.0));
  RunEnd e = landing_end();
  e.armed = true;
  e.p_w = Eigen::Vector3d(1.0, 0.0, 1.0);
  e.autonomy_outcome = Outcome::kNoTarget;
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("no_target", s.outcome.c_str());
  STRCMP_EQUAL(sil::why::kStillInTheAir, s.touchdown_lateral_err_m.reason.c_str());
}

TEST(RunScoring, NoTelemetryIsNotATimeout) {
  FlightWatch w;
  RunEnd e = landing_end();
  e.have_status = false;
  STRCMP_EQUAL("no_telemetry", sil::score_run(w, e).outcome.c_str());
}

TEST(RunScoring, DetectionBeforeAnyContactIsFalse) {
  FlightWatch w;
  w.on_touchdown_fired(sim::kNever, 5000 * kMs);
  CHECK(w.false_touchdown());
  FlightWatch v;
  v.on_touchdown_fired(6000 * kMs, 5000 * kMs);  // contact came after the detection
  CHECK(v.false_touchdown());
}

namespace {
// An opening 0.6 x 0.6 m centred at (3, 0, 1.2) in a wall along y (normal -x).
sim::OpeningTruth opening() {
  sim::OpeningTruth o;
  o.exists = true;
  o.center_w = Eigen::Vector3d(3.0, 0.0, 1.2);
  o.width_m = 0.6;
  o.height_m = 0.6;
  o.wall_yaw_rad = M_PI / 2;
  o.normal_w = Eigen::Vector3d(-1.0, 0.0, 0.0);
  return o;
}
RunEnd ingress_end() {
  RunEnd e;
  e.mission = sim::MissionKind::kIngress;
  e.have_status = true;
  e.armed = true;
  e.opening = opening();
  return e;
}
// Flies along x at y_m, z_m from x = 2 to 4 m (through the wall plane at x = 3).
void transit(FlightWatch& w, double y_m, double z_m) {
  w.set_target_opening(opening(), 0.25);
  for (int i = 0; i <= 400; ++i) w.on_step(static_cast<std::uint64_t>(1000 + i * 5) * kMs, true,
                                           Eigen::Vector3d(2.0 + 0.005 * i + 0.0001, y_m, z_m), kLevel);
}
}  // namespace

TEST(RunScoring, IngressPassedThroughWithItsCrossing) {
  FlightWatch w;
  transit(w, 0.02, 1.21);
  RunEnd e = ingress_end();
  e.autonomy_outcome = Outcome::kPassed;
  e.passage.crossed_through_opening = true;
  e.passage.min_opening_clearance_m = 0.02;
  e.have_final_estimate = true;
  e.final_m[0] = 3.0;
  e.final_m[1] = 0.01;
  e.final_m[2] = 1.2;
  e.opening_width_est_m = 0.61;
  e.opening_height_est_m = 0.59;
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("passed_through", s.outcome.c_str());
  CHECK(s.wall_crossed);
  DOUBLES_EQUAL(0.02, s.wall_crossing_along_m.value, 1e-9);
  DOUBLES_EQUAL(0.01, s.wall_crossing_vertical_m.value, 1e-9);
  DOUBLES_EQUAL(0.3 - 0.02 - 0.25, s.wall_crossing_clearance_m.value, 1e-9);
  DOUBLES_EQUAL(0.01, s.opening_center_err_m.value, 1e-6);
  DOUBLES_EQUAL(0.02, s.min_clearance_m.value, 1e-12);
  STRCMP_EQUAL(sil::why::kNotLanding, s.touchdown_lateral_err_m.reason.c_str());
}

TEST(RunScoring, IngressRefusedInFrontOfTheWall) {
  FlightWatch w;
  w.set_target_opening(opening(), 0.25);
  fly(w, 0, 40000, Eigen::Vector3d(1.0, 0.0, 1.2));
  RunEnd e = ingress_end();
  e.autonomy_outcome = Outcome::kRefused;
  e.opening_width_est_m = 0.45;
  e.opening_height_est_m = 0.45;
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("refused", s.outcome.c_str());
  CHECK_FALSE(s.wall_crossed);
  STRCMP_EQUAL(sil::why::kNoCrossing, s.wall_crossing_clearance_m.reason.c_str());
  STRCMP_EQUAL(sil::why::kNotNearOpening, s.min_clearance_m.reason.c_str());
  DOUBLES_EQUAL(0.45, s.opening_width_est_m.value, 1e-12);
}

TEST(RunScoring, IngressCollisionIsACrashEvenIfThrough) {
  FlightWatch w;
  transit(w, 0.2, 1.2);
  RunEnd e = ingress_end();
  e.autonomy_outcome = Outcome::kPassed;
  e.passage.crossed_through_opening = true;
  e.passage.wall_collisions = 1;
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("crashed", s.outcome.c_str());
  CHECK(s.collided);
  CHECK(s.wall_crossing_clearance_m.value < 0.0);  // 0.3 - 0.2 - 0.25
}

TEST(RunScoring, IngressWallWithoutOpeningIsNoTarget) {
  FlightWatch w;
  fly(w, 0, 40000, Eigen::Vector3d(1.0, 0.0, 1.2));
  RunEnd e = ingress_end();
  e.opening = sim::OpeningTruth{};
  e.autonomy_outcome = Outcome::kNoTarget;
  const RunScore s = sil::score_run(w, e);
  STRCMP_EQUAL("no_target", s.outcome.c_str());
  STRCMP_EQUAL(sil::why::kNoOpening, s.opening_width_true_m.reason.c_str());
  STRCMP_EQUAL(sil::why::kNoOpening, s.opening_center_err_m.reason.c_str());
  STRCMP_EQUAL(sil::why::kNoOpeningEstimate, s.opening_width_est_m.reason.c_str());
}

// The report: a figure that does not apply is JSON null with its reason next to it.
TEST(RunScoring, ReportWritesNullAndTheReason) {
  FlightWatch w;
  RunEnd e = landing_end();
  land_at(e, Eigen::Vector3d::Zero(), false, true);
  sil::SilReport r;
  static_cast<RunScore&>(r) = sil::score_run(w, e);
  r.scenario = "t";
  const char* path = "/tmp/quadfsw_test_run_scoring.json";
  CHECK(sil::write_report_json(r, path, false));
  const std::string j = read_text(path);
  (void)std::remove(path);
  CHECK(j.find("\"touchdown_lateral_err_m\": null,") != std::string::npos);
  CHECK(j.find("\"touchdown_error_reason\": \"never took off\",") != std::string::npos);
  CHECK(j.find("\"estimate_reason\": \"no final estimate\",") != std::string::npos);
  CHECK(j.find("\"final_estimate_m\": null,") != std::string::npos);
  CHECK(j.find("\"platform_height_true_m\": 0.109000,") != std::string::npos);
  CHECK(j.find("\"platform_reason\": null,") != std::string::npos);
  CHECK(j.find("-1.0") == std::string::npos);
}

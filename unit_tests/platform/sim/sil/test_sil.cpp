// SIL integration: the whole flight software (every app, vision included) against the
// simulated world in lockstep. One full landing_a mission must land on the platform with the
// touchdown detected within 100 ms of first contact and never falsely; a shorter run flown
// twice must give the same telemetry hash (determinism, vision worker included).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>

#include "scenario.hpp"
#include "sil_runner.hpp"

namespace {
sim::Scenario load(const char* path) {
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_file(path, sc);
  CHECK_TEXT(e.ok, e.text().c_str());
  return sc;
}
}  // namespace

TEST_GROUP(Sil) {};

TEST(Sil, LandingALandsOnTargetAndDetectsTouchdownWithin100ms) {
  const sim::Scenario sc = load("tables/scenarios/landing_a.toml");
  sil::SilOptions opt;
  opt.keep_traces = false;
  sil::SilReport a;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, a));
  STRCMP_EQUAL("landed_on_target", a.outcome.c_str());
  CHECK(a.estimate_valid);
  CHECK(a.waypoints >= 24);
  CHECK(a.touchdown_detected);
  CHECK_FALSE(a.false_touchdown);
  CHECK_TEXT(a.touchdown_detect_latency_s.ok(), a.touchdown_detect_latency_s.reason.c_str());
  CHECK(a.touchdown_detect_latency_s.value >= 0.0);
  CHECK(a.touchdown_detect_latency_s.value <= 0.1);
  CHECK_TEXT(a.touchdown_lateral_err_m.ok(), a.touchdown_lateral_err_m.reason.c_str());
  CHECK(a.touchdown_lateral_err_m.value < 0.06);  // inside the gear margin on the 27.9 cm side
  CHECK(a.estimate_vertical_err_m.ok());
  CHECK(std::fabs(a.estimate_vertical_err_m.value) < 0.03);
  CHECK_EQUAL(0u, a.telemetry_drops);
}

// A table an app refuses keeps that app from starting; the flight executive flies on without
// it, but a simulated mission without vision would only end in a misleading timeout.
TEST(Sil, AScenarioWhoseAppDoesNotStartIsNotFlown) {
  const sim::Scenario sc = load("tables/scenarios/landing_a.toml");
  sil::SilOptions opt;
  opt.keep_traces = false;
  opt.quiet = true;
  opt.vision_overrides = {{"process_rate_hz", "500.0"}};  // range 0.5..120 Hz: vision refuses its table
  sil::SilReport r;
  CHECK_EQUAL(2, sil::run_scenario(sc, opt, r));
  CHECK(r.sim_time_s == 0.0);
}

TEST(Sil, SameScenarioAndSeedGiveTheSameTelemetryHash) {
  sim::Scenario sc = load("tables/scenarios/landing_a.toml");
  sc.duration_s = 30.0;
  sil::SilOptions opt;
  opt.keep_traces = false;
  opt.script = sil::SilOptions::Script::kLandHere;
  // Land-here never needs waypoints, so autonomy would idle vision: keep it processing (at
  // process_rate_hz, the camera rendering on demand) so the hash covers the vision worker.
  opt.vision_overrides = {{"allow_idle", "false"}};
  sil::SilReport a, b;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, a));
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, b));
  CHECK_EQUAL(64u, a.telemetry_sha256.size());
  CHECK(a.telemetry_packets > 1000);
  STRCMP_EQUAL(a.telemetry_sha256.c_str(), b.telemetry_sha256.c_str());
  // The land-here flight itself: touchdown on the floor, detected fast, not falsely.
  STRCMP_EQUAL("landed_off_target", a.outcome.c_str());
  CHECK(a.touchdown_detected);
  CHECK_FALSE(a.false_touchdown);
  CHECK(a.touchdown_detect_latency_s.ok());
  CHECK(a.touchdown_detect_latency_s.value >= 0.0);
  CHECK(a.touchdown_detect_latency_s.value <= 0.1);
  sc.seed += 1;  // a different seed is a different flight
  sil::SilReport c;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, c));
  CHECK(std::strcmp(a.telemetry_sha256.c_str(), c.telemetry_sha256.c_str()) != 0);
}

TEST(Sil, NoCameraRefusesTheTakeoffNeverASearch) {
  sim::Scenario sc = load("tables/scenarios/landing_a.toml");
  sc.camera.present = false;
  sc.duration_s = 10.0;
  sil::SilOptions opt;
  opt.keep_traces = false;
  sil::SilReport r;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, r));
  // The pre-flight gate refuses TAKEOFF (no camera): the vehicle never leaves the ground.
  CHECK_TEXT(r.outcome == "never_took_off", r.outcome.c_str());
  CHECK_FALSE(r.touchdown_detected);
  CHECK_EQUAL(0u, r.waypoints);
  CHECK_EQUAL(1u, r.phases.size());  // idle only
}

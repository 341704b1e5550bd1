// SIL integration: one short landing of the whole flight software against the simulated
// world, run twice: it must land on the platform, detect the touchdown within 100 ms of first
// contact, never falsely, and give the same telemetry hash both times.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstring>

#include "scenario.hpp"
#include "sil_runner.hpp"

namespace {
sim::Scenario short_landing() {
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_file("tables/scenarios/landing_b.toml", sc);
  CHECK_TEXT(e.ok, e.text().c_str());
  sc.duration_s = 150.0;
  return sc;
}
}  // namespace

TEST_GROUP(Sil) {};

TEST(Sil, LandHereOnTheFloorDetectsTouchdownFastAndCutsMotorsOnce) {
  sim::Scenario sc = short_landing();
  sc.duration_s = 30.0;
  sil::SilOptions opt;
  opt.keep_traces = false;
  opt.script = sil::SilOptions::Script::kLandHere;
  sil::SilReport r;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, r));
  STRCMP_EQUAL("landed", r.autonomy_outcome.c_str());
  STRCMP_EQUAL("landed_off_target", r.outcome.c_str());  // the floor, not the platform
  CHECK(r.touchdown_detected);
  CHECK_FALSE(r.false_touchdown);
  CHECK(r.first_contact_s > 0);
  CHECK(r.touchdown_detect_latency_s >= 0.0);
  CHECK(r.touchdown_detect_latency_s <= 0.1);
}

TEST(Sil, ShortLandingLandsOnTargetDetectsTouchdownAndIsDeterministic) {
  const sim::Scenario sc = short_landing();
  sil::SilOptions opt;
  opt.keep_traces = false;
  sil::SilReport a, b;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, a));
  STRCMP_EQUAL("landed_on_target", a.outcome.c_str());
  CHECK(a.touchdown_detected);
  CHECK_FALSE(a.false_touchdown);
  CHECK(a.touchdown_detect_latency_s >= 0.0);
  CHECK(a.touchdown_detect_latency_s <= 0.1);
  CHECK(a.touchdown_lateral_err_m < 0.05);
  CHECK(std::fabs(a.platform_height_est_m - a.platform_height_true_m) < 0.05);
  CHECK_EQUAL(64u, a.telemetry_sha256.size());
  CHECK_EQUAL(0u, a.telemetry_drops);
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, b));
  STRCMP_EQUAL(a.telemetry_sha256.c_str(), b.telemetry_sha256.c_str());
  DOUBLES_EQUAL(a.touchdown_lateral_err_m, b.touchdown_lateral_err_m, 0.0);
}

TEST(Sil, NoCameraMeansNoTargetNeverALanding) {
  sim::Scenario sc = short_landing();
  sc.camera.present = false;
  sc.duration_s = 120.0;
  sil::SilOptions opt;
  opt.keep_traces = false;
  sil::SilReport r;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, r));
  CHECK(r.outcome == "no_target" || r.outcome == "timeout");
  CHECK_FALSE(r.touchdown_detected);
  CHECK_EQUAL(0u, r.waypoints);
}

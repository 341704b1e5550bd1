// SIL with the onboard pose sources: the flight tables with pose.toml's source changed.
// onboard_height (height and vertical speed from the estimator, the rest from mocap) must
// land landing_a on target with the platform height still right; onboard alone (no
// horizontal source yet) must end in the defined pose-loss response, not a crash.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "scenario.hpp"
#include "sil_runner.hpp"

namespace {

// A copy of tables/ whose pose.toml names the source; removed by the destructor.
struct TablesWithSource {
  std::string dir;
  explicit TablesWithSource(const char* source) {
    char t[] = "/tmp/sil_onboard_XXXXXX";
    const char* d = mkdtemp(t);
    CHECK(d != nullptr);
    dir = d;
    CHECK_EQUAL(0, std::system(("cp -r tables/. '" + dir + "'").c_str()));
    std::ofstream(dir + "/pose.toml", std::ios::app) << "\nsource = \"" << source << "\"\n";
  }
  ~TablesWithSource() { CHECK_EQUAL(0, std::system(("rm -rf '" + dir + "'").c_str())); }
};

sim::Scenario load(const char* path) {
  sim::Scenario sc;
  const sim::ScenarioError e = sim::load_scenario_file(path, sc);
  CHECK_TEXT(e.ok, e.text().c_str());
  return sc;
}

}  // namespace

TEST_GROUP(SilOnboard) {};

TEST(SilOnboard, LandingAWithTheOnboardHeightLandsOnTarget) {
  TablesWithSource tables("onboard_height");
  const sim::Scenario sc = load("tables/scenarios/landing_a.toml");
  sil::SilOptions opt;
  opt.tables_dir = tables.dir;
  opt.keep_traces = false;
  sil::SilReport r;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, r));
  STRCMP_EQUAL("landed_on_target", r.outcome.c_str());
  CHECK_TEXT(r.touchdown_lateral_err_m.ok(), r.touchdown_lateral_err_m.reason.c_str());
  CHECK(r.touchdown_lateral_err_m.value < 0.03);
  CHECK(r.estimate_vertical_err_m.ok());
  CHECK(std::fabs(r.estimate_vertical_err_m.value) < 0.015);  // the platform height bound
}

TEST(SilOnboard, OnboardWithoutAHorizontalSourceEndsInThePoseLossResponse) {
  TablesWithSource tables("onboard");
  sim::Scenario sc = load("tables/scenarios/landing_a.toml");
  sc.duration_s = 10.0;
  sil::SilOptions opt;
  opt.tables_dir = tables.dir;
  opt.keep_traces = false;
  sil::SilReport r;
  CHECK_EQUAL(0, sil::run_scenario(sc, opt, r));
  CHECK(r.outcome != "crashed");
  STRCMP_EQUAL("emergency", r.autonomy_outcome.c_str());
  CHECK_FALSE(r.safety.armed_at_end);        // the blind descent's bound cut the motors
  CHECK_FALSE(r.safety.pose_valid_at_end);   // the drift bound holds the state invalid
}

// MissionCore::config_valid leaves the common part's ranges to the schema: each value it no
// longer checks is refused by the table itself (row range or rule) before a table reaches the
// mission core, and the shipped table passes.
#include <CppUTest/TestHarness.h>

#include <string>

#include "autonomy_table.hpp"
#include "fsw/table.hpp"
#include "autonomy_table_text.hpp"

namespace {
using test_support::shipped_autonomy_table;
std::string with(const std::string& key, const std::string& value) { return test_support::autonomy_table_with(key, value); }
fsw::TableStatus load(const std::string& text) {
  fsw::Table t(autonomy::kAutonomyTableSchema);
  return t.load_string(text.c_str(), "autonomy.toml(test)");
}
}  // namespace

TEST_GROUP(AutonomySchemaRanges) {};

TEST(AutonomySchemaRanges, TheShippedTablePasses) { CHECK(load(shipped_autonomy_table()) == fsw::TableStatus::kOk); }

TEST(AutonomySchemaRanges, EachCommonRangeConfigValidNoLongerChecksIsTheSchemas) {
  const char* const kBad[][2] = {
      {"takeoff_alt_m", "0.2"},      {"takeoff_alt_m", "10.5"},      {"n_min", "1"},
      {"eps_horz_m", "0.0"},         {"eps_vert_m", "0.0"},          {"cutoff_m", "0.0"},
      {"min_sigma_m", "-0.1"},       {"max_draws", "0"},             {"max_draws", "65"},
      {"max_per_vantage", "0"},      {"v_des_mps", "0.0"},           {"v_des_mps", "1.1"},
      {"takeoff_timeout_s", "0.0"},  {"detection_timeout_s", "0.0"}, {"refinement_timeout_s", "0.0"},
      {"abort_timeout_s", "0.0"},    {"pose_loss_timeout_s", "0.0"}, {"vision_loss_timeout_s", "0.0"},
      {"max_sigma_m", "0.01"},  // below min_sigma_m: rule sigma_order
      {"search_y_m", "[0.0]"},  // a different length from search_x_m: rule search_lengths
      {"search_x_m", "[]"},     // no search point
  };
  for (const auto& kv : kBad) {
    const std::string what = std::string(kv[0]) + " = " + kv[1];
    CHECK_TEXT(load(with(kv[0], kv[1])) != fsw::TableStatus::kOk, (what + " was accepted").c_str());
  }
}

TEST(AutonomySchemaRanges, EachMissionRangeTheMissionsNoLongerCheckIsTheSchemas) {
  // LandingMission::invalid and IngressMission::invalid keep only the rules between keys.
  const char* const kBad[][2] = {
      {"landing.refine_speed_mps", "-0.1"},      {"landing.refine_speed_mps", "2.5"},      {"landing.radial_tol_m", "0.0"},
      {"landing.drop_settle_s", "-1.0"},         {"landing.drop_relax_after_s", "-1.0"},   {"landing.drop_predict_s", "2.5"},
      {"landing.approach_timeout_s", "0.0"},     {"landing.final_descent_timeout_s", "0.0"}, {"landing.seed_ring_radius_m", "0.6"},
      {"ingress.ingress_timeout_s", "0.0"},      {"ingress.vehicle_width_m", "0.0"},       {"ingress.fit_margin_m", "-0.1"},
      {"ingress.wall_standoff_m", "0.3"},        {"ingress.beyond_m", "0.0"},              {"ingress.transit_speed_mps", "0.0"},
      {"ingress.sweep_speed_mps", "2.5"},        {"ingress.ingress_max_dv_mps", "-0.1"},   {"ingress.search_speed_mps", "2.5"},
      {"ingress.ingress_max_range_m", "51.0"},   {"ingress.view_margin_m", "-0.1"},        {"ingress.pass_hold_m", "1.5"},
  };
  for (const auto& kv : kBad) {
    const std::string what = std::string(kv[0]) + " = " + kv[1];
    CHECK_TEXT(load(with(kv[0], kv[1])) != fsw::TableStatus::kOk, (what + " was accepted").c_str());
  }
}

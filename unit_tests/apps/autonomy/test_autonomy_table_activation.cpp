// autonomy app shell: a ground-activated table (EXEC.TABLE_LOAD + TABLE_ACTIVATE stage and
// release it) is taken only on the ground (the base's kOnGround policy); in the air it is
// refused whole with an event, and one the mission core's checks refuse never replaces the
// active table.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "autonomy_shell_rig.hpp"
#include "autonomy_table_text.hpp"

using namespace autonomy;

namespace {
using test_support::shipped_autonomy_table;
std::string with(const std::string& key, const std::string& value) { return test_support::autonomy_table_with(key, value); }
}  // namespace

TEST_GROUP_BASE(AutonomyGroundTable, test_support::AutonomyShellRig) {
  fsw::TableRegistry tables;
  fsw::Table* table = nullptr;
  std::string staged_path = "/tmp/autonomy_ground_" + std::to_string(::getpid()) + ".toml";

  void setup() override {
    open_autonomy(&tables, 100);
    // Its own table, then its read-only copy of the camera calibration (the field of view).
    CHECK_EQUAL(2u, tables.size());
    table = tables.table_at(0);
    STRCMP_EQUAL("autonomy.toml", table->schema().file);
  }
  void teardown() override {
    std::remove(staged_path.c_str());
    close_autonomy();
  }
  void pose(double z) { AutonomyShellRig::pose(0.0, 0.0, z); }
  // EXEC.TABLE_LOAD + EXEC.TABLE_ACTIVATE, as the executive's table service does them.
  fsw::TableStatus ground_load(const std::string& text) {
    std::ofstream(staged_path) << text;
    const fsw::TableStatus st = table->stage(staged_path.c_str(), ev, "autonomy");
    if (st == fsw::TableStatus::kOk) CHECK_TRUE(table->request_activate());
    return st;
  }
};

TEST(AutonomyGroundTable, OnTheGroundTheNextTakeoffFliesTheNewTable) {
  pose(0.0);
  step();
  const std::uint32_t crc0 = table->crc();
  CHECK(ground_load(with("takeoff_alt_m", "2.0")) == fsw::TableStatus::kOk);
  step();
  CHECK_FALSE(table->pending());
  CHECK(table->crc() != crc0);
  CHECK_TRUE(cap.contains("table taken in idle"));  // autonomy's event: mode and mission
  CHECK_TRUE(cap.contains("table activated, crc"));  // the base's (fsw::kEvtTableActivated)
  DOUBLES_EQUAL(2.0, app->params().sm.common.takeoff_alt_m, 1e-12);
  send(kFcTakeoff);
  const AutonomyStatusPkt s = step();
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), s.mode);
  DOUBLES_EQUAL(2.0, s.setpoint_m[2], 1e-9);  // the shipped table climbs to 1.5 m
}

TEST(AutonomyGroundTable, InTheAirATableIsRefusedWholeAndNothingStaysPending) {
  pose(0.0);
  step();
  send(kFcTakeoff);
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), step().mode);
  const std::uint32_t crc0 = table->crc();
  CHECK(ground_load(with("takeoff_alt_m", "2.0")) == fsw::TableStatus::kOk);
  const AutonomyStatusPkt s = step();
  CHECK_FALSE(table->pending());
  CHECK_EQUAL(crc0, table->crc());
  CHECK_TRUE(cap.contains("ground table refused: autonomy takes a table only on the ground"));
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), s.mode);
  DOUBLES_EQUAL(1.5, s.setpoint_m[2], 1e-9);  // still climbing to the active table's height
  DOUBLES_EQUAL(1.5, app->params().sm.common.takeoff_alt_m, 1e-12);
}

TEST(AutonomyGroundTable, ATableTheMissionCoreRefusesKeepsTheActiveOne) {
  pose(0.0);
  step();
  const std::uint32_t crc0 = table->crc();
  // Passes the schema (range, cross rules) but not MissionCore::config_valid.
  CHECK(ground_load(with("landing.drop_radial_tol_m", "0.1")) == fsw::TableStatus::kOk);
  step();
  CHECK_FALSE(table->pending());
  CHECK_EQUAL(crc0, table->crc());
  CHECK_TRUE(cap.contains("ground table refused: drop_radial_tol_m"));
  DOUBLES_EQUAL(0.008, app->params().sm.landing.drop_radial_tol_m, 1e-12);
}

TEST(AutonomyGroundTable, AnOutOfRangeTableNeverReachesTheApp) {
  CHECK(ground_load(with("takeoff_alt_m", "50.0")) == fsw::TableStatus::kOutOfRange);
  CHECK_FALSE(table->pending());
  step();
  DOUBLES_EQUAL(1.5, app->params().sm.common.takeoff_alt_m, 1e-12);
}

// The one declaration (autonomy_params.hpp) fills each part's struct from that part's rows,
// types the plan (mission name, search arrays) and keeps the cross-field rules.
TEST_GROUP(AutonomyTableRead) {
  AutonomyParams read(const std::string& text, fsw::TableStatus expect = fsw::TableStatus::kOk) {
    fsw::Table t(kAutonomyTableSchema);
    CHECK(t.load_string(text.c_str(), "autonomy.toml(test)") == expect);
    AutonomyParams p{};
    if (expect == fsw::TableStatus::kOk) {
      CHECK_TRUE(t.activate());
      CHECK_TRUE(read_params(t.active(), p));
    }
    return p;
  }
};

TEST(AutonomyTableRead, ShippedTableFillsEveryPart) {
  const AutonomyParams p = read(shipped_autonomy_table());
  CHECK(p.sm.common.mission == MissionKind::kLanding);
  CHECK_EQUAL(5u, p.sm.common.search_count);
  DOUBLES_EQUAL(2.5, p.sm.common.search_m[2][0], 1e-12);
  DOUBLES_EQUAL(1.0, p.sm.common.search_m[2][1], 1e-12);
  DOUBLES_EQUAL(1.5, p.sm.common.search_m[2][2], 1e-12);
  DOUBLES_EQUAL(90.0, p.sm.common.detection_timeout_s, 1e-12);  // common
  CHECK_EQUAL(24u, p.sm.common.refine.n_min);                    // refine
  CHECK_TRUE(p.sm.landing.gear_yaw_robust);                       // landing
  DOUBLES_EQUAL(1.3, p.sm.landing.refine_height_m, 1e-12);
  DOUBLES_EQUAL(4.0, p.sm.ingress.ingress_max_range_m, 1e-12);  // ingress
  DOUBLES_EQUAL(0.05, p.sm.ingress.pass_hold_m, 1e-12);         // ingress, left at its default
  CHECK_EQUAL(1000000u, p.app.hk_period_us);                    // app, left at its default
  const char* why = nullptr;
  CHECK_TRUE(MissionCore::config_valid(p.sm, &why));
}

TEST(AutonomyTableRead, IngressMissionIsTyped) {
  std::string t = shipped_autonomy_table();
  t.replace(t.find("mission = \"landing\""), std::strlen("mission = \"landing\""), "mission = \"ingress\"");
  CHECK(read(t).sm.common.mission == MissionKind::kIngress);
}

TEST(AutonomyTableRead, CrossRulesStillRefuse) {
  read(with("search_z_m", "[1.5, 1.5]"), fsw::TableStatus::kRuleFailed);
  read(with("landing.threshold_height_m", "1.5"), fsw::TableStatus::kRuleFailed);
  read(with("max_sigma_m", "0.1"), fsw::TableStatus::kRuleFailed);
  std::string t = shipped_autonomy_table();
  t.replace(t.find("mission = \"landing\""), std::strlen("mission = \"landing\""), "mission = \"takeoff\"");
  read(t, fsw::TableStatus::kRuleFailed);
}

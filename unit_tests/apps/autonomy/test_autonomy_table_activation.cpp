// autonomy app shell: a ground-activated table (EXEC.TABLE_LOAD + TABLE_ACTIVATE stage and
// release it) is taken only on the ground; in the air it is refused whole with an event, and
// one the mission core's checks refuse never replaces the active table.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "autonomy_shell_rig.hpp"

using namespace autonomy;

namespace {
std::string shipped_table() { return test_support::read_text("tables/autonomy.toml"); }
// The shipped table with one "key = value" line replaced (appended when the table leaves the
// key at its default).
std::string with(const std::string& key, const std::string& value) {
  std::string t = shipped_table();
  const std::size_t at = t.find("\n" + key + " ");
  if (at == std::string::npos) return t + key + " = " + value + "\n";
  const std::size_t eol = t.find('\n', at + 1);
  t.replace(at + 1, eol - at - 1, key + " = " + value);
  return t;
}
}  // namespace

TEST_GROUP_BASE(AutonomyGroundTable, test_support::AutonomyShellRig) {
  fsw::TableRegistry tables;
  fsw::Table* table = nullptr;
  std::string staged_path = "/tmp/autonomy_ground_" + std::to_string(::getpid()) + ".toml";

  void setup() override {
    open_autonomy(&tables, 100);
    CHECK_EQUAL(1u, tables.size());
    table = tables.table_at(0);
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
  CHECK_TRUE(cap.contains("table activated in idle"));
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
  CHECK_TRUE(cap.contains("ground table refused in takeoff"));
  CHECK_EQUAL(static_cast<int>(Mode::kTakeoff), s.mode);
  DOUBLES_EQUAL(1.5, s.setpoint_m[2], 1e-9);  // still climbing to the active table's height
  DOUBLES_EQUAL(1.5, app->params().sm.common.takeoff_alt_m, 1e-12);
}

TEST(AutonomyGroundTable, ATableTheMissionCoreRefusesKeepsTheActiveOne) {
  pose(0.0);
  step();
  const std::uint32_t crc0 = table->crc();
  // Passes the schema (range, cross rules) but not MissionCore::config_valid.
  CHECK(ground_load(with("drop_radial_tol_m", "0.1")) == fsw::TableStatus::kOk);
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

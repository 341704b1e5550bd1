#include <CppUTest/TestHarness.h>

#include "fsw/table.hpp"
#include "heartbeat_logic.hpp"
#include "heartbeat_table.hpp"

TEST_GROUP(HeartbeatLogic) {
  heartbeat::HeartbeatLogic logic;
  heartbeat::Params p;
  void setup() override {
    p.nominal_rate_hz = 10.0;
    p.late_tolerance = 0.5;
    p.beat_divisor = 3;
    p.hk_divisor = 1;
    logic.configure(p);
  }
};

TEST(HeartbeatLogic, BeatsEveryNthCycle) {
  int beats = 0;
  for (int i = 0; i < 9; ++i) beats += logic.step(static_cast<std::uint64_t>(i) * 100000).beat ? 1 : 0;
  CHECK_EQUAL(3, beats);
  CHECK_EQUAL(3u, logic.beats());
  CHECK_EQUAL(9u, logic.cycles());
}

TEST(HeartbeatLogic, FlagsCyclesBeyondTolerance) {
  logic.step(0);
  CHECK_FALSE(logic.step(100000).late);       // on time
  CHECK_FALSE(logic.step(250000).late);       // 150 ms: exactly at limit 1.5 * 100 ms
  const heartbeat::StepResult r = logic.step(400001);  // 150.001 ms
  CHECK_TRUE(r.late);
  CHECK_EQUAL(150001u, r.interval_us);
  CHECK_EQUAL(1u, logic.late_cycles());
  CHECK_EQUAL(150001u, logic.max_interval_us());
  logic.reset_counters();
  CHECK_EQUAL(0u, logic.late_cycles());
  CHECK_EQUAL(0u, logic.max_interval_us());
}

TEST(HeartbeatLogic, FirstCycleHasNoInterval) {
  const heartbeat::StepResult r = logic.step(123456);
  CHECK_EQUAL(0u, r.interval_us);
  CHECK_FALSE(r.late);
}

TEST(HeartbeatLogic, ShippedTableValidatesAndMapsToParams) {
  fsw::Table t(heartbeat::kTableSchema);
  CHECK(fsw::TableStatus::kOk == t.load("tables/heartbeat.toml"));
  CHECK_TRUE(t.activate());
  heartbeat::Params q;
  CHECK_TRUE(heartbeat::read_params(t.active(), q));
  DOUBLES_EQUAL(1.0, q.nominal_rate_hz, 0);
  STRCMP_EQUAL("heartbeat", q.label);
}

TEST(HeartbeatLogic, CrossRuleRejectsHkSlowerThanBeats) {
  fsw::Table t(heartbeat::kTableSchema);
  CHECK(fsw::TableStatus::kRuleFailed ==
        t.load_string("nominal_rate_hz = 1.0\nlate_tolerance = 0.2\nbeat_divisor = 2\nhk_divisor = 5\nlabel = \"x\"\n",
                      "hb.toml"));
  STRCMP_CONTAINS("hk_not_slower_than_beats", t.last_error());
}

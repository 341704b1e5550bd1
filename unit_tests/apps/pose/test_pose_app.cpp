// pose app shell: a table activated from the ground (EXEC.TABLE_LOAD/ACTIVATE stage it and
// release it; the app swaps it in at the start of its next cycle) changes the gates the
// vehicle state is judged by, keeps the state it has, and an invalid table never reaches it.
#include <CppUTest/TestHarness.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"
#include "fsw/table.hpp"
#include "pose_app.hpp"

namespace {
std::string tmpdir() {
  char t[] = "/tmp/pose_app_XXXXXX";
  const char* d = mkdtemp(t);
  return d ? d : "/tmp";
}

std::string table_text(long stale_us, double max_speed_mps) {
  return "stale_timeout_us = " + std::to_string(stale_us) + "\nmax_speed_mps = " + std::to_string(max_speed_mps) +
         "\njump_margin_m = 0.05\nmax_rate_radps = 10.0\njump_margin_rad = 0.1\nreacquire_count = 5\n"
         "velocity_tau_s = 0.03\nquat_norm_tol = 0.05\nhk_period_us = 1000000\n";
}

// A mocap stream the test feeds by hand: one sample per call of give().
struct Source final : fsw::dev::PoseSource {
  bool fresh = false;
  fsw::dev::PoseSample s{};
  void give(std::uint64_t t_us, double x_m) {
    s = fsw::dev::PoseSample{};
    s.time_us = t_us;
    s.frame_number = static_cast<std::uint32_t>(t_us / 10000);
    s.position_m[0] = x_m;
    s.position_m[2] = 1.0;
    fresh = true;
  }
  fsw::dev::DevStatus poll(fsw::dev::PoseSample& out) override {
    if (!fresh) return fsw::dev::DevStatus::kNoData;
    fresh = false;
    out = s;
    return fsw::dev::DevStatus::kOk;
  }
};

struct Rig {
  std::string dir = tmpdir();
  fsw::LockstepClock clock{0};
  std::unique_ptr<fsw::SoftwareBus> sb{new fsw::SoftwareBus()};
  std::unique_ptr<fsw::EventService> events;
  fsw::EventCapture capture;
  fsw::AppContext ctx;
  Source src;
  fsw::TableRegistry tables;
  std::unique_ptr<fsw::TableRegistrationScope> scope{new fsw::TableRegistrationScope(tables, "pose")};
  pose::PoseApp app;
  fsw::Table* table = nullptr;

  Rig() {
    scope.reset();
    fsw::EventConfig ec;
    ec.console = false;
    ec.burst = 100;
    events.reset(new fsw::EventService(sb.get(), &clock, ec));
    events->add_sink(&capture);
    ctx.sb = sb.get();
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.tables_dir = dir.c_str();
    ctx.devices.pose = &src;
    std::ofstream(dir + "/pose.toml") << table_text(50000, 6.0);
    app.attach(ctx);
    CHECK(app.init(ctx) == fsw::Status::kOk);
    CHECK_EQUAL(1u, tables.size());
    table = tables.table_at(0);
  }
  ~Rig() { CHECK_EQUAL(0, std::system(("rm -rf '" + dir + "'").c_str())); }

  // One 100 Hz cycle at t_us, with a sample taken then (or none).
  void cycle(std::uint64_t t_us, bool sample, double x_m = 0.0) {
    clock.advance_to(t_us);
    if (sample) src.give(t_us, x_m);
    app.cycle(t_us);
  }
  fsw::TableStatus ground_load(const std::string& text) {
    std::ofstream(dir + "/ground.toml") << text;
    const fsw::TableStatus st = table->stage((dir + "/ground.toml").c_str(), events.get(), "pose");
    if (st == fsw::TableStatus::kOk) CHECK_TRUE(table->request_activate());
    return st;
  }
};
}  // namespace

TEST_GROUP(PoseApp) {};

TEST(PoseApp, GroundTableTakesEffectAtTheNextCycleAndKeepsTheState) {
  Rig r;
  std::uint64_t t = 0;
  for (int i = 0; i < 10; ++i) r.cycle(t += 10000, true);
  CHECK_TRUE(r.app.monitor().state().valid);
  const std::uint32_t accepted = r.app.monitor().counters().accepted;
  const std::uint32_t crc0 = r.table->crc();

  // Longer stale bound from the ground: a 100 ms mocap gap no longer makes the state stale.
  CHECK(r.ground_load(table_text(200000, 6.0)) == fsw::TableStatus::kOk);
  CHECK_TRUE(r.table->pending());
  r.cycle(t += 10000, true);
  CHECK_FALSE(r.table->pending());
  CHECK(r.table->crc() != crc0);
  CHECK_EQUAL(200000u, r.app.params().stale_timeout_us);
  CHECK_TRUE(r.capture.contains("table activated"));
  CHECK_EQUAL(1u, r.capture.count_id(fsw::kEvtTableActivated, "pose"));
  CHECK_TRUE(r.app.monitor().state().valid);                         // not re-seeded
  CHECK_EQUAL(accepted + 1, r.app.monitor().counters().accepted);  // counters kept
  for (int i = 0; i < 10; ++i) r.cycle(t += 10000, false);           // 100 ms without a sample
  CHECK_TRUE(r.app.monitor().state().valid);
  CHECK_EQUAL(0u, r.capture.count_id(pose::kEvPoseStale, "pose"));

  // Back to 50 ms: the same gap is stale again, with its event.
  r.cycle(t += 10000, true);
  CHECK(r.ground_load(table_text(50000, 6.0)) == fsw::TableStatus::kOk);
  for (int i = 0; i < 10; ++i) r.cycle(t += 10000, false);
  CHECK_FALSE(r.app.monitor().state().valid);
  CHECK_EQUAL(1u, r.capture.count_id(pose::kEvPoseStale, "pose"));
}

TEST(PoseApp, ANewJumpGateJudgesTheNextSample) {
  Rig r;
  std::uint64_t t = 0;
  for (int i = 0; i < 5; ++i) r.cycle(t += 10000, true, 0.0);
  // 0.2 m in 10 ms: beyond the 6 m/s gate (0.06 m + 0.05 m margin).
  r.cycle(t += 10000, true, 0.20);
  CHECK_EQUAL(1u, r.app.monitor().counters().rejected_jump);
  CHECK(r.ground_load(table_text(50000, 20.0)) == fsw::TableStatus::kOk);
  // 0.3 m from the last accepted sample in 20 ms: outside 6 m/s (0.17 m), inside 20 m/s (0.45 m).
  r.cycle(t += 10000, true, 0.30);
  CHECK_EQUAL(1u, r.app.monitor().counters().rejected_jump);
  DOUBLES_EQUAL(0.3, r.app.monitor().state().position_m[0], 1e-9);
}

TEST(PoseApp, AnInvalidGroundTableIsRefusedAndTheActiveOneStays) {
  Rig r;
  const std::uint32_t crc0 = r.table->crc();
  // Breaks the cross rule (stale bound under two 100 Hz samples) and a range.
  CHECK(r.ground_load(table_text(10000, 6.0)) == fsw::TableStatus::kRuleFailed);
  CHECK(r.ground_load(table_text(50000, 99.0)) == fsw::TableStatus::kOutOfRange);
  CHECK_FALSE(r.table->pending());
  CHECK_EQUAL(2u, r.table->reject_count());
  r.cycle(10000, true);
  CHECK_EQUAL(crc0, r.table->crc());
  CHECK_EQUAL(50000u, r.app.params().stale_timeout_us);
  CHECK_EQUAL(0u, r.capture.count_id(fsw::kEvtTableActivated, "pose"));
  CHECK_TRUE(r.capture.contains("stale_timeout_us"));
}

// The heartbeat app shell through its real interfaces: bus, events, table, commands.
#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "fsw/app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"
#include "heartbeat_app.hpp"

namespace {
template <typename Cmd>
Cmd make_cmd(std::uint8_t fc) {
  Cmd c;
  std::memset(&c, 0, sizeof c);
  fsw::init_cmd(c, heartbeat::kCmdMid, fc);
  return c;
}
}  // namespace

TEST_GROUP(HeartbeatApp) {
  fsw::SoftwareBus* sb;
  fsw::LockstepClock* clock;
  fsw::EventService* ev;
  fsw::EventCapture* cap;
  fsw::AppContext ctx;
  std::unique_ptr<heartbeat::HeartbeatApp> app;
  fsw::PipeId tlm;
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;

  void setup() override {
    sb = new fsw::SoftwareBus();
    clock = new fsw::LockstepClock(0);
    fsw::EventConfig cfg;
    cfg.console = false;
    cfg.burst = 100;
    ev = new fsw::EventService(sb, clock, cfg);
    cap = new fsw::EventCapture();
    ev->add_sink(cap);
    ctx.sb = sb;
    ctx.events = ev;
    ctx.clock = clock;
    ctx.tables_dir = "tables";
    app.reset(new heartbeat::HeartbeatApp());
    app->attach(ctx);
    CHECK(fsw::Status::kOk == app->init(ctx));
    sb->create_pipe("TLM", 32, tlm);
    sb->subscribe(tlm, heartbeat::kHkMid, 16);
    sb->subscribe(tlm, heartbeat::kBeatMid, 16);
  }
  void teardown() override {
    app.reset();
    delete cap;
    delete ev;
    delete clock;
    delete sb;
  }
  template <typename Cmd>
  void send(const Cmd& c) {
    CHECK(fsw::SbStatus::kOk == sb->publish(&c, sizeof c));
  }
  void run_cycle(std::uint64_t t) {
    clock->advance_to(t);
    app->cycle(t);
  }
  heartbeat::HkPacket last_hk() {
    heartbeat::HkPacket hk;
    std::memset(&hk, 0, sizeof hk);
    while (sb->receive(tlm, rx, sizeof rx, len) == fsw::SbStatus::kOk) {
      if (fsw::get_msg_id(rx) == heartbeat::kHkMid) std::memcpy(&hk, rx, sizeof hk);
    }
    return hk;
  }
};

TEST(HeartbeatApp, PublishesBeatAndHousekeepingEachCycle) {
  run_cycle(0);
  run_cycle(1000000);
  int beats = 0, hks = 0;
  heartbeat::BeatPacket beat;
  while (sb->receive(tlm, rx, sizeof rx, len) == fsw::SbStatus::kOk) {
    if (fsw::get_msg_id(rx) == heartbeat::kBeatMid) {
      std::memcpy(&beat, rx, sizeof beat);
      ++beats;
    }
    if (fsw::get_msg_id(rx) == heartbeat::kHkMid) ++hks;
  }
  CHECK_EQUAL(2, beats);
  CHECK_EQUAL(2, hks);
  CHECK_EQUAL(2u, beat.beat_number);
  CHECK_EQUAL(1000000u, beat.interval_us);
  STRCMP_EQUAL("heartbeat", beat.label);
  CHECK_EQUAL(1000000u, fsw::get_timestamp_us(&beat));
  CHECK_EQUAL(2u, cap->count_id(heartbeat::kEvtBeat));
}

TEST(HeartbeatApp, NoopAndResetCounters) {
  send(make_cmd<heartbeat::NoArgsCmd>(fsw::kFcNoop));
  run_cycle(0);
  heartbeat::HkPacket hk = last_hk();
  CHECK_EQUAL(1, hk.common.cmd_count);
  CHECK_EQUAL(0, hk.common.cmd_error_count);
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtNoop, "heartbeat"));
  CHECK_EQUAL(app->table().crc(), hk.common.table_crc);
  send(make_cmd<heartbeat::NoArgsCmd>(fsw::kFcResetCounters));
  run_cycle(1000000);
  hk = last_hk();
  CHECK_EQUAL(0, hk.common.cmd_count);
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtResetCounters, "heartbeat"));
}

TEST(HeartbeatApp, BadCommandsCountErrorsAndRaiseEvents) {
  // Bad checksum.
  heartbeat::NoArgsCmd c = make_cmd<heartbeat::NoArgsCmd>(fsw::kFcNoop);
  c.hdr.checksum ^= 0x5A;
  send(c);
  // Wrong length for SET_LABEL (a no-args packet with its fc).
  send(make_cmd<heartbeat::NoArgsCmd>(heartbeat::kFcSetLabel));
  // Unknown function code.
  send(make_cmd<heartbeat::NoArgsCmd>(77));
  // No-op with a payload (length must be exactly 8).
  send(make_cmd<heartbeat::SetLabelCmd>(fsw::kFcNoop));
  run_cycle(0);
  const heartbeat::HkPacket hk = last_hk();
  CHECK_EQUAL(0, hk.common.cmd_count);
  CHECK_EQUAL(4, hk.common.cmd_error_count);
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtCmdBadChecksum));
  CHECK_EQUAL(2u, cap->count_id(fsw::kEvtCmdBadLength));
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtCmdBadFc));
}

TEST(HeartbeatApp, TruncatedAndMismatchedPacketsRejectedBeforeParsing) {
  std::uint8_t buf[4] = {0x18, 0x10, 0xC0, 0x00};
  CHECK_FALSE(app->dispatch_command(buf, sizeof buf));
  heartbeat::NoArgsCmd c = make_cmd<heartbeat::NoArgsCmd>(fsw::kFcNoop);
  CHECK_FALSE(app->dispatch_command(&c, sizeof c - 1));  // header says 8, got 7
  heartbeat::NoArgsCmd other;
  fsw::init_cmd(other, fsw::make_cmd_mid(0x020), fsw::kFcNoop);
  CHECK_FALSE(app->dispatch_command(&other, sizeof other));
  CHECK_FALSE(app->dispatch_command(nullptr, 8));
  CHECK_EQUAL(4, app->cmd_error_count());
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtCmdBadMid));
}

namespace {
// A ground table the way EXEC.TABLE_LOAD + EXEC.TABLE_ACTIVATE hand it over: validated into
// the inactive buffer, held, then released to the app's next cycle.
fsw::TableStatus ground_table(heartbeat::HeartbeatApp& app, fsw::EventService* ev, const char* text) {
  const char* file = "/tmp/hb_test_ground.toml";
  std::FILE* f = std::fopen(file, "w");
  CHECK(f != nullptr);
  std::fputs(text, f);
  std::fclose(f);
  fsw::Table& t = const_cast<fsw::Table&>(app.table());
  const fsw::TableStatus st = t.stage(file, ev, "heartbeat");
  if (st == fsw::TableStatus::kOk) CHECK_TRUE(t.request_activate());
  std::remove(file);
  return st;
}
}  // namespace

TEST(HeartbeatApp, GroundTableActivatesAtTheNextCycle) {
  const std::uint32_t old_crc = app->table().crc();
  // Only what differs from the defaults: the rest is declared in heartbeat_table.hpp.
  CHECK(fsw::TableStatus::kOk == ground_table(*app, ev, "beat_divisor = 2\nlabel = \"fast\"\n"));
  STRCMP_EQUAL("heartbeat", app->logic().params().label);
  CHECK_TRUE(app->table().pending());
  run_cycle(0);  // the safe point at the start of the cycle
  STRCMP_EQUAL("fast", app->logic().params().label);
  CHECK_TRUE(old_crc != app->table().crc());
  CHECK_EQUAL(2, app->logic().params().beat_divisor);
  DOUBLES_EQUAL(1.0, app->logic().params().nominal_rate_hz, 0);  // default
  CHECK_EQUAL(2u, cap->count_id(fsw::kEvtTableActivated, "heartbeat"));  // the start-up table, then this one
}

TEST(HeartbeatApp, BadGroundTableKeepsActiveTable) {
  const std::uint32_t crc = app->table().crc();
  CHECK(fsw::TableStatus::kOutOfRange == ground_table(*app, ev, "nominal_rate_hz = 900.0\n"));
  run_cycle(0);
  run_cycle(1000000);
  CHECK_EQUAL(crc, app->table().crc());
  const heartbeat::HkPacket hk = last_hk();
  CHECK_EQUAL(1u, hk.table_rejects);
  CHECK_EQUAL(1u, cap->count_id(fsw::kTableRejectEventId, "heartbeat"));
  CHECK_TRUE(cap->contains("'nominal_rate_hz' out of range"));
}

TEST(HeartbeatApp, ActiveTableDumpsToReloadableToml) {
  CHECK_TRUE(app->table().dump("/tmp/hb_dump_test.toml"));
  fsw::Table t(heartbeat::kTableSchema);
  CHECK(fsw::TableStatus::kOk == t.load("/tmp/hb_dump_test.toml"));
  t.activate();
  CHECK_EQUAL(app->table().crc(), t.crc());
  std::remove("/tmp/hb_dump_test.toml");
}

TEST(HeartbeatApp, LateCycleRaisesErrorEvent) {
  run_cycle(0);
  run_cycle(1500000);  // 1.5 s after the previous one, tolerance 1.2 s
  CHECK_EQUAL(1u, cap->count_id(heartbeat::kEvtLate));
}

TEST(HeartbeatApp, InitFailsOnMissingTable) {
  fsw::AppContext bad = ctx;
  bad.tables_dir = "/nonexistent";
  heartbeat::HeartbeatApp other;
  other.attach(bad);
  CHECK(fsw::Status::kError == other.init(bad));
}

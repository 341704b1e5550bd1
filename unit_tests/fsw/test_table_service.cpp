// Executive table service (EXEC.TABLE_LOAD / TABLE_ACTIVATE / TABLE_DUMP, EXEC.TABLE_HK)
// exercised end to end with the real heartbeat app on the lockstep clock.
#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "fsw/executive.hpp"
#include "heartbeat_app.hpp"
#include "heartbeat_table.hpp"

namespace {

void write(const std::string& path, const char* text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  CHECK(f != nullptr);
  std::fputs(text, f);
  std::fclose(f);
}

// exec before heartbeat in the same minor frame, both at 10 Hz.
const char* kSchedule =
    "minor_frame_hz = 200\nminor_frames = 200\n"
    "[[entry]]\napp = \"exec\"\nrate_hz = 10\nbudget_us = 5000\n"
    "[[entry]]\napp = \"heartbeat\"\nrate_hz = 10\nbudget_us = 5000\n"
    "[[entry]]\napp = \"lazy\"\nrate_hz = 10\nbudget_us = 5000\n"
    "[[entry]]\napp = \"picky\"\nrate_hz = 10\nbudget_us = 5000\n";
const char* kStartup =
    "[frame_pool]\nslots = 1\nwidth = 16\nheight = 16\n[[app]]\nname = \"heartbeat\"\n[[app]]\nname = \"lazy\"\n[[app]]\nname = \"picky\"\n";
const char* kHbStart =
    "nominal_rate_hz = 10.0\nlate_tolerance = 0.5\nbeat_divisor = 1\nhk_divisor = 1\nlabel = \"original\"\n"
    "beat_events = false\n";
const char* kHbNew =
    "nominal_rate_hz = 10.0\nlate_tolerance = 0.5\nbeat_divisor = 2\nhk_divisor = 1\nlabel = \"relabelled\"\n"
    "beat_events = false\n";
// Cross-field rule violation: hk_divisor > beat_divisor.
const char* kHbBad =
    "nominal_rate_hz = 10.0\nlate_tolerance = 0.5\nbeat_divisor = 1\nhk_divisor = 5\nlabel = \"bad\"\n";

// An app that, like several flight apps, activates its table only in init: a ground
// activation is never taken, and the executive must say so instead of waiting silently.
const fsw::ParamDesc kLazyParams[] = {{"gain", fsw::ParamType::kFloat, "", 0.0, 10.0, true, "a gain"}};
const fsw::TableSchema kLazySchema = {"lazy_tbl", "lazy.toml", "test table", kLazyParams, 1, nullptr, 0};
class LazyApp final : public fsw::App {
 public:
  LazyApp() : fsw::App("lazy"), table_(kLazySchema) {}
  fsw::Status init(fsw::AppContext& ctx) override {
    char path[160];
    if (!table_path(kLazySchema.file, path, sizeof path)) return fsw::Status::kError;
    return (table_.load(path, ctx.events, name()) == fsw::TableStatus::kOk && table_.activate()) ? fsw::Status::kOk
                                                                                                 : fsw::Status::kError;
  }
  void cycle(std::uint64_t) override {}

 private:
  fsw::Table table_;
};
std::unique_ptr<fsw::App> make_lazy() { return std::make_unique<LazyApp>(); }

// An app that checks a ground table at its cycle and refuses it (as ci and to refuse a table
// that changes a start-up-only setting): the active table stays, and the executive must
// report the refusal, not an activation.
const fsw::TableSchema kPickySchema = {"picky_tbl", "picky.toml", "test table", kLazyParams, 1, nullptr, 0};
class PickyApp final : public fsw::App {
 public:
  PickyApp() : fsw::App("picky"), table_(kPickySchema) {}
  fsw::Status init(fsw::AppContext& ctx) override {
    char path[160];
    if (!table_path(kPickySchema.file, path, sizeof path)) return fsw::Status::kError;
    return (table_.load(path, ctx.events, name()) == fsw::TableStatus::kOk && table_.activate()) ? fsw::Status::kOk
                                                                                                 : fsw::Status::kError;
  }
  void cycle(std::uint64_t) override {
    if (!table_.pending()) return;
    table_.discard_pending();
    event(20, fsw::EventType::kError, "ground table refused: gain is fixed at start-up");
  }

 private:
  fsw::Table table_;
};
std::unique_ptr<fsw::App> make_picky() { return std::make_unique<PickyApp>(); }

// One table's entry of TABLES.HK.
struct TableEntry {
  std::uint32_t active_crc = 0, loads = 0, rejects = 0, activations = 0;
  int last_result = -1, staged = -1, pending = -1;
  int count = 0;
  std::string names;
};

struct Seen {
  int beats = 0;
  std::string last_label;
  std::uint32_t hb_crc = 0;
  bool got_hb_hk = false;
  TableEntry tbl;
  bool got_tbl = false;
  fsw::ExecHkPacket exec{};
};

}  // namespace

TEST_GROUP(TableService) {
  std::string dir;
  fsw::AppRegistry reg;
  fsw::EventCapture cap;
  std::string staging, dump;
  fsw::Executive* exec = nullptr;
  fsw::PipeId pipe = fsw::kInvalidPipe;

  void setup() override {
    char tmpl[] = "/tmp/fsw_tblsvc_test_XXXXXX";
    CHECK(mkdtemp(tmpl) != nullptr);
    dir = tmpl;
    staging = dir + "/staging";
    dump = dir + "/dump";
    CHECK_EQUAL(0, mkdir(staging.c_str(), 0755));
    write(dir + "/schedule.toml", kSchedule);
    write(dir + "/startup.toml", kStartup);
    write(dir + "/heartbeat.toml", kHbStart);
    write(staging + "/hb_new.toml", kHbNew);
    write(staging + "/hb_bad.toml", kHbBad);
    write(dir + "/lazy.toml", "gain = 1.0\n");
    write(staging + "/lazy2.toml", "gain = 2.0\n");
    write(dir + "/picky.toml", "gain = 1.0\n");
    write(staging + "/picky2.toml", "gain = 2.0\n");
    CHECK_TRUE(reg.add("heartbeat", &heartbeat::make_app));
    CHECK_TRUE(reg.add("lazy", &make_lazy));
    CHECK_TRUE(reg.add("picky", &make_picky));
    fsw::ExecOptions o;
    o.tables_dir = dir.c_str();
    o.staging_dir = staging.c_str();
    o.dump_dir = dump.c_str();
    o.lockstep = true;
    o.events.console = false;
    o.events.burst = 50;
    exec = new fsw::Executive(reg, o);
    exec->events().add_sink(&cap);
    CHECK(fsw::Status::kOk == exec->start());
    CHECK_EQUAL(3u, exec->apps_started());
    fsw::SoftwareBus& sb = exec->sb();
    CHECK(sb.create_pipe("TEST_TBL", 64, pipe) == fsw::SbStatus::kOk);
    CHECK(sb.subscribe(pipe, heartbeat::kBeatMid, 32) == fsw::SbStatus::kOk);
    CHECK(sb.subscribe(pipe, heartbeat::kHkMid, 32) == fsw::SbStatus::kOk);
    CHECK(sb.subscribe(pipe, fsw::kTablesHkMid, 32) == fsw::SbStatus::kOk);
    CHECK(sb.subscribe(pipe, fsw::kExecHkMid, 32) == fsw::SbStatus::kOk);
  }
  void teardown() override {
    delete exec;
    exec = nullptr;
    for (const char* f : {"/schedule.toml", "/startup.toml", "/heartbeat.toml", "/staging/hb_new.toml",
                          "/staging/hb_bad.toml", "/lazy.toml", "/staging/lazy2.toml", "/picky.toml", "/staging/picky2.toml", "/dump/heartbeat.toml", "/dump/hb_copy.toml"}) {
      std::remove((dir + f).c_str());
    }
    rmdir(staging.c_str());
    rmdir(dump.c_str());
    rmdir(dir.c_str());
  }

  void send(std::uint8_t fc, const char* table, const char* file, std::size_t len = 0) {
    fsw::ExecTableFileCmd c;
    std::memset(&c, 0, sizeof c);
    const std::size_t n = len ? len : (file ? sizeof(fsw::ExecTableFileCmd) : sizeof(fsw::ExecTableCmd));
    fsw::init_packet(&c, fsw::kExecCmdMid, n);
    fsw::set_function_code(&c, fc);
    std::snprintf(c.table, sizeof c.table, "%s", table);
    if (file) std::snprintf(c.file, sizeof c.file, "%s", file);
    fsw::set_checksum(&c, n);
    CHECK(fsw::SbStatus::kOk == exec->sb().publish(&c, n));
  }

  // Drain the test pipe, run for duration, collect what was published during it.
  Seen run(std::uint64_t duration_us) {
    drain();
    exec->run_lockstep(duration_us);
    return drain();
  }
  Seen drain() {
    Seen s;
    alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
    std::size_t len = 0;
    while (exec->sb().receive(pipe, rx, sizeof rx, len) == fsw::SbStatus::kOk) {
      const fsw::MsgId mid = fsw::get_msg_id(rx);
      if (mid == heartbeat::kBeatMid) {
        heartbeat::BeatPacket b;
        std::memcpy(&b, rx, sizeof b);
        ++s.beats;
        s.last_label = b.label;
      } else if (mid == heartbeat::kHkMid) {
        heartbeat::HkPacket h;
        std::memcpy(&h, rx, sizeof h);
        s.hb_crc = h.common.table_crc;
        s.got_hb_hk = true;
      } else if (mid == fsw::kTablesHkMid) {
        fsw::TablesHkPacket t;
        std::memcpy(&t, rx, sizeof t);
        // heartbeat is started first: entry 0.
        s.tbl.names.assign(t.names, strnlen(t.names, sizeof t.names));
        s.tbl.count = t.count;
        s.tbl.active_crc = t.active_crc[0];
        s.tbl.loads = t.loads[0];
        s.tbl.rejects = t.rejects[0];
        s.tbl.activations = t.activations[0];
        s.tbl.last_result = t.last_result[0];
        s.tbl.staged = t.staged[0];
        s.tbl.pending = t.pending[0];
        s.got_tbl = true;
      } else if (mid == fsw::kExecHkMid) {
        std::memcpy(&s.exec, rx, sizeof s.exec);
      }
    }
    return s;
  }
  const fsw::Table& hb_table() {
    const int idx = exec->table_registry().find("heartbeat");
    CHECK(idx >= 0);
    return *exec->table_registry().table_at(static_cast<std::size_t>(idx));
  }
};

TEST(TableService, EveryAppTableIsRegisteredByNameWithItsOwner) {
  fsw::TableRegistry& r = exec->table_registry();
  CHECK_EQUAL(3u, r.size());
  STRCMP_EQUAL("heartbeat", r.app_at(0));
  STRCMP_EQUAL("heartbeat", r.table_at(0)->schema().name);
  STRCMP_EQUAL("lazy", r.app_at(1));
  CHECK_EQUAL(1, r.find("lazy_tbl"));
  CHECK_EQUAL(1, r.find("lazy"));  // by owning app name
  CHECK_EQUAL(-1, r.find("nosuch"));
  Seen s = run(100000);
  CHECK_TRUE(s.got_tbl);
  CHECK_EQUAL(3, s.tbl.count);
}

TEST(TableService, ActivationNeverTakenByTheOwningAppIsReported) {
  send(fsw::kExecFcTableLoad, "lazy", "staging/lazy2.toml");
  send(fsw::kExecFcTableActivate, "lazy", nullptr);
  (void)run(1000000);
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableActivateRequested));
  CHECK_EQUAL(0u, cap.count_id(fsw::kEvtExecTableActivated));
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableActivateStuck));
  const fsw::Table& t = *exec->table_registry().table_at(1);
  CHECK_TRUE(t.pending());
  DOUBLES_EQUAL(1.0, t.active().get_float("gain"), 0);
}

TEST(TableService, TableTheOwningAppRefusesIsReportedRefusedWithTheActiveCrc) {
  const int idx = exec->table_registry().find("picky");
  CHECK(idx >= 0);
  const fsw::Table& t = *exec->table_registry().table_at(static_cast<std::size_t>(idx));
  const std::uint32_t crc0 = t.crc();
  send(fsw::kExecFcTableLoad, "picky", "staging/picky2.toml");
  send(fsw::kExecFcTableActivate, "picky", nullptr);
  (void)run(1000000);
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableActivateRequested));
  CHECK_EQUAL(0u, cap.count_id(fsw::kEvtExecTableActivated));
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableRefused));
  CHECK_EQUAL(0u, cap.count_id(fsw::kEvtExecTableActivateStuck));
  CHECK_FALSE(t.pending());
  CHECK_EQUAL(crc0, t.crc());
  DOUBLES_EQUAL(1.0, t.active().get_float("gain"), 0);
  // The verdict names the TABLE_ACTIVATE command and the unchanged CRC.
  const fsw::EventRecord* refused = nullptr;
  for (std::size_t i = 0; i < cap.count(); ++i) {
    if (cap.at(i).event_id == fsw::kEvtExecTableRefused) refused = &cap.at(i);
  }
  CHECK(refused != nullptr);
  fsw::CommandRef ref;
  CHECK_TRUE(fsw::parse_command_ref(refused->text, ref));
  CHECK_EQUAL(fsw::kExecCmdMid, ref.mid);
  CHECK_EQUAL(fsw::kExecFcTableActivate, ref.function_code);
  char crc_text[16];
  std::snprintf(crc_text, sizeof crc_text, "0x%08X", crc0);
  CHECK_TRUE(std::strstr(refused->text, crc_text) != nullptr);
  CHECK_TRUE(std::strstr(refused->text, "refused by picky") != nullptr);
}

TEST(TableService, GoodLoadIsStagedThenTheAppActivatesAtItsNextCycleAndBehaviourChanges) {
  Seen before = run(1000000);
  CHECK_EQUAL(10, before.beats);
  STRCMP_EQUAL("original", before.last_label.c_str());
  const std::uint32_t crc0 = before.hb_crc;
  CHECK(crc0 != 0);
  CHECK_EQUAL(crc0, before.tbl.active_crc);
  STRCMP_EQUAL("heartbeat,lazy_tbl,picky_tbl", before.tbl.names.c_str());

  send(fsw::kExecFcTableLoad, "heartbeat", "staging/hb_new.toml");
  Seen staged = run(1000000);
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableLoaded));
  // Validated but held: behaviour and CRC unchanged, staged flag in telemetry.
  CHECK_EQUAL(10, staged.beats);
  STRCMP_EQUAL("original", staged.last_label.c_str());
  CHECK_EQUAL(crc0, staged.hb_crc);
  CHECK_EQUAL(1, staged.tbl.staged);
  CHECK_EQUAL(0, staged.tbl.pending);
  CHECK_EQUAL(0, staged.tbl.last_result);

  send(fsw::kExecFcTableActivate, "heartbeat", nullptr);
  Seen after = run(1000000);
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableActivateRequested));
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableActivated));
  CHECK_EQUAL(0u, cap.count_id(fsw::kEvtExecTableRefused));
  char crc_text[16];
  std::snprintf(crc_text, sizeof crc_text, "crc 0x%08X", hb_table().crc());
  CHECK_TRUE(cap.contains(crc_text));  // the activated event quotes the new CRC
  STRCMP_EQUAL("relabelled", after.last_label.c_str());
  CHECK(after.beats >= 4 && after.beats <= 6);  // beat_divisor 2 at 10 Hz: ~5 per second
  CHECK(after.hb_crc != crc0);
  CHECK_EQUAL(after.hb_crc, after.tbl.active_crc);
  CHECK_EQUAL(0, after.tbl.staged);
  CHECK_EQUAL(0, after.tbl.pending);
  CHECK_EQUAL(2u, after.tbl.activations);  // start-up + ground
  CHECK_EQUAL(2, after.exec.common.cmd_count);
  CHECK_EQUAL(0, after.exec.common.cmd_error_count);
}

TEST(TableService, BadLoadIsRejectedWithEventCountedAndActiveUnchanged) {
  const std::uint32_t crc0 = hb_table().crc();
  send(fsw::kExecFcTableLoad, "heartbeat", "staging/hb_bad.toml");
  Seen s = run(500000);
  CHECK_EQUAL(1u, cap.count_id(fsw::kTableRejectEventId));
  CHECK_TRUE(cap.contains("hb_bad.toml"));
  CHECK_TRUE(cap.contains("hk_not_slower_than_beats"));
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableLoadFailed));
  CHECK_EQUAL(1, s.exec.common.cmd_error_count);
  CHECK_EQUAL(crc0, s.tbl.active_crc);
  CHECK_EQUAL(crc0, s.hb_crc);
  CHECK_EQUAL(1u, s.tbl.rejects);
  CHECK_EQUAL(static_cast<int>(fsw::TableStatus::kRuleFailed), s.tbl.last_result);
  CHECK_EQUAL(0, s.tbl.staged);
  STRCMP_EQUAL("original", s.last_label.c_str());
  // Nothing to activate after a rejection.
  send(fsw::kExecFcTableActivate, "heartbeat", nullptr);
  Seen s2 = run(500000);
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableActivateFailed));
  CHECK_EQUAL(2, s2.exec.common.cmd_error_count);
  CHECK_EQUAL(crc0, s2.hb_crc);
}

TEST(TableService, ActivateWithNothingPendingIsAnErrorAndUnknownTableToo) {
  send(fsw::kExecFcTableActivate, "heartbeat", nullptr);
  send(fsw::kExecFcTableActivate, "nosuch", nullptr);
  Seen s = run(500000);
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableActivateFailed));
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableUnknown));
  CHECK_EQUAL(2, s.exec.common.cmd_error_count);
  CHECK_EQUAL(0, s.exec.common.cmd_count);
  CHECK_EQUAL(1u, hb_table().activation_count());
}

TEST(TableService, DumpRoundTripsToTheSameCrc) {
  send(fsw::kExecFcTableDump, "heartbeat", "");             // default name heartbeat.toml
  send(fsw::kExecFcTableDump, "heartbeat", "hb_copy.toml");
  Seen s = run(200000);
  CHECK_EQUAL(2u, cap.count_id(fsw::kEvtExecTableDumped));
  char crc_text[16];
  std::snprintf(crc_text, sizeof crc_text, "0x%08X", hb_table().crc());
  CHECK_TRUE(cap.contains(crc_text));
  CHECK_EQUAL(2, s.exec.common.cmd_count);
  for (const char* f : {"/heartbeat.toml", "/hb_copy.toml"}) {
    fsw::Table t(heartbeat::kTableSchema);
    CHECK(fsw::TableStatus::kOk == t.load((dump + f).c_str()));
    CHECK_TRUE(t.activate());
    CHECK_EQUAL(hb_table().crc(), t.crc());
    STRCMP_EQUAL("original", t.active().get_string("label"));
  }
  // And the dumped file loads back by command (copy it into staging) to the same CRC.
  std::string text;
  {
    std::FILE* f = std::fopen((dump + "/hb_copy.toml").c_str(), "r");
    CHECK(f != nullptr);
    char buf[4096];
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    std::fclose(f);
    text.assign(buf, n);
  }
  write(staging + "/hb_new.toml", text.c_str());
  const std::uint32_t crc0 = hb_table().crc();
  send(fsw::kExecFcTableLoad, "heartbeat", "staging/hb_new.toml");
  send(fsw::kExecFcTableActivate, "heartbeat", nullptr);
  Seen s2 = run(300000);
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecTableActivated));
  CHECK_EQUAL(crc0, s2.hb_crc);
}

TEST(TableService, PathTraversalAndAbsolutePathsAreRefused) {
  const char* bad[] = {"../heartbeat.toml", "staging/../heartbeat.toml", "/etc/passwd", "/tmp/x.toml",
                       "staging/.hidden.toml", "sub/dir.toml", "heartbeat.txt", "staging/", ""};
  // The exec command pipe holds 8: send in batches, one exec cycle (100 ms) each.
  int queued = 0;
  for (const char* b : bad) {
    send(fsw::kExecFcTableLoad, "heartbeat", b);
    if (++queued % 4 == 0) (void)run(100000);
  }
  send(fsw::kExecFcTableDump, "heartbeat", "../escape.toml");
  Seen s = run(200000);
  const std::size_t n = sizeof bad / sizeof bad[0];
  CHECK_EQUAL(n + 1, cap.count_id(fsw::kEvtExecTableBadPath));
  CHECK_EQUAL(static_cast<int>(n + 1), s.exec.common.cmd_error_count);
  CHECK_EQUAL(0, s.tbl.staged);
  CHECK_EQUAL(0u, s.tbl.loads - 1);  // only the start-up load
  struct stat st;
  CHECK(stat((dir + "/escape.toml").c_str(), &st) != 0);
}

TEST(TableService, WrongCommandLengthIsRejectedBeforeAnythingElse) {
  send(fsw::kExecFcTableLoad, "heartbeat", "staging/hb_new.toml", sizeof(fsw::ExecTableCmd));
  send(fsw::kExecFcTableActivate, "heartbeat", nullptr, sizeof(fsw::ExecTableFileCmd));
  Seen s = run(200000);
  CHECK_EQUAL(2u, cap.count_id(fsw::kEvtCmdBadLength));
  CHECK_EQUAL(2, s.exec.common.cmd_error_count);
  CHECK_EQUAL(0u, cap.count_id(fsw::kEvtExecTableLoaded));
  CHECK_EQUAL(0, s.tbl.staged);
}

TEST_GROUP(TablePaths) {};

TEST(TablePaths, OnlyPlainTomlNamesInTheTablesOrStagingDirResolve) {
  char out[128];
  CHECK_TRUE(fsw::resolve_table_load_path("heartbeat.toml", "tables", "stg", out, sizeof out));
  STRCMP_EQUAL("tables/heartbeat.toml", out);
  CHECK_TRUE(fsw::resolve_table_load_path("staging/hb-2_a.toml", "tables", "stg", out, sizeof out));
  STRCMP_EQUAL("stg/hb-2_a.toml", out);
  CHECK_FALSE(fsw::resolve_table_load_path("..toml", "tables", "stg", out, sizeof out));
  CHECK_FALSE(fsw::resolve_table_load_path("a..b.toml", "tables", "stg", out, sizeof out));
  CHECK_FALSE(fsw::resolve_table_load_path("staging/staging/x.toml", "tables", "stg", out, sizeof out));
  CHECK_FALSE(fsw::resolve_table_load_path("x.toml", "tables", "stg", out, 8));  // does not fit
  CHECK_FALSE(fsw::resolve_table_dump_path("staging/x.toml", "dump", out, sizeof out));
  CHECK_TRUE(fsw::resolve_table_dump_path("x.toml", "dump", out, sizeof out));
  STRCMP_EQUAL("dump/x.toml", out);
}

TEST(TablePaths, StagedTableIsHeldUntilActivationIsRequested) {
  fsw::Table t(heartbeat::kTableSchema);
  CHECK(fsw::TableStatus::kOk ==
        t.load_string("nominal_rate_hz = 1.0\nlate_tolerance = 0.2\nbeat_divisor = 1\nhk_divisor = 1\nlabel = \"a\"\n", "a"));
  CHECK_TRUE(t.activate());
  CHECK_FALSE(t.request_activate());
  write("/tmp/fsw_tblsvc_stage.toml",
        "nominal_rate_hz = 2.0\nlate_tolerance = 0.2\nbeat_divisor = 1\nhk_divisor = 1\nlabel = \"b\"\n");
  CHECK(fsw::TableStatus::kOk == t.stage("/tmp/fsw_tblsvc_stage.toml"));
  std::remove("/tmp/fsw_tblsvc_stage.toml");
  CHECK_TRUE(t.staged());
  CHECK_FALSE(t.activate());  // the owning app's safe point ignores a held table
  STRCMP_EQUAL("a", t.active().get_string("label"));
  CHECK_TRUE(t.request_activate());
  CHECK_TRUE(t.activate());
  STRCMP_EQUAL("b", t.active().get_string("label"));
}

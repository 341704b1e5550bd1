#include <CppUTest/TestHarness.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <unistd.h>

#include "fsw/clock.hpp"
#include "fsw/executive.hpp"
#include "wait_until.hpp"

namespace {

int g_good_cycles = 0;
int g_good_shutdowns = 0;
int g_bad_cycles = 0;
// Read by another thread in the real-clock test (g_good_cycles is a plain int for CHECK_EQUAL).
std::atomic<int> g_good_cycles_seen{0};

class GoodApp final : public fsw::App {
 public:
  GoodApp() : fsw::App("good") {}
  fsw::Status init(fsw::AppContext& ctx) override {
    return (ctx.sb && ctx.events && ctx.clock && ctx.frames && ctx.workers) ? fsw::Status::kOk : fsw::Status::kError;
  }
  void cycle(std::uint64_t) override {
    ++g_good_cycles;
    ++g_good_cycles_seen;
  }
  void shutdown() override { ++g_good_shutdowns; }
};

class BadApp final : public fsw::App {
 public:
  BadApp() : fsw::App("bad") {}
  fsw::Status init(fsw::AppContext&) override { return fsw::Status::kError; }
  void cycle(std::uint64_t) override { ++g_bad_cycles; }
};

// Describes one telemetry packet at a fixed id; two of them clash on that id.
class HkOnlyApp final : public fsw::App {
 public:
  HkOnlyApp(const char* app, const char* msg) : fsw::App(app), msg_(msg) {}
  void register_messages(fsw::MessageDictionary& d) const override {
    fsw::add_message(d, msg_, 0x0812, fsw::MsgKind::kTelemetry, 0, fsw::kTlmHeaderSize + 4, "test packet");
  }
  fsw::Status init(fsw::AppContext&) override { return fsw::Status::kOk; }
  void cycle(std::uint64_t) override {}

 private:
  const char* msg_;
};

std::unique_ptr<fsw::App> make_good() { return std::make_unique<GoodApp>(); }
std::unique_ptr<fsw::App> make_owner() { return std::make_unique<HkOnlyApp>("owner", "OWNER.HK"); }
std::unique_ptr<fsw::App> make_clash() { return std::make_unique<HkOnlyApp>("clash", "CLASH.HK"); }
std::unique_ptr<fsw::App> make_bad() { return std::make_unique<BadApp>(); }

void write(const std::string& path, const char* text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  CHECK(f != nullptr);
  std::fputs(text, f);
  std::fclose(f);
}

const char* kSchedule =
    "minor_frame_hz = 200\nminor_frames = 200\n"
    "[[entry]]\napp = \"good\"\nrate_hz = 100\nbudget_us = 1000\n"
    "[[entry]]\napp = \"bad\"\nrate_hz = 100\nbudget_us = 1000\n"
    "[[entry]]\napp = \"absent\"\nrate_hz = 10\nbudget_us = 1000\n"
    "[[entry]]\napp = \"exec\"\nrate_hz = 1\nbudget_us = 1000\n";
const char* kStartup =
    "[frame_pool]\nslots = 2\nwidth = 32\nheight = 16\n"
    "[[app]]\nname = \"bad\"\n[[app]]\nname = \"good\"\n[[app]]\nname = \"nosuch\"\n"
    "[[app]]\nname = \"good_disabled\"\nenabled = false\n";

}  // namespace

TEST_GROUP(Executive) {
  std::string dir;
  fsw::AppRegistry reg;
  fsw::EventCapture cap;
  void setup() override {
    char tmpl[] = "/tmp/fsw_exec_test_XXXXXX";
    CHECK(mkdtemp(tmpl) != nullptr);
    dir = tmpl;
    write(dir + "/schedule.toml", kSchedule);
    write(dir + "/startup.toml", kStartup);
    CHECK_TRUE(reg.add("good", &make_good));
    CHECK_TRUE(reg.add("bad", &make_bad));
    g_good_cycles = g_good_shutdowns = g_bad_cycles = 0;
    g_good_cycles_seen = 0;
  }
  void teardown() override {
    std::remove((dir + "/schedule.toml").c_str());
    std::remove((dir + "/startup.toml").c_str());
    rmdir(dir.c_str());
  }
  fsw::ExecOptions options() {
    fsw::ExecOptions o;
    o.tables_dir = dir.c_str();
    o.lockstep = true;
    o.events.console = false;
    o.events.burst = 50;
    return o;
  }
};

TEST(Executive, FailedAppIsReportedAndNotScheduledOthersRun) {
  fsw::Executive exec(reg, options());
  exec.events().add_sink(&cap);
  CHECK(fsw::Status::kOk == exec.start());
  CHECK_EQUAL(1u, exec.apps_started());
  CHECK_EQUAL(2u, exec.apps_failed());  // "bad" init failed, "nosuch" not registered
  STRCMP_EQUAL("bad", exec.failed_app_name(0));
  STRCMP_EQUAL("nosuch", exec.failed_app_name(1));
  STRCMP_EQUAL("", exec.failed_app_name(2));
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecAppFailed));
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecAppUnknown));
  CHECK(exec.find_app("good") != nullptr);
  CHECK(exec.find_app("bad") == nullptr);
  // "bad" and "absent" entries are skipped with an event each.
  CHECK_EQUAL(2u, cap.count_id(fsw::kEvtSchedSkipApp));
  CHECK_EQUAL(2, exec.frames().slot_count());
  CHECK_EQUAL(32, exec.frames().width());
  exec.run_lockstep(1000000);
  CHECK_EQUAL(100, g_good_cycles);
  CHECK_EQUAL(0, g_bad_cycles);
  exec.shutdown();
  exec.shutdown();  // idempotent
  CHECK_EQUAL(1, g_good_shutdowns);
}

TEST(Executive, AppWhoseMessageIdClashesIsNotStarted) {
  write(dir + "/startup.toml", "[[app]]\nname = \"owner\"\n[[app]]\nname = \"clash\"\n");
  CHECK_TRUE(reg.add("owner", &make_owner));
  CHECK_TRUE(reg.add("clash", &make_clash));
  fsw::Executive exec(reg, options());
  exec.events().add_sink(&cap);
  CHECK(fsw::Status::kOk == exec.start());
  CHECK(exec.find_app("owner") != nullptr);
  CHECK(exec.find_app("clash") == nullptr);
  CHECK_EQUAL(1u, exec.apps_failed());
  CHECK_EQUAL(1u, cap.count_id(fsw::kEvtExecAppFailed));
  CHECK_TRUE(cap.contains("message CLASH.HK refused"));
  const fsw::MessageDesc* d = exec.dict().find(0x0812);
  CHECK(d != nullptr);
  STRCMP_EQUAL("OWNER.HK", d->name);
  exec.shutdown();
}

TEST(Executive, ExecAppPublishesHousekeepingAndAnswersCommands) {
  fsw::Executive exec(reg, options());
  CHECK(fsw::Status::kOk == exec.start());
  fsw::SoftwareBus& sb = exec.sb();
  fsw::PipeId p;
  sb.create_pipe("TEST_HK", 16, p);
  sb.subscribe(p, fsw::kExecHkMid, 4);
  sb.subscribe(p, fsw::kSbStatsMid, 4);
  sb.subscribe(p, fsw::kSchedHkMid, 4);
  fsw::CmdHeader noop;
  fsw::init_cmd(noop, fsw::kExecCmdMid, fsw::kFcNoop);
  CHECK(fsw::SbStatus::kOk == sb.publish(&noop, sizeof noop));
  exec.run_lockstep(1000000);
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  bool hk = false, stats = false, sched = false;
  while (sb.receive(p, rx, sizeof rx, len) == fsw::SbStatus::kOk) {
    const fsw::MsgId mid = fsw::get_msg_id(rx);
    if (mid == fsw::kExecHkMid) {
      fsw::ExecHkPacket h;
      std::memcpy(&h, rx, sizeof h);
      CHECK_EQUAL(1, h.common.cmd_count);
      CHECK_EQUAL(1, h.apps_started);
      CHECK_EQUAL(2, h.apps_failed);
      hk = true;
    } else if (mid == fsw::kSbStatsMid) {
      fsw::SbStatsPacket s;
      std::memcpy(&s, rx, sizeof s);
      CHECK_TRUE(s.publish_count > 0);
      CHECK_TRUE(s.pipe_count >= 2);
      stats = true;
    } else if (mid == fsw::kSchedHkMid) {
      fsw::SchedHkPacket s;
      std::memcpy(&s, rx, sizeof s);
      CHECK_TRUE(s.minor_cycles >= 1);
      CHECK_EQUAL(4, s.entry_count);
      sched = true;
    }
  }
  CHECK_TRUE(hk);
  CHECK_TRUE(stats);
  CHECK_TRUE(sched);
}

TEST(Executive, BadScheduleOrStartupTableFailsStart) {
  write(dir + "/schedule.toml", "minor_frame_hz = 200\n");
  {
    fsw::Executive exec(reg, options());
    exec.events().add_sink(&cap);
    CHECK(fsw::Status::kError == exec.start());
    CHECK_EQUAL(1u, cap.count_id(fsw::kEvtSchedTable));
  }
  write(dir + "/schedule.toml", kSchedule);
  write(dir + "/startup.toml", "[[app]\nname = \"good\"\n");
  {
    fsw::Executive exec(reg, options());
    CHECK(fsw::Status::kError == exec.start());
  }
  write(dir + "/startup.toml", "[[app]]\nname = \"good\"\nenabeld = false\n");
  {
    fsw::Executive exec(reg, options());
    exec.events().add_sink(&cap);
    CHECK(fsw::Status::kError == exec.start());
    CHECK_TRUE(cap.contains("unknown key 'app.enabeld'"));
  }
  write(dir + "/startup.toml", "[frame_pool]\nslots = 0\n[[app]]\nname = \"good\"\n");
  {
    fsw::Executive exec(reg, options());
    CHECK(fsw::Status::kError == exec.start());
  }
}

TEST(Executive, RegistryRejectsDuplicatesAndDescribeAllCollectsMessages) {
  CHECK_FALSE(reg.add("good", &make_good));
  CHECK(reg.find("bad") == &make_bad);
  CHECK(reg.find("nope") == nullptr);
  auto dict = std::make_unique<fsw::MessageDictionary>();
  fsw::TableCatalog cat;
  fsw::describe_all(reg, *dict, cat);
  CHECK(dict->find_by_name("EXEC.HK") != nullptr);
  CHECK(dict->find_by_name("SB.STATS") != nullptr);
  CHECK(dict->find_by_name("SCHED.HK") != nullptr);
  CHECK(dict->find_by_name("EVS.EVENT") != nullptr);
  CHECK(dict->find(fsw::kExecCmdMid, 3) != nullptr);
}

TEST(Executive, RealClockRunStopsOnFlag) {
  fsw::ExecOptions o = options();
  o.lockstep = false;
  fsw::Executive exec(reg, o);
  CHECK(fsw::Status::kOk == exec.start());
  std::atomic<bool> stop{false};
  // Stop on a condition (five cycles run), not after a fixed sleep: on a loaded machine a
  // sleeping thread may wake late and a fixed window holds any number of cycles.
  const std::uint64_t t0_ns = fsw::RealClock::monotonic_ns();
  std::thread t([&] {
    (void)test_support::wait_until([] { return g_good_cycles_seen.load() >= 5; });
    stop = true;
  });
  exec.run_real(&stop);
  const std::uint64_t elapsed_us = (fsw::RealClock::monotonic_ns() - t0_ns) / 1000u;
  t.join();
  CHECK_TRUE(stop.load());
  CHECK_TRUE(g_good_cycles >= 5);
  // Paced by the real clock at 100 Hz: five cycles cannot fit in less than four 10 ms periods.
  // Load can only stretch this, so the bound is one-sided.
  CHECK_TRUE(elapsed_us >= 4u * 10000u);
  const int after_stop = g_good_cycles;
  exec.shutdown();
  CHECK_EQUAL(after_stop, g_good_cycles);  // no cycle after run_real returned
}


namespace {
// Digest of every packet published on a set of ids, in order.
struct BusDigest {
  std::uint32_t crc = 0;
  std::uint32_t packets = 0;
};
BusDigest run_and_digest(const fsw::AppRegistry& reg, fsw::ExecOptions o) {
  fsw::Executive exec(reg, o);
  BusDigest d;
  if (exec.start() != fsw::Status::kOk) return d;
  fsw::PipeId p;
  exec.sb().create_pipe("DIGEST", 64, p);
  exec.sb().subscribe(p, fsw::kEventMid, 64);
  exec.sb().subscribe(p, fsw::kExecHkMid, 4);
  exec.sb().subscribe(p, fsw::kSbStatsMid, 4);
  exec.sb().subscribe(p, fsw::kSchedHkMid, 4);
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  for (int s = 0; s < 3; ++s) {
    exec.run_lockstep(1000000);
    while (exec.sb().receive(p, rx, sizeof rx, len) == fsw::SbStatus::kOk) {
      // uptime and event counters are simulated-time quantities: deterministic too.
      d.crc = fsw::crc32(rx, len, d.crc);
      ++d.packets;
    }
  }
  return d;
}
}  // namespace

TEST(Executive, LockstepRunsAreBitForBitRepeatable) {
  const BusDigest a = run_and_digest(reg, options());
  const BusDigest b = run_and_digest(reg, options());
  CHECK_EQUAL(9u, a.packets);  // EXEC.HK, SB.STATS, SCHED.HK once per simulated second
  CHECK_EQUAL(a.packets, b.packets);
  CHECK_EQUAL(a.crc, b.crc);
}

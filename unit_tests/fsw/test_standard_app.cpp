// fsw::StandardApp / fsw::ParamApp and the one-declaration parameter lists (fsw/params.hpp):
// a small app declared the way the apps are, driven through a real bus, event service and
// table files.
#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/params.hpp"
#include "fsw/sb.hpp"
#include "fsw/standard_app.hpp"

namespace probe {

#define PROBE_PARAMS(F, I, B, S, A)                                                        \
  F(gain, "1/s", 0, 10, 2.5, fsw::kTunable, "a gain")                                      \
  I(depth, std::uint16_t, "packets", 1, 64, 16, fsw::kStartupOnly, "sizes a pipe")         \
  B(verbose, false, fsw::kTunable, "an event every cycle")                                 \
  S(label, 1, 15, "probe", fsw::kTunable, "a label")                                       \
  A(weights, double, "", -1, 1, 2, 4, (0.5, -0.25), fsw::kTunable, "two to four weights")  \
  I(hk_period_us, std::uint64_t, "us", 1000, 10000000, 30000, fsw::kTunable, "housekeeping period")

struct Params {
  FSW_PARAM_FIELDS(PROBE_PARAMS)
};

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(PROBE_PARAMS)};

FSW_PARAM_READER(Params, PROBE_PARAMS)

const fsw::TableSchema kAnyCycle = {"probe", "probe.toml", "test", kParams, std::size(kParams), nullptr, 0,
                                    fsw::TableActivation::kAnyCycle};
const fsw::TableSchema kDisarmed = {"probe", "probe.toml", "test", kParams, std::size(kParams), nullptr, 0,
                                    fsw::TableActivation::kWhenDisarmed};
const fsw::TableSchema kOnGround = {"probe", "probe.toml", "test", kParams, std::size(kParams), nullptr, 0,
                                    fsw::TableActivation::kOnGround};

constexpr fsw::MsgId kCmdMid = fsw::make_cmd_mid(0x07E);

class ProbeApp final : public fsw::ParamApp<Params> {
 public:
  explicit ProbeApp(const fsw::TableSchema& s) : ParamApp("probe", {s, kCmdMid, "PROBE_CMD"}) {}
  bool armed_ = false;
  bool on_ground_ = true;
  int applied = 0;
  int steps = 0;
  int hks = 0;
  double previous_gain = -1;

 private:
  bool armed() const override { return armed_; }
  bool on_ground() const override { return on_ground_; }
  bool params_valid(const Params& p, char* why, std::size_t cap) const override {
    if (std::strcmp(p.label, "bad") != 0) return true;
    std::snprintf(why, cap, "label 'bad' is refused by the app");
    return false;
  }
  void apply_params(const Params&, const Params* previous) override {
    ++applied;
    previous_gain = previous != nullptr ? previous->gain : -1;
  }
  void step(std::uint64_t) override { ++steps; }
  void publish_hk(std::uint64_t) override { ++hks; }
};

}  // namespace probe

namespace {
const char kDir[] = "/tmp/fsw_standard_app_test";

struct Rig {
  fsw::SoftwareBus sb;
  fsw::LockstepClock clock{0};
  std::unique_ptr<fsw::EventService> events;
  fsw::EventCapture capture;
  fsw::AppContext ctx;
  std::unique_ptr<probe::ProbeApp> app;
  fsw::Status init_status = fsw::Status::kError;

  Rig(const fsw::TableSchema& schema, const char* startup_text) {
    std::system((std::string("mkdir -p ") + kDir).c_str());
    write("probe.toml", startup_text);
    fsw::EventConfig cfg;
    cfg.console = false;
    cfg.burst = 100;
    events.reset(new fsw::EventService(&sb, &clock, cfg));
    events->add_sink(&capture);
    ctx.sb = &sb;
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.tables_dir = kDir;
    app.reset(new probe::ProbeApp(schema));
    app->attach(ctx);
    init_status = app->init(ctx);
  }
  static void write(const char* name, const char* text) { std::ofstream(std::string(kDir) + "/" + name) << text; }
  // A ground table: validated into the inactive buffer and released, as EXEC.TABLE_* does.
  fsw::TableStatus ground(const char* text) {
    write("ground.toml", text);
    fsw::Table& t = const_cast<fsw::Table&>(app->table());
    const fsw::TableStatus st = t.stage((std::string(kDir) + "/ground.toml").c_str(), events.get(), "probe");
    if (st == fsw::TableStatus::kOk) CHECK_TRUE(t.request_activate());
    return st;
  }
};
}  // namespace

TEST_GROUP(ParamDeclaration) {};

TEST(ParamDeclaration, StructSchemaAndDocsComeFromTheSameRow) {
  const probe::Params p;
  DOUBLES_EQUAL(2.5, p.gain, 0);
  CHECK_EQUAL(16, p.depth);
  STRCMP_EQUAL("probe", p.label);
  CHECK_EQUAL(2, p.weights_count);
  DOUBLES_EQUAL(-0.25, p.weights[1], 0);
  const fsw::ParamDesc& gain = probe::kParams[0];
  STRCMP_EQUAL("gain", gain.key);
  STRCMP_EQUAL("1/s", gain.unit);
  DOUBLES_EQUAL(2.5, gain.default_value, 0);
  CHECK_FALSE(gain.required);
  CHECK_TRUE(probe::kParams[1].startup_only);
  CHECK(probe::kParams[4].type == fsw::ParamType::kFloatArray);
  CHECK_EQUAL(2, probe::kParams[4].default_array_len);
  DOUBLES_EQUAL(0.5, probe::kParams[4].default_array[0], 0);
}

TEST(ParamDeclaration, AFileWithOneKeyTakesEveryOtherDefault) {
  fsw::Table t(probe::kAnyCycle);
  CHECK(fsw::TableStatus::kOk == t.load_string("gain = 4.0\n", "one_key"));
  CHECK_TRUE(t.activate());
  probe::Params p;
  p.depth = 1;
  p.label[0] = '\0';
  CHECK_TRUE(probe::read_params(t.active(), p));
  DOUBLES_EQUAL(4.0, p.gain, 0);
  CHECK_EQUAL(16, p.depth);
  STRCMP_EQUAL("probe", p.label);
  CHECK_EQUAL(2, p.weights_count);
  DOUBLES_EQUAL(0.5, p.weights[0], 0);
  // The dump lists every key (defaults included) and loads back to the same CRC.
  char text[2048];
  CHECK(t.dump_to(text, sizeof text) > 0);
  fsw::Table u(probe::kAnyCycle);
  CHECK(fsw::TableStatus::kOk == u.load_string(text, "dump"));
  CHECK_TRUE(u.activate());
  CHECK_EQUAL(t.crc(), u.crc());
}

TEST(ParamDeclaration, StartupOnlyChangeNamesTheKey) {
  fsw::Table a(probe::kAnyCycle), b(probe::kAnyCycle);
  CHECK(fsw::TableStatus::kOk == a.load_string("gain = 1.0\n", "a"));
  CHECK_TRUE(a.activate());
  CHECK(fsw::TableStatus::kOk == b.load_string("gain = 9.0\nlabel = \"x\"\n", "b"));
  CHECK_TRUE(b.activate());
  CHECK(fsw::startup_only_change(a.active(), b.active()) == nullptr);  // tunable keys only
  CHECK(fsw::TableStatus::kOk == b.load_string("depth = 8\n", "c"));
  CHECK_TRUE(b.activate());
  STRCMP_EQUAL("depth", fsw::startup_only_change(a.active(), b.active()));
}

TEST_GROUP(StandardApp) {};

TEST(StandardApp, InitLoadsTheTableAndTimesHousekeepingByItsPeriod) {
  Rig r(probe::kAnyCycle, "gain = 3.0\n");
  CHECK(fsw::Status::kOk == r.init_status);
  CHECK_EQUAL(1, r.app->applied);
  DOUBLES_EQUAL(-1, r.app->previous_gain, 0);  // no previous set at init
  DOUBLES_EQUAL(3.0, r.app->params().gain, 0);
  for (std::uint64_t t = 0; t <= 100000; t += 10000) r.app->cycle(t);  // 11 cycles, hk every 30 ms
  CHECK_EQUAL(11, r.app->steps);
  CHECK_EQUAL(4, r.app->hks);  // at 0, 30, 60, 90 ms
}

TEST(StandardApp, NoopAndResetCountersAreTheBases) {
  Rig r(probe::kAnyCycle, "gain = 3.0\n");
  fsw::CmdHeader noop;
  std::memset(&noop, 0, sizeof noop);
  fsw::init_cmd(noop, probe::kCmdMid, fsw::kFcNoop);
  CHECK(fsw::SbStatus::kOk == r.sb.publish(&noop, sizeof noop));
  r.app->cycle(0);
  CHECK_EQUAL(1u, r.app->cmd_count());
  CHECK_EQUAL(1u, r.capture.count_id(fsw::kEvtNoop, "probe"));
  fsw::CmdHeader bad;
  std::memset(&bad, 0, sizeof bad);
  fsw::init_cmd(bad, probe::kCmdMid, 7);  // the probe takes no fc 7
  CHECK(fsw::SbStatus::kOk == r.sb.publish(&bad, sizeof bad));
  r.app->cycle(10000);
  CHECK_EQUAL(1u, r.app->cmd_error_count());
}

TEST(StandardApp, AStartupTableTheAppRefusesFailsInit) {
  Rig r(probe::kAnyCycle, "label = \"bad\"\n");
  CHECK(fsw::Status::kError == r.init_status);
  CHECK_TRUE(r.capture.contains("label 'bad' is refused by the app"));
  CHECK_EQUAL(1u, r.capture.count_id(fsw::kEvtTableRefused, "probe"));
}

TEST(StandardApp, AnyCyclePolicyTakesAGroundTableAtTheNextCycle) {
  Rig r(probe::kAnyCycle, "gain = 3.0\n");
  CHECK(fsw::TableStatus::kOk == r.ground("gain = 5.0\n"));
  DOUBLES_EQUAL(3.0, r.app->params().gain, 0);
  r.app->cycle(0);
  DOUBLES_EQUAL(5.0, r.app->params().gain, 0);
  DOUBLES_EQUAL(3.0, r.app->previous_gain, 0);
  CHECK_EQUAL(1u, r.capture.count_id(fsw::kEvtTableActivated, "probe"));
}

TEST(StandardApp, WhenDisarmedPolicyHoldsTheTableWhileArmed) {
  Rig r(probe::kDisarmed, "gain = 3.0\n");
  r.app->armed_ = true;
  CHECK(fsw::TableStatus::kOk == r.ground("gain = 5.0\n"));
  for (int i = 0; i < 5; ++i) r.app->cycle(static_cast<std::uint64_t>(i) * 10000);
  DOUBLES_EQUAL(3.0, r.app->params().gain, 0);
  CHECK_TRUE(r.app->table().pending());
  r.app->armed_ = false;
  r.app->cycle(60000);
  DOUBLES_EQUAL(5.0, r.app->params().gain, 0);
  CHECK_FALSE(r.app->table().pending());
}

TEST(StandardApp, OnGroundPolicyRefusesATableInFlightAndTakesOneOnTheGround) {
  Rig r(probe::kOnGround, "gain = 3.0\n");
  r.app->on_ground_ = false;
  CHECK(fsw::TableStatus::kOk == r.ground("gain = 5.0\n"));
  r.app->cycle(0);
  DOUBLES_EQUAL(3.0, r.app->params().gain, 0);
  CHECK_FALSE(r.app->table().pending());  // nothing left to take effect at the landing
  CHECK_TRUE(r.capture.contains("probe takes a table only on the ground"));
  r.app->on_ground_ = true;
  r.app->cycle(10000);
  DOUBLES_EQUAL(3.0, r.app->params().gain, 0);
  CHECK(fsw::TableStatus::kOk == r.ground("gain = 5.0\n"));
  r.app->cycle(20000);
  DOUBLES_EQUAL(5.0, r.app->params().gain, 0);
}

TEST(StandardApp, AGroundTableChangingAStartupOnlyKeyIsRefusedWhole) {
  Rig r(probe::kAnyCycle, "gain = 3.0\n");
  const std::uint32_t crc0 = r.app->table().crc();
  CHECK(fsw::TableStatus::kOk == r.ground("gain = 5.0\ndepth = 8\n"));
  r.app->cycle(0);
  DOUBLES_EQUAL(3.0, r.app->params().gain, 0);  // nothing of it is taken
  CHECK_EQUAL(crc0, r.app->table().crc());
  CHECK_FALSE(r.app->table().pending());
  CHECK_TRUE(r.capture.contains("ground table refused: depth is fixed at start-up"));
  CHECK_EQUAL(1, r.app->applied);
}

TEST(StandardApp, AGroundTableTheAppRefusesKeepsTheActiveOne) {
  Rig r(probe::kAnyCycle, "gain = 3.0\n");
  CHECK(fsw::TableStatus::kOk == r.ground("label = \"bad\"\n"));
  r.app->cycle(0);
  STRCMP_EQUAL("probe", r.app->params().label);
  CHECK_EQUAL(1u, r.capture.count_id(fsw::kEvtTableRefused, "probe"));
  CHECK_EQUAL(0u, r.capture.count_id(fsw::kEvtTableActivated, "probe"));
}

namespace probe {
// Records the order of step and housekeeping within each cycle.
class OrderApp final : public fsw::ParamApp<Params> {
 public:
  explicit OrderApp(bool hk_first) : ParamApp("order", {kAnyCycle, kCmdMid, "ORDER_CMD", 8, 1, hk_first}) {}
  std::string order;

 private:
  void apply_params(const Params&, const Params*) override {}
  void step(std::uint64_t) override { order += 'S'; }
  void publish_hk(std::uint64_t) override { order += 'H'; }
};
}  // namespace probe

TEST_GROUP(StandardAppBase) {};

// The base writes the two common commands' dictionary rows, named after the app.
TEST(StandardAppBase, DictionaryGetsTheCommonCommandsFromTheBase) {
  probe::ProbeApp app(probe::kAnyCycle);
  auto dict = std::make_unique<fsw::MessageDictionary>();
  app.register_messages(*dict);
  const fsw::MessageDesc* noop = dict->find(probe::kCmdMid, fsw::kFcNoop);
  const fsw::MessageDesc* reset = dict->find(probe::kCmdMid, fsw::kFcResetCounters);
  CHECK(noop != nullptr);
  CHECK(reset != nullptr);
  STRCMP_EQUAL("PROBE.NOOP", noop->name);
  STRCMP_EQUAL("PROBE.RESET_COUNTERS", reset->name);
  CHECK_EQUAL(fsw::kCmdHeaderSize, reset->size);
  CHECK_EQUAL(0u, dict->rejected_count());
}

// A full name store refuses the rows, counted like any refused description (no crash, no
// dangling name).
TEST(StandardAppBase, AFullNameStoreIsACountedRefusal) {
  auto dict = std::make_unique<fsw::MessageDictionary>();
  const std::string filler(fsw::MessageDictionary::kNameStoreBytes - 1, 'x');
  CHECK(dict->store_name(filler.c_str()) != nullptr);
  fsw::add_common_commands(*dict, "probe", probe::kCmdMid, "reset");
  CHECK_EQUAL(0u, dict->size());
  CHECK_EQUAL(2u, dict->rejected_count());
}

TEST(StandardAppBase, HousekeepingAfterTheStepUnlessTheSpecAsksFirst) {
  for (const bool first : {false, true}) {
    Rig r(probe::kAnyCycle, "gain = 1.0\n");  // writes probe.toml for the order app too
    probe::OrderApp app(first);
    app.attach(r.ctx);
    CHECK(app.init(r.ctx) == fsw::Status::kOk);
    app.cycle(0);
    app.cycle(1000);
    STRCMP_EQUAL(first ? "HSHS" : "SHSH", app.order.c_str());
  }
}

TEST(StandardAppBase, StartupTableFromText) {
  Rig r(probe::kAnyCycle, "gain = 1.0\n");
  probe::ProbeApp app(probe::kAnyCycle);
  app.use_table_text("gain = 7.5\nlabel = \"text\"\n");
  app.attach(r.ctx);
  CHECK(app.init(r.ctx) == fsw::Status::kOk);
  DOUBLES_EQUAL(7.5, app.params().gain, 0);
  STRCMP_EQUAL("text", app.params().label);
  probe::ProbeApp bad(probe::kAnyCycle);
  bad.use_table_text("gain = 70\n");  // out of range: init fails with the table's event
  bad.attach(r.ctx);
  CHECK(bad.init(r.ctx) == fsw::Status::kError);
}

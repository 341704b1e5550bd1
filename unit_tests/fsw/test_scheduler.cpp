#include <CppUTest/TestHarness.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <unistd.h>

#include "fsw/app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/scheduler.hpp"

namespace {

// Records (time, name) of every run into a shared log.
struct RunLog {
  char names[4096][8];
  std::uint64_t times[4096];
  std::size_t n = 0;
  void add(const char* name, std::uint64_t t) {
    if (n >= 4096) return;
    std::snprintf(names[n], 8, "%s", name);
    times[n++] = t;
  }
  std::size_t count(const char* name) const {
    std::size_t c = 0;
    for (std::size_t i = 0; i < n; ++i) c += std::strcmp(names[i], name) == 0;
    return c;
  }
};

class LogApp : public fsw::App {
 public:
  LogApp(const char* name, RunLog* log) : fsw::App(name), log_(log) {}
  fsw::Status init(fsw::AppContext&) override { return fsw::Status::kOk; }
  void cycle(std::uint64_t now_us) override {
    log_->add(name(), now_us);
    if (hook) hook(now_us);
  }
  void (*hook)(std::uint64_t) = nullptr;

 private:
  RunLog* log_;
};

// A "real" clock under test control: sleep_until jumps forward, apps can burn time.
class FakeRealClock final : public fsw::Clock {
 public:
  std::uint64_t now_us() const override { return now; }
  void sleep_until_us(std::uint64_t t) override {
    if (t > now) now = t;
  }
  bool is_lockstep() const override { return false; }
  std::uint64_t now = 0;
};
FakeRealClock* g_fake = nullptr;

class RecordingWorld final : public fsw::LockstepWorld {
 public:
  explicit RecordingWorld(const fsw::Clock& c) : clock_(c) {}
  void advance_to(std::uint64_t t) override {
    // The world is stepped before the clock shows the new frame time.
    if (clock_.now_us() > t) ++order_errors;
    if (calls < 64) times[calls] = t;
    ++calls;
  }
  const fsw::Clock& clock_;
  std::uint64_t times[64] = {0};
  std::size_t calls = 0;
  std::size_t order_errors = 0;
};

const char* kTwoApps =
    "minor_frame_hz = 200\nminor_frames = 200\n"
    "[[entry]]\napp = \"fast\"\nrate_hz = 100\nbudget_us = 500\n"
    "[[entry]]\napp = \"slow\"\nrate_hz = 10\noffset = 0\nbudget_us = 500\n";

}  // namespace

TEST_GROUP(ScheduleTable) {
  fsw::ScheduleTable* t;
  char err[200];
  void setup() override { t = new fsw::ScheduleTable(); }
  void teardown() override { delete t; }
  bool parse(const char* text) { return fsw::parse_schedule(text, "test.toml", *t, nullptr, err, sizeof err); }
};

TEST(ScheduleTable, RatesBecomeEvenlySpreadSlots) {
  CHECK_TRUE(parse(
      "minor_frame_hz = 200\nminor_frames = 200\n"
      "[[entry]]\napp = \"cam\"\nrate_hz = 30\noffset = 1\nbudget_us = 100\n"
      "[[entry]]\napp = \"hb\"\nrate_hz = 1\noffset = 5\nbudget_us = 100\n"));
  CHECK_EQUAL(5000u, t->minor_period_us);
  CHECK_EQUAL(30, t->entries[0].runs_per_major);
  CHECK_EQUAL(30000u, t->entries[0].rate_mhz);
  // 30 Hz in 200 frames: frames 1 + floor(i*200/30): steps of 6 or 7 frames.
  std::vector<int> frames;
  for (int f = 0; f < 200; ++f) {
    for (int i = 0; i < t->slot_count[f]; ++i) {
      if (t->slot_entries[f][i] == 0) frames.push_back(f);
    }
  }
  CHECK_EQUAL(30u, frames.size());
  CHECK_EQUAL(1, frames[0]);
  CHECK_EQUAL(7, frames[1]);
  CHECK_EQUAL(14, frames[2]);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const int step = frames[i] - frames[i - 1];
    CHECK_TRUE(step == 6 || step == 7);
  }
  CHECK_EQUAL(2, t->group_count);
  CHECK_EQUAL(1, t->slot_count[5]);
}

TEST(ScheduleTable, ExplicitFramesAndTableOrderInSlot) {
  CHECK_TRUE(parse("minor_frame_hz = 100\nminor_frames = 10\n"
                   "[[entry]]\napp = \"b\"\nframes = [0, 5]\nbudget_us = 100\n"
                   "[[entry]]\napp = \"a\"\nframes = [0]\nbudget_us = 100\n"));
  CHECK_EQUAL(2, t->slot_count[0]);
  CHECK_EQUAL(0, t->slot_entries[0][0]);  // "b" first: file order
  CHECK_EQUAL(1, t->slot_entries[0][1]);
  CHECK_EQUAL(1, t->slot_count[5]);
}

TEST(ScheduleTable, RejectsBadTablesNamingTheKey) {
  CHECK_FALSE(parse(""));
  CHECK_FALSE(parse("minor_frame_hz = 200\n"));
  STRCMP_CONTAINS("minor_frames", err);
  CHECK_FALSE(parse("minor_frame_hz = 7\nminor_frames = 10\n[[entry]]\napp=\"a\"\nrate_hz=1\nbudget_us=1\n"));
  STRCMP_CONTAINS("minor_frame_hz", err);
  CHECK_FALSE(parse("minor_frame_hz = 200\nminor_frames = 200\n[[entry]]\napp=\"a\"\nrate_hz=0.5\nbudget_us=10\n"));
  STRCMP_CONTAINS("entry[0].rate_hz", err);  // half a run per major frame
}

TEST(ScheduleTable, RejectsUnknownKeysDuplicatesAndBudgets) {
  CHECK_FALSE(parse("minor_frame_hz = 200\nminor_frames = 200\nspeed = 1\n"));
  STRCMP_CONTAINS("speed", err);
  CHECK_FALSE(parse("minor_frame_hz = 200\nminor_frames = 200\n[[entry]]\napp=\"a\"\nrate_hz=1\nbudget_us=10\nprio=1\n"));
  STRCMP_CONTAINS("entry[0].prio", err);
  CHECK_FALSE(parse("minor_frame_hz = 200\nminor_frames = 200\n[[entry]]\napp=\"a\"\nrate_hz=1\nbudget_us=10\n"
                    "[[entry]]\napp=\"a\"\nrate_hz=2\nbudget_us=10\n"));
  STRCMP_CONTAINS("twice", err);
  CHECK_FALSE(parse("minor_frame_hz = 200\nminor_frames = 200\n[[entry]]\napp=\"a\"\nrate_hz=1\nbudget_us=6000\n"));
  STRCMP_CONTAINS("budget_us", err);
  CHECK_FALSE(parse("minor_frame_hz = 200\nminor_frames = 200\n[[entry]]\napp=\"a\"\nrate_hz=1.5\nbudget_us=10\n"));
  STRCMP_CONTAINS("whole number", err);
  CHECK_FALSE(parse("minor_frame_hz = 200\nminor_frames = 200\n[[entry]]\napp=\"a\"\nframes=[200]\nbudget_us=10\n"));
  CHECK_FALSE(parse("minor_frame_hz = 200\nminor_frames = 200\n[[entry]]\napp=\"a\"\nbudget_us=10\n"));
  STRCMP_CONTAINS("exactly one", err);
  CHECK_FALSE(parse("minor_frame_hz = = 200\n"));
  STRCMP_CONTAINS("syntax", err);
}

TEST(ScheduleTable, ShippedScheduleLoads) {
  CHECK_TRUE(fsw::load_schedule("tables/schedule.toml", *t, nullptr, err, sizeof err));
  CHECK_EQUAL(5000u, t->minor_period_us);
  CHECK_EQUAL(200, t->minor_frames);
}

TEST_GROUP(Scheduler) {
  fsw::ScheduleTable* table;
  RunLog* log;
  fsw::EventService* ev;
  fsw::EventCapture* cap;
  char err[200];
  void setup() override {
    table = new fsw::ScheduleTable();
    log = new RunLog();
    fsw::EventConfig cfg;
    cfg.console = false;
    cfg.burst = 100;
    ev = new fsw::EventService(nullptr, nullptr, cfg);
    cap = new fsw::EventCapture();
    ev->add_sink(cap);
    CHECK_TRUE(fsw::parse_schedule(kTwoApps, "two.toml", *table, nullptr, err, sizeof err));
  }
  void teardown() override {
    delete cap;
    delete ev;
    delete log;
    delete table;
  }
};

TEST(Scheduler, LockstepRunsEachAppAtItsRateInOrder) {
  fsw::LockstepClock clock;
  fsw::Scheduler s(*table, clock, ev);
  LogApp fast("fast", log), slow("slow", log);
  CHECK_EQUAL(1u, s.bind(&fast));
  CHECK_EQUAL(1u, s.bind(&slow));
  RecordingWorld world(clock);
  s.set_world(&world);
  CHECK_EQUAL(400u, s.run_lockstep(2000000));
  CHECK_EQUAL(200u, log->count("fast"));
  CHECK_EQUAL(20u, log->count("slow"));
  CHECK_EQUAL(400u, world.calls);
  CHECK_EQUAL(0u, world.order_errors);
  CHECK_EQUAL(5000u, world.times[1]);
  // Frame 0: fast then slow, both at t = 0.
  STRCMP_EQUAL("fast", log->names[0]);
  STRCMP_EQUAL("slow", log->names[1]);
  CHECK_EQUAL(0u, log->times[1]);
  CHECK_EQUAL(10000u, log->times[2]);  // fast every 2 frames = 10 ms
  CHECK_EQUAL(1995000u, clock.now_us());
  // A second call continues the same timeline.
  s.run_lockstep(1000000);
  CHECK_EQUAL(300u, log->count("fast"));
  CHECK_EQUAL(600u, s.minor_cycles());
  CHECK_EQUAL(0u, s.slips());
}

namespace {
bool stop_after_three_slow(void* user) { return static_cast<RunLog*>(user)->count("slow") >= 3; }
}  // namespace

TEST(Scheduler, LockstepStopPredicate) {
  fsw::LockstepClock clock;
  fsw::Scheduler s(*table, clock, ev);
  LogApp fast("fast", log), slow("slow", log);
  s.bind(&fast);
  s.bind(&slow);
  const std::uint64_t frames = s.run_lockstep(10000000, stop_after_three_slow, log);
  CHECK_EQUAL(41u, frames);  // slow runs at frames 0, 20, 40
}

TEST(Scheduler, UnboundEntriesAreSkippedWithEvent) {
  fsw::LockstepClock clock;
  fsw::Scheduler s(*table, clock, ev);
  LogApp fast("fast", log);
  s.bind(&fast);
  s.report_unbound();
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtSchedSkipApp));
  STRCMP_CONTAINS("slow", cap->last()->text);
  s.run_lockstep(100000);
  CHECK_EQUAL(10u, log->count("fast"));
}

namespace {
void burn_3_frames(std::uint64_t) { g_fake->now += 15200; }
void burn_budget(std::uint64_t) {
  // Real wall time over the 500 us budget.
  const std::uint64_t t0 = fsw::RealClock::monotonic_ns();
  while (fsw::RealClock::monotonic_ns() - t0 < 2000000) {
  }
}
// Over the budget in wall time without using the CPU, as a preempted app looks.
void sleep_past_budget(std::uint64_t) {
  const std::uint64_t t0 = fsw::RealClock::monotonic_ns();
  while (fsw::RealClock::monotonic_ns() - t0 < 2000000) {
    (void)::usleep(500);
  }
}
}  // namespace

namespace {
std::atomic<bool>* g_stop_flag = nullptr;
void stop_at_205ms(std::uint64_t now) {
  if (now >= 205000) g_stop_flag->store(true);
}
}  // namespace

TEST(Scheduler, CatchUpRuleSkipsLostFramesAndNeverDrifts) {
  FakeRealClock clock;
  g_fake = &clock;
  fsw::Scheduler s(*table, clock, ev);
  LogApp fast("fast", log), slow("slow", log);
  s.bind(&fast);
  s.bind(&slow);
  // slow runs in frames 0, 20, 40 and each time burns 15.2 ms (three 5 ms frames).
  slow.hook = burn_3_frames;
  std::atomic<bool> stop{false};
  g_stop_flag = &stop;
  fast.hook = stop_at_205ms;  // fast runs in frame 40 at t = 205 ms
  s.run_real(stop);
  // t0 = 5 ms. After frame 0 the clock reads 20.2 ms: frames 1 and 2 (nominal 10, 15 ms) can
  // no longer start within a period, so they are skipped; frame 3 (20 ms) runs 0.2 ms late.
  CHECK_EQUAL(6u, s.slips());                                  // 2 per overrun, 3 overruns
  CHECK_EQUAL(3u, cap->count_id(fsw::kEvtSchedSlip));
  CHECK_EQUAL(3u, s.group_stats(0).slips);                     // fast lost frames 2, 22, 42
  CHECK_EQUAL(0u, s.group_stats(1).slips);                     // slow lost none of its frames
  CHECK_EQUAL(19u, log->count("fast"));                        // 21 even frames 0..40 minus 2, 22
  CHECK_EQUAL(3u, log->count("slow"));
  // Never drifts: every fast run happened exactly at a nominal 10 ms boundary.
  for (std::size_t i = 0; i < log->n; ++i) {
    if (std::strcmp(log->names[i], "fast") != 0) continue;
    CHECK_EQUAL(0u, (log->times[i] - 5000) % 10000);
  }
  CHECK_EQUAL(200u, s.latency().max());  // frames 3 and 23 ran 0.2 ms late
}

TEST(Scheduler, OverrunDetectedCountedAndEvented) {
  fsw::LockstepClock clock;
  fsw::SchedulerOptions opt;
  opt.lockstep_check_budgets = true;
  fsw::Scheduler s(*table, clock, ev, opt);
  LogApp fast("fast", log), slow("slow", log);
  s.bind(&fast);
  s.bind(&slow);
  slow.hook = burn_budget;
  s.run_lockstep(50000);  // 10 frames: slow runs once (frame 0)
  CHECK_EQUAL(1u, s.app_stats(1).overruns);
  CHECK_EQUAL(0u, s.app_stats(0).overruns);
  CHECK_TRUE(s.app_stats(1).max_time_us >= 2000);
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtSchedOverrun));
  STRCMP_CONTAINS("slow", cap->last()->text);
  CHECK_FALSE(std::strstr(cap->last()->text, "preempted") != nullptr);  // it worked 2 ms
  fsw::SchedHkPacket hk;
  std::memset(&hk, 0, sizeof hk);
  s.fill_hk(hk);
  CHECK_EQUAL(1u, hk.overruns);
  CHECK_EQUAL(1u, hk.app_overruns[1]);
  CHECK_EQUAL(10u, hk.minor_cycles);
  CHECK_EQUAL(500u, hk.app_budget_us[1]);
}

// The overrun event tells a slot that ran long because the thread did not get the CPU from
// one that worked past its budget: the CPU time the app used is in the text.
TEST(Scheduler, OverrunWithoutCpuWorkIsReportedAsPreempted) {
  fsw::LockstepClock clock;
  fsw::SchedulerOptions opt;
  opt.lockstep_check_budgets = true;
  fsw::Scheduler s(*table, clock, ev, opt);
  LogApp fast("fast", log), slow("slow", log);
  s.bind(&fast);
  s.bind(&slow);
  slow.hook = sleep_past_budget;
  s.run_lockstep(50000);
  CHECK_EQUAL(1u, s.app_stats(1).overruns);  // the deadline was still missed
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtSchedOverrun));
  STRCMP_CONTAINS("slow ran", cap->last()->text);
  STRCMP_CONTAINS(": preempted, not working), budget 500 us", cap->last()->text);
}

TEST(Scheduler, LockstepIgnoresWallTimeByDefault) {
  fsw::LockstepClock clock;
  fsw::Scheduler s(*table, clock, ev);
  LogApp fast("fast", log), slow("slow", log);
  s.bind(&fast);
  s.bind(&slow);
  slow.hook = burn_budget;
  s.run_lockstep(10000);
  CHECK_EQUAL(0u, s.app_stats(1).overruns);
  CHECK_EQUAL(0u, cap->count_id(fsw::kEvtSchedOverrun));
}

TEST(Scheduler, LatencyHistogramPercentiles) {
  fsw::LatencyHistogram h;
  for (int i = 1; i <= 100; ++i) h.add(static_cast<std::uint64_t>(i));
  CHECK_EQUAL(50u, h.percentile(50));
  CHECK_EQUAL(99u, h.percentile(99));
  CHECK_EQUAL(100u, h.max());
  h.add(5000);
  CHECK_EQUAL(5000u, h.max());
  CHECK_TRUE(h.percentile(100) >= 4990);
}

namespace {
void throw_in_cycle(std::uint64_t) { throw 42; }
}  // namespace

TEST(Scheduler, ThrowingAppIsContainedCountedAndEvented) {
  fsw::LockstepClock clock;
  fsw::Scheduler s(*table, clock, ev);
  LogApp fast("fast", log), slow("slow", log);
  s.bind(&fast);
  s.bind(&slow);
  slow.hook = throw_in_cycle;
  s.run_lockstep(200000);  // 40 frames: slow (10 Hz) runs at frames 0 and 20
  CHECK_EQUAL(20u, log->count("fast"));
  CHECK_EQUAL(2u, s.app_stats(1).exceptions);
  CHECK_EQUAL(2u, cap->count_id(fsw::kEvtSchedAppException));
  CHECK(fsw::EventType::kCritical == cap->last()->type);
}

// A clock step through the clock seam (the fake real clock): the mission clock is
// CLOCK_MONOTONIC, which a wall-clock change cannot step, but a stepped clock must still
// neither stall the schedule (waiting out a backward step) nor burst it (running the frames
// a forward step skipped).
namespace {
bool g_stepped = false;
// fast's hook: steps the clock once, then stops the run 100 ms (stepped clock) later.
void step_forward_10s_at_50ms(std::uint64_t now) {
  if (g_stepped && now >= 10150000) g_stop_flag->store(true);
  if (!g_stepped && now >= 50000) {
    g_stepped = true;
    g_fake->now += 10000000;
  }
}
void step_back_10s_at_10050ms(std::uint64_t now) {
  if (g_stepped && now >= 150000 && now < 10000000) g_stop_flag->store(true);
  if (!g_stepped && now >= 10050000) {
    g_stepped = true;
    g_fake->now -= 10000000;
  }
}
}  // namespace

TEST(Scheduler, ClockStepForwardSkipsFramesWithoutABurst) {
  FakeRealClock clock;
  g_fake = &clock;
  g_stepped = false;
  fsw::Scheduler s(*table, clock, ev);
  LogApp fast("fast", log), slow("slow", log);
  s.bind(&fast);
  s.bind(&slow);
  fast.hook = step_forward_10s_at_50ms;
  std::atomic<bool> stop{false};
  g_stop_flag = &stop;
  s.run_real(stop);
  // fast ran at 5..45 ms and at 55 ms (the stepping run); after the step it resumes on the
  // 10 ms grid at the new time: no run between 55 ms and 10.055 s, then one every 10 ms.
  std::size_t after_step = 0;
  for (std::size_t i = 0; i < log->n; ++i) {
    if (std::strcmp(log->names[i], "fast") != 0) continue;
    CHECK_FALSE(log->times[i] > 55000 && log->times[i] < 10055000);
    if (log->times[i] >= 10055000) ++after_step;
    if (i > 0 && std::strcmp(log->names[i - 1], "fast") == 0) CHECK(log->times[i] > log->times[i - 1]);
  }
  CHECK(after_step >= 9 && after_step <= 11);  // 10.055 .. 10.150 s at 100 Hz: no burst
  CHECK(s.slips() >= 1999);                     // the 10 s are counted as lost frames
  CHECK_EQUAL(0u, s.clock_steps_back());
}

TEST(Scheduler, ClockStepBackIsRebasedNotWaitedOut) {
  FakeRealClock clock;
  clock.now = 10000000;
  g_fake = &clock;
  g_stepped = false;
  fsw::Scheduler s(*table, clock, ev);
  LogApp fast("fast", log), slow("slow", log);
  s.bind(&fast);
  s.bind(&slow);
  fast.hook = step_back_10s_at_10050ms;
  std::atomic<bool> stop{false};
  g_stop_flag = &stop;
  s.run_real(stop);
  CHECK_EQUAL(1u, s.clock_steps_back());
  CHECK_EQUAL(1u, cap->count_id(fsw::kEvtSchedClockStep));
  // The first run after the step is one period after it (about 55 ms on the new clock), not
  // 10 s later: find the first fast run below 1 s.
  std::uint64_t first_after = 0;
  std::size_t runs_after = 0;
  for (std::size_t i = 0; i < log->n; ++i) {
    if (std::strcmp(log->names[i], "fast") != 0 || log->times[i] >= 1000000) continue;
    if (first_after == 0) first_after = log->times[i];
    ++runs_after;
  }
  CHECK(first_after >= 50000 && first_after <= 65000);
  CHECK(runs_after >= 9 && runs_after <= 11);  // 0.055 .. 0.150 s at 100 Hz: steady
  CHECK_EQUAL(0u, s.slips());
}

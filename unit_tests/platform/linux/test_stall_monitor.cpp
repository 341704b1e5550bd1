// The bench's stall accounting (platform/linux/bench/stall_monitor): a late step is split into
// "not scheduled" (waiting for a CPU: the machine) and "own work" / "blocked" (the bench).
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <chrono>
#include <thread>

#include "stall_monitor.hpp"

using namespace plat;

namespace {
LoopSample sample(std::uint64_t late_us, std::uint64_t world_us, std::int64_t cpu_us, std::int64_t wait_us) {
  LoopSample s;
  s.late_us = late_us;
  s.stage_us[static_cast<int>(LoopStage::kWorld)] = world_us;
  s.stage_us[static_cast<int>(LoopStage::kLinks)] = 50;
  s.cpu_us = cpu_us;
  s.run_delay_us = wait_us;
  return s;
}
}  // namespace

TEST_GROUP(StallMonitor) {};

TEST(StallMonitor, AStepHeldBackWaitingForACpuIsTheMachineNotTheBench) {
  LoopStage slowest;
  CHECK(StallMonitor::classify(sample(100000, 100, 150, 99000), &slowest) == StallCause::kNotScheduled);
  CHECK(slowest == LoopStage::kWorld);
}

TEST(StallMonitor, AStageThatBurnsTheCpuIsOwnWorkAndNamed) {
  LoopStage slowest;
  CHECK(StallMonitor::classify(sample(80000, 80000, 79000, 200), &slowest) == StallCause::kOwnWork);
  CHECK(slowest == LoopStage::kWorld);
}

TEST(StallMonitor, ASleepThatEndsLateWithoutRunQueueWaitIsALateWakeup) {
  LoopSample s = sample(95000, 100, 150, 300);
  s.oversleep_us = 94800;  // the timer was served 95 ms late; the thread never waited for a CPU
  CHECK(StallMonitor::classify(s, nullptr) == StallCause::kLateWakeup);
  STRCMP_EQUAL("late_wakeup", to_string(StallCause::kLateWakeup));
}

TEST(StallMonitor, WallTimeWithoutCpuOrRunQueueWaitIsBlocked) {
  CHECK(StallMonitor::classify(sample(60000, 60000, 300, 100), nullptr) == StallCause::kBlocked);
}

TEST(StallMonitor, WithoutSchedstatTheCauseIsNotGuessed) {
  CHECK(StallMonitor::classify(sample(60000, 60000, 59000, -1), nullptr) == StallCause::kUnknown);
}

TEST(StallMonitor, HistogramCountsEveryIterationAndKeepsTheWorstFirst) {
  StallMonitor m(10000);
  const std::uint64_t lates[] = {0, 500, 1500, 4000, 9000, 15000, 40000, 99000, 250000, 12000};
  for (std::uint64_t l : lates) m.record(sample(l, 10, 10, static_cast<std::int64_t>(l)));
  CHECK_EQUAL(10u, m.iterations());
  CHECK_EQUAL(2u, m.bucket(0));  // <= 1 ms
  CHECK_EQUAL(1u, m.bucket(1));
  CHECK_EQUAL(1u, m.bucket(2));
  CHECK_EQUAL(1u, m.bucket(3));
  CHECK_EQUAL(2u, m.bucket(4));  // 15 and 12 ms
  CHECK_EQUAL(1u, m.bucket(5));
  CHECK_EQUAL(1u, m.bucket(6));
  CHECK_EQUAL(1u, m.bucket(7));  // > 100 ms
  CHECK_EQUAL(5u, m.stalls());
  CHECK_EQUAL(5u, m.stalls_by(StallCause::kNotScheduled));
  CHECK_EQUAL(5u, m.worst_count());
  CHECK_EQUAL(250000u, m.worst(0).s.late_us);
  CHECK_EQUAL(99000u, m.worst(1).s.late_us);
  CHECK_EQUAL(12000u, m.worst(4).s.late_us);
}

TEST(StallMonitor, OnlyTheWorstEightAreKept) {
  StallMonitor m(10000);
  for (int i = 1; i <= 20; ++i) m.record(sample(10000u + 1000u * i, 10, 10, 20000 + 1000 * i));
  CHECK_EQUAL(20u, m.stalls());
  CHECK_EQUAL(StallMonitor::kWorst, m.worst_count());
  CHECK_EQUAL(30000u, m.worst(0).s.late_us);
  CHECK_EQUAL(23000u, m.worst(7).s.late_us);
}

// The probe reads this thread's real counters: CPU time grows with work, a sleep does not
// count as CPU, and faults/preemptions are available.
TEST(StallMonitor, ThreadProbeSeesCpuTimeOfWorkAndNotOfSleep) {
  ThreadProbe p;
  const bool sched = p.open();
  const ThreadCounters a = p.read();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const ThreadCounters b = p.read();
  volatile double x = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(30);
  while (std::chrono::steady_clock::now() < end) x = x + 1.0;
  const ThreadCounters c = p.read();
  LoopSample slept, worked;
  ThreadProbe::delta(a, b, slept);
  ThreadProbe::delta(b, c, worked);
  CHECK(slept.cpu_us >= 0);
  CHECK(slept.cpu_us < 20000);          // a 30 ms sleep is not CPU time
  CHECK(worked.cpu_us > slept.cpu_us);  // 30 ms of spinning is (however little of it we got)
  CHECK(worked.minor_faults >= 0);
  CHECK(worked.involuntary_switches >= 0);
  if (sched) CHECK(worked.run_delay_us >= 0);
}

// Process-wide accounting (plat/thread_acct.hpp): the calling thread is listed with its CPU
// time, and the watch samples a live thread and stops cleanly.
#include <unistd.h>

#include "plat/thread_acct.hpp"

TEST(StallMonitor, ThreadAccountingListsThisThreadWithItsCpuTime) {
  volatile double x = 0;
  for (int i = 0; i < 2000000; ++i) x = x + 1.0;
  ThreadAcct t[32];
  const std::size_t n = read_process_threads(t, 32);
  CHECK(n >= 1);
  bool found = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (t[i].tid == static_cast<int>(gettid())) {
      found = true;
      CHECK(t[i].cpu_ns > 0);
      STRCMP_EQUAL("OTHER", policy_name(t[i].policy));
    }
  }
  CHECK_TRUE(found);
  ThreadAcct bad;
  CHECK_FALSE(read_thread_acct(-5, bad));
}

TEST(StallMonitor, SchedWatchSamplesALiveThreadAndStops) {
  SchedWatch w;
  CHECK_TRUE(w.start(static_cast<int>(gettid()), 2000));
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  w.stop();
  CHECK(w.max_sample_gap_us() >= 2000);  // it did take samples
  CHECK(w.max_cpu_step_ns() < 30000000ull);  // this thread slept through the watch
  SchedWatch none;
  CHECK_FALSE(none.start(-5));
}

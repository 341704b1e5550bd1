#include <CppUTest/TestHarness.h>

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>

#include "fsw/clock.hpp"
#include "fsw/sb.hpp"
#include "fsw/worker.hpp"
#include "wait_until.hpp"

namespace {
constexpr fsw::MsgId kOut = fsw::make_tlm_mid(0x4E);
struct Input {
  std::uint32_t value;
};
struct OutPkt {
  fsw::TlmHeader hdr;
  std::uint32_t doubled;
  std::uint32_t pad;
};

class DoubleTask final : public fsw::WorkerTask {
 public:
  void run(const void* in, std::size_t len, std::uint64_t now_us, fsw::WorkerOutput& out) override {
    Input i;
    std::memcpy(&i, in, sizeof i);
    OutPkt p;
    fsw::init_tlm(p, kOut);
    fsw::set_timestamp_us(&p, now_us);
    p.doubled = i.value * 2;
    out.add(&p, sizeof p);
    ++runs;
    if (block) {
      std::unique_lock<std::mutex> lk(mu);
      cv.wait(lk, [this] { return !block.load(); });
    }
  }
  void discard(const void* in, std::size_t) override { ++discards; }
  std::atomic<int> runs{0};
  std::atomic<int> discards{0};
  std::atomic<bool> block{false};
  std::mutex mu;
  std::condition_variable cv;
  void unblock() {
    {
      std::lock_guard<std::mutex> lk(mu);
      block = false;
    }
    cv.notify_all();
  }
};
}  // namespace

TEST_GROUP(Worker) {
  fsw::SoftwareBus* sb;
  fsw::PipeId pipe;
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  void setup() override {
    sb = new fsw::SoftwareBus();
    sb->create_pipe("OUT", 16, pipe);
    sb->subscribe(pipe, kOut, 16);
  }
  void teardown() override { delete sb; }
  std::uint32_t doubled() {
    OutPkt p;
    std::memcpy(&p, rx, sizeof p);
    return p.doubled;
  }
};

TEST(Worker, LockstepReleasesResultAfterModelledLatency) {
  fsw::LockstepClock clock;
  DoubleTask task;
  fsw::WorkerConfig cfg;
  cfg.lockstep_latency_us = 20000;
  fsw::Worker w(task, *sb, clock, cfg);
  CHECK_TRUE(w.start());
  Input in{21};
  CHECK_TRUE(w.post(&in, sizeof in));
  w.step(0);  // runs now, result held
  CHECK_EQUAL(1, task.runs.load());
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(pipe, rx, sizeof rx, len));
  w.step(15000);
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(pipe, rx, sizeof rx, len));
  w.step(20000);
  CHECK(fsw::SbStatus::kOk == sb->receive(pipe, rx, sizeof rx, len));
  CHECK_EQUAL(42u, doubled());
  CHECK_EQUAL(0u, fsw::get_timestamp_us(rx));  // stamped with the run's start time
}

TEST(Worker, LockstepBusyWorkerTakesOnlyTheNewestInput) {
  fsw::LockstepClock clock;
  DoubleTask task;
  fsw::WorkerConfig cfg;
  cfg.lockstep_latency_us = 10000;
  fsw::Worker w(task, *sb, clock, cfg);
  Input a{1}, b{2}, c{3};
  w.post(&a, sizeof a);
  w.step(0);          // runs a until 10 ms
  w.post(&b, sizeof b);
  w.post(&c, sizeof c);  // replaces b
  w.step(5000);       // still busy
  CHECK_EQUAL(1, task.runs.load());
  w.step(10000);      // releases a, starts c
  CHECK_EQUAL(2, task.runs.load());
  CHECK_EQUAL(1, task.discards.load());
  CHECK(fsw::SbStatus::kOk == sb->receive(pipe, rx, sizeof rx, len));
  CHECK_EQUAL(2u, doubled());
  w.step(20000);
  CHECK(fsw::SbStatus::kOk == sb->receive(pipe, rx, sizeof rx, len));
  CHECK_EQUAL(6u, doubled());
  const fsw::WorkerStats st = w.stats();
  CHECK_EQUAL(3u, st.posted);
  CHECK_EQUAL(2u, st.runs);
  CHECK_EQUAL(1u, st.skipped);
  CHECK_EQUAL(2u, st.output_packets);
}

TEST(Worker, LockstepIsRepeatable) {
  std::uint32_t results[2][8];
  std::uint64_t stamps[2][8];
  for (int run = 0; run < 2; ++run) {
    fsw::SoftwareBus bus;
    fsw::PipeId p;
    bus.create_pipe("O", 16, p);
    bus.subscribe(p, kOut, 16);
    fsw::LockstepClock clock;
    DoubleTask task;
    fsw::WorkerConfig cfg;
    cfg.lockstep_latency_us = 12000;
    fsw::Worker w(task, bus, clock, cfg);
    int got = 0;
    for (std::uint64_t t = 0; t < 200000 && got < 8; t += 5000) {
      clock.advance_to(t);
      w.step(t);
      if (t % 15000 == 0) {
        Input in{static_cast<std::uint32_t>(t / 1000)};
        w.post(&in, sizeof in);
      }
      while (got < 8 && bus.receive(p, rx, sizeof rx, len) == fsw::SbStatus::kOk) {
        OutPkt o;
        std::memcpy(&o, rx, sizeof o);
        results[run][got] = o.doubled;
        stamps[run][got] = fsw::get_timestamp_us(rx);
        ++got;
      }
    }
    CHECK_EQUAL(8, got);
  }
  for (int i = 0; i < 8; ++i) {
    CHECK_EQUAL(results[0][i], results[1][i]);
    CHECK_EQUAL(stamps[0][i], stamps[1][i]);
  }
}

TEST(Worker, RealTimeStalledTaskNeverBlocksPost) {
  fsw::RealClock clock;
  DoubleTask task;
  task.block = true;
  fsw::WorkerConfig cfg;
  fsw::Worker w(task, *sb, clock, cfg);
  CHECK_TRUE(w.start());
  Input a{5};
  w.post(&a, sizeof a);
  // Wait (bounded) until the task is inside run() and stalled.
  CHECK_TRUE(test_support::wait_until([&] { return task.runs.load() == 1; }));
  // 100 posts from another thread while the task stays stalled (it leaves run() only when
  // unblocked below). If post() waited on the task, that thread could never finish, so its
  // finishing at all is the proof; no timing is asserted (a loaded machine is only slower).
  std::atomic<int> posted{0};
  std::atomic<int> post_failures{0};
  std::thread poster([&] {
    for (std::uint32_t i = 0; i < 100; ++i) {
      Input in{i};
      if (!w.post(&in, sizeof in)) ++post_failures;
      ++posted;
    }
  });
  const bool all_posted = test_support::wait_until([&] { return posted.load() == 100; });
  CHECK_EQUAL(1, task.runs.load());  // still inside the first run: nothing was waited on
  task.unblock();  // also frees the poster if post() wrongly blocked, so join cannot hang
  poster.join();
  CHECK_TRUE(all_posted);
  CHECK_EQUAL(0, post_failures.load());
  CHECK_EQUAL(99, task.discards.load());
  // The stalled run's output, then the newest input's.
  CHECK(fsw::SbStatus::kOk == sb->receive(pipe, rx, sizeof rx, len, 10000000));  // generous: a loaded machine only delays the worker
  CHECK_EQUAL(10u, doubled());
  CHECK(fsw::SbStatus::kOk == sb->receive(pipe, rx, sizeof rx, len, 10000000));  // generous: a loaded machine only delays the worker
  CHECK_EQUAL(198u, doubled());
  w.stop();
  CHECK_EQUAL(2u, w.stats().runs);
}

TEST(Worker, RejectsOversizeInputAndOutputOverflow) {
  fsw::LockstepClock clock;
  DoubleTask task;
  fsw::Worker w(task, *sb, clock, fsw::WorkerConfig{});
  std::uint8_t big[fsw::kWorkerInputMax + 1] = {0};
  CHECK_FALSE(w.post(big, sizeof big));
  CHECK_FALSE(w.post(nullptr, 4));
  fsw::WorkerOutput out;
  OutPkt p;
  fsw::init_tlm(p, kOut);
  for (std::size_t i = 0; i < fsw::kWorkerOutputPackets; ++i) CHECK_TRUE(out.add(&p, sizeof p));
  CHECK_FALSE(out.add(&p, sizeof p));
}

namespace {
class ThrowTask final : public fsw::WorkerTask {
 public:
  void run(const void*, std::size_t, std::uint64_t, fsw::WorkerOutput& out) override {
    OutPkt p;
    fsw::init_tlm(p, kOut);
    out.add(&p, sizeof p);
    throw 1;
  }
};
}  // namespace

TEST(Worker, ThrowingTaskLosesOutputNotTheWorker) {
  fsw::LockstepClock clock;
  ThrowTask task;
  fsw::Worker w(task, *sb, clock, fsw::WorkerConfig{});
  Input in{1};
  w.post(&in, sizeof in);
  w.step(0);
  w.step(1000000);
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(pipe, rx, sizeof rx, len));
  CHECK_EQUAL(1u, w.stats().exceptions);
  CHECK_EQUAL(1u, w.stats().runs);
  fsw::RealClock real;
  fsw::Worker rw(task, *sb, real, fsw::WorkerConfig{});
  CHECK_TRUE(rw.start());
  rw.post(&in, sizeof in);
  CHECK_TRUE(test_support::wait_until([&] { return rw.stats().runs >= 1; }));
  rw.post(&in, sizeof in);
  CHECK_TRUE(test_support::wait_until([&] { return rw.stats().runs >= 2; }));
  CHECK_EQUAL(2u, rw.stats().exceptions);  // the thread survived the first throw
}

// Framework benchmarks (make bench -> build/bench/fsw.json). Names are read by other checks:
// keep them stable.
#include <benchmark/benchmark.h>

#include "bench_main.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <thread>
#include <vector>

#include "alloc_probe.hpp"
#include "fsw/app.hpp"
#include "fsw/clock.hpp"
#include "fsw/msg.hpp"
#include "fsw/sb.hpp"
#include "fsw/scheduler.hpp"

namespace {

constexpr fsw::MsgId kMid = fsw::make_tlm_mid(0x7E);

struct Pkt64 {
  fsw::TlmHeader hdr;
  std::uint8_t payload[48];
};
static_assert(sizeof(Pkt64) == 64, "64-byte packet");

void set_allocs(benchmark::State& state, std::uint64_t allocs) {
  const double ops = static_cast<double>(state.iterations());
  state.counters["allocs_per_op"] = ops > 0 ? static_cast<double>(allocs) / ops : 0.0;
}

void SB_SendReceive_1to1(benchmark::State& state) {
  fsw::SoftwareBus sb;
  fsw::PipeId pipe;
  if (sb.create_pipe("BENCH", 16, pipe) != fsw::SbStatus::kOk || sb.subscribe(pipe, kMid, 16) != fsw::SbStatus::kOk) {
    state.SkipWithError("setup failed");
    return;
  }
  Pkt64 pkt;
  fsw::init_tlm(pkt, kMid);
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  std::uint64_t errors = 0;
  const std::uint64_t a0 = fsw::test::AllocProbe::thread_allocs();
  for (auto _ : state) {
    errors += sb.publish(&pkt, sizeof pkt) != fsw::SbStatus::kOk;
    errors += sb.receive(pipe, rx, sizeof rx, len, 0) != fsw::SbStatus::kOk;
    benchmark::DoNotOptimize(rx[0]);
  }
  set_allocs(state, fsw::test::AllocProbe::thread_allocs() - a0);
  if (errors) state.SkipWithError("bus error during run");
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(SB_SendReceive_1to1)->Arg(64);

void SB_SendReceive_1to4(benchmark::State& state) {
  fsw::SoftwareBus sb;
  fsw::PipeId pipes[4];
  for (int i = 0; i < 4; ++i) {
    char name[8] = {'P', static_cast<char>('0' + i), 0};
    if (sb.create_pipe(name, 16, pipes[i]) != fsw::SbStatus::kOk || sb.subscribe(pipes[i], kMid, 16) != fsw::SbStatus::kOk) {
      state.SkipWithError("setup failed");
      return;
    }
  }
  Pkt64 pkt;
  fsw::init_tlm(pkt, kMid);
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  std::uint64_t errors = 0;
  const std::uint64_t a0 = fsw::test::AllocProbe::thread_allocs();
  for (auto _ : state) {
    errors += sb.publish(&pkt, sizeof pkt) != fsw::SbStatus::kOk;
    for (int i = 0; i < 4; ++i) errors += sb.receive(pipes[i], rx, sizeof rx, len, 0) != fsw::SbStatus::kOk;
    benchmark::DoNotOptimize(rx[0]);
  }
  set_allocs(state, fsw::test::AllocProbe::thread_allocs() - a0);
  if (errors) state.SkipWithError("bus error during run");
  // One item = one publish delivered to all four pipes.
  state.SetItemsProcessed(state.iterations());
  state.counters["deliveries_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 4, benchmark::Counter::kIsRate);
}
BENCHMARK(SB_SendReceive_1to4)->Arg(64);

// Publisher thread -> subscriber (the benchmark thread) with a timed receive. Latency is
// measured from a timestamp written into the payload just before publish.
void SB_CrossThread(benchmark::State& state) {
  fsw::SoftwareBus sb;
  fsw::PipeId pipe;
  if (sb.create_pipe("XT", 64, pipe) != fsw::SbStatus::kOk || sb.subscribe(pipe, kMid, 64) != fsw::SbStatus::kOk) {
    state.SkipWithError("setup failed");
    return;
  }
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> pub_allocs{0};
  std::thread publisher([&] {
    Pkt64 pkt;
    fsw::init_tlm(pkt, kMid);
    const std::uint64_t a0 = fsw::test::AllocProbe::thread_allocs();
    while (!stop.load(std::memory_order_relaxed)) {
      const std::uint64_t t = fsw::RealClock::monotonic_ns();
      std::memcpy(pkt.payload, &t, sizeof t);
      if (sb.publish(&pkt, sizeof pkt) == fsw::SbStatus::kPipeFull) std::this_thread::yield();
    }
    pub_allocs.store(fsw::test::AllocProbe::thread_allocs() - a0);
  });
  // Preallocated latency samples (sampled every 16th message to bound memory).
  std::vector<std::uint32_t> lat;
  lat.reserve(1 << 20);
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  std::uint64_t n = 0;
  const std::uint64_t a0 = fsw::test::AllocProbe::thread_allocs();
  const std::uint64_t wall0 = fsw::RealClock::monotonic_ns();
  for (auto _ : state) {
    if (sb.receive(pipe, rx, sizeof rx, len, 100000) != fsw::SbStatus::kOk) {
      state.SkipWithError("receive timed out");
      break;
    }
    if ((n++ & 15) == 0 && lat.size() < lat.capacity()) {
      std::uint64_t t = 0;
      std::memcpy(&t, rx + sizeof(fsw::TlmHeader), sizeof t);
      lat.push_back(static_cast<std::uint32_t>(std::min<std::uint64_t>(fsw::RealClock::monotonic_ns() - t, 0xFFFFFFFFu)));
    }
  }
  const std::uint64_t wall_ns = fsw::RealClock::monotonic_ns() - wall0;
  const std::uint64_t sub_allocs = fsw::test::AllocProbe::thread_allocs() - a0;
  stop.store(true);
  publisher.join();
  set_allocs(state, sub_allocs + pub_allocs.load());
  // Two threads: the rate is over wall-clock time, not the receiving thread's CPU time.
  state.counters["items_per_second"] =
      wall_ns ? static_cast<double>(state.iterations()) * 1e9 / static_cast<double>(wall_ns) : 0.0;
  if (!lat.empty()) {
    std::sort(lat.begin(), lat.end());
    state.counters["p50_ns"] = lat[lat.size() / 2];
    state.counters["p99_ns"] = lat[std::min(lat.size() - 1, lat.size() * 99 / 100)];
  }
}
BENCHMARK(SB_CrossThread)->Arg(64);

// A trivial app so the real-clock scheduler has work in every slot.
class NopApp final : public fsw::App {
 public:
  NopApp() : fsw::App("nop") {}
  fsw::Status init(fsw::AppContext&) override { return fsw::Status::kOk; }
  void cycle(std::uint64_t) override { ++runs; }
  std::uint64_t runs = 0;
};

void SCHED_Jitter_200Hz(benchmark::State& state) {
  static fsw::ScheduleTable table;
  char err[160];
  const char* text =
      "minor_frame_hz = 200\nminor_frames = 200\n[[entry]]\napp = \"nop\"\nrate_hz = 200\nbudget_us = 1000\n";
  if (!fsw::parse_schedule(text, "bench", table, nullptr, err, sizeof err)) {
    state.SkipWithError(err);
    return;
  }
  fsw::RealClock clock;
  NopApp app;
  // Flight configuration: the scheduler thread runs SCHED_FIFO (falls back if refused).
  fsw::SchedulerOptions opt;
  opt.rt_priority = 50;
  std::uint64_t allocs = 0;
  std::uint64_t p50 = 0, p99 = 0, mx = 0, slips = 0, frames = 0;
  for (auto _ : state) {
    fsw::Scheduler sched(table, clock, nullptr, opt);
    sched.bind(&app);
    std::atomic<bool> stop{false};
    // The stopper thread ends the run after 10 s of real time.
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::seconds(10));
      stop.store(true);
    });
    const std::uint64_t a0 = fsw::test::AllocProbe::thread_allocs();
    sched.run_real(stop);
    allocs += fsw::test::AllocProbe::thread_allocs() - a0;
    stopper.join();
    p50 = sched.latency().percentile(50);
    p99 = sched.latency().percentile(99);
    mx = sched.latency().max();
    slips = sched.slips();
    frames = sched.minor_cycles();
  }
  state.counters["p50_us"] = static_cast<double>(p50);
  state.counters["p99_us"] = static_cast<double>(p99);
  state.counters["max_us"] = static_cast<double>(mx);
  state.counters["slips"] = static_cast<double>(slips);
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["rt_priority"] = static_cast<double>(opt.rt_priority);
  state.counters["allocs_per_op"] = frames ? static_cast<double>(allocs) / static_cast<double>(frames) : 0.0;
}
BENCHMARK(SCHED_Jitter_200Hz)->Unit(benchmark::kMillisecond);

}  // namespace

// A default --benchmark_min_time of 0.05 s, so the 10-s real-clock jitter run happens once.
int main(int argc, char** argv) { return fsw::bench::run_main(argc, argv, "0.05"); }

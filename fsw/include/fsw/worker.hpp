// Background worker (the vision pipeline runs in one).
//
// The owner app post()s a small input record (e.g. a FrameHandle plus the pose at exposure).
// Only the newest input matters: a post while the worker is busy replaces the waiting input
// (the replaced one is counted as skipped, and WorkerTask::discard() lets the app release
// its frame reference). The task's run() produces output packets into a WorkerOutput; the
// worker publishes them on the bus.
//
//   Real time:  run() executes on the worker's own thread as fast as the CPU allows; outputs
//               are published from that thread when run() returns. post() never waits for
//               run(), so a slow or stalled task cannot delay the scheduled path.
//   Lockstep:   the scheduler calls step(now_us) at every minor frame. An idle worker with a
//               waiting input runs it synchronously there; its outputs are held and released
//               (published) at the first step with now_us >= start + modelled latency, and
//               the worker counts as busy until then. Same inputs -> same outputs at the same
//               simulated times, bit for bit.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>

#include "fsw/msg.hpp"

namespace fsw {

class SoftwareBus;
class Clock;

constexpr std::size_t kWorkerInputMax = 256;
constexpr std::size_t kWorkerOutputPackets = 8;
constexpr std::size_t kWorkerOutputBytes = 8 * 1024;

// Packets produced by one run(). Fixed storage; add() fails when full.
class WorkerOutput {
 public:
  bool add(const void* packet, std::size_t len);
  std::size_t count() const { return count_; }
  const std::uint8_t* packet(std::size_t i, std::size_t& len) const;
  void clear() { count_ = 0; used_ = 0; latency_us_ = 0; }
  // A task may report its own modelled latency for this run (lockstep); 0 = use the config.
  void set_latency_us(std::uint64_t us) { latency_us_ = us; }
  std::uint64_t latency_us() const { return latency_us_; }

 private:
  std::uint8_t data_[kWorkerOutputBytes];
  std::uint16_t offset_[kWorkerOutputPackets] = {0};
  std::uint16_t len_[kWorkerOutputPackets] = {0};
  std::size_t count_ = 0;
  std::size_t used_ = 0;
  std::uint64_t latency_us_ = 0;
};

class WorkerTask {
 public:
  virtual ~WorkerTask() = default;
  // input: the posted bytes; now_us: mission time the run started (lockstep: exact).
  // Must not throw. Runs on the worker thread in real time.
  virtual void run(const void* input, std::size_t len, std::uint64_t now_us, WorkerOutput& out) = 0;
  // An input that will never run (replaced by a newer one, or left at shutdown).
  virtual void discard(const void* input, std::size_t len) {}
};

struct WorkerConfig {
  const char* name = "worker";
  std::uint64_t lockstep_latency_us = 50000;  // modelled processing latency
};

struct WorkerStats {
  std::uint32_t posted = 0;
  std::uint32_t runs = 0;
  std::uint32_t skipped = 0;         // inputs replaced before they ran
  std::uint32_t output_packets = 0;
  std::uint32_t publish_errors = 0;
  std::uint32_t exceptions = 0;      // run() threw (a defect in the task); output dropped
  std::uint64_t last_run_us = 0;     // real execution time of the last run (real mode)
  std::uint64_t max_run_us = 0;
  std::uint64_t run_started_us = 0;  // mission time the current (or last) run started
  bool busy = false;
};

class Worker {
 public:
  Worker(WorkerTask& task, SoftwareBus& sb, const Clock& clock, const WorkerConfig& cfg);
  ~Worker();  // stops the thread
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Starts the thread in real-time mode; no thread in lockstep. Call once at start-up.
  bool start();
  void stop();
  // Copies the input (len <= kWorkerInputMax). Never blocks on the task.
  bool post(const void* input, std::size_t len);
  // Lockstep only (scheduler calls it each minor frame): release due outputs, start the next.
  void step(std::uint64_t now_us);
  WorkerStats stats() const;
  const char* name() const { return cfg_.name; }
  bool lockstep() const { return lockstep_; }

 private:
  void thread_main();
  void publish_outputs(WorkerOutput& out);

  WorkerTask& task_;
  SoftwareBus& sb_;
  const Clock& clock_;
  WorkerConfig cfg_;
  bool lockstep_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::thread thread_;
  bool running_ = false;
  bool stop_ = false;
  // newest waiting input
  std::uint8_t pending_[kWorkerInputMax];
  std::size_t pending_len_ = 0;
  bool has_pending_ = false;
  // input being run (copied out of pending_ under the lock)
  std::uint8_t current_[kWorkerInputMax];
  std::size_t current_len_ = 0;
  WorkerOutput out_;
  bool holding_ = false;             // lockstep: outputs waiting for release
  std::uint64_t release_at_us_ = 0;
  WorkerStats stats_;
};

}  // namespace fsw

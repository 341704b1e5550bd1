// Per-thread scheduling accounting of this process, from the kernel (/proc/self/task):
// CPU time, time spent runnable but not running (schedstat "run delay"), timeslices, policy.
//
// Why: on a loaded machine a real-time run can stall for tens of ms. A SCHED_FIFO thread
// normally waits for a CPU almost never, so its run delay tells "it was runnable and the
// kernel did not run it" (RT throttling, a higher-priority thread) apart from "its wake-up was
// late" (timer, hypervisor) and from "it was busy" (CPU time). Start-up and shutdown only
// (opendir, file reads); SchedWatch samples from its own normal-priority thread.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>

namespace plat {

struct ThreadAcct {
  int tid = 0;
  char comm[20] = {0};
  int policy = 0;        // SCHED_OTHER / SCHED_FIFO / ...
  int rt_priority = 0;
  std::uint64_t cpu_ns = 0;
  std::uint64_t wait_ns = 0;  // runnable, waiting for a CPU
  std::uint64_t slices = 0;
};

// Reads one thread's /proc/self/task/<tid>/schedstat (+ comm, policy). False if unreadable.
bool read_thread_acct(int tid, ThreadAcct& out);
// Every thread of this process, up to cap. Returns the number filled.
std::size_t read_process_threads(ThreadAcct* out, std::size_t cap);
const char* policy_name(int policy);
// One line per thread: "<prefix> tid comm policy prio: cpu s, runnable-waiting s, slices".
void print_threads(const char* prefix);

// Watches one thread's run delay every period_us from a background thread and keeps the
// largest increase seen in one sample (when, and the sampler's own largest gap).
class SchedWatch {
 public:
  ~SchedWatch() { stop(); }
  bool start(int tid, std::uint32_t period_us = 10000);
  void stop();
  std::uint64_t max_wait_step_ns() const { return max_wait_step_ns_.load(); }
  std::uint64_t max_wait_step_at_us() const { return max_wait_at_us_.load(); }  // since start()
  std::uint64_t max_sample_gap_us() const { return max_gap_us_.load(); }
  std::uint32_t steps_over_10ms() const { return over_10ms_.load(); }
  // Largest CPU time the thread was charged within one sample: a scheduler that sleeps most
  // of every 5 ms frame is never charged tens of ms unless it ran long (or, on a VM, its vCPU
  // stopped while it was running: the guest charges that time too).
  std::uint64_t max_cpu_step_ns() const { return max_cpu_step_ns_.load(); }
  std::uint64_t max_cpu_step_at_us() const { return max_cpu_at_us_.load(); }

 private:
  void loop(int tid, std::uint32_t period_us);
  std::thread th_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> max_wait_step_ns_{0}, max_wait_at_us_{0}, max_gap_us_{0};
  std::atomic<std::uint64_t> max_cpu_step_ns_{0}, max_cpu_at_us_{0};
  std::atomic<std::uint32_t> over_10ms_{0};
};

}  // namespace plat

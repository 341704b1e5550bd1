// Where a late bench step's time went: "this thread was not scheduled" (a loaded machine, RT
// throttling) versus "this thread did something slow" (a stage of the step, a page fault, a
// blocking send).
//
// BenchRunner takes one LoopSample per loop iteration: how late the wake-up was, the wall time
// of each stage of the step, and -- from the kernel, via ThreadProbe -- the thread's CPU time,
// the time it spent runnable but waiting for a CPU (schedstat run delay), page faults and
// involuntary context switches over the same iteration. StallMonitor keeps a lateness
// histogram, per-stage maxima and the worst few stalls with their breakdown. All storage is
// fixed; record() does no allocation and no I/O.
#pragma once

#include <cstddef>
#include <cstdint>

namespace plat {

enum class LoopStage : std::uint8_t { kFswFrames = 0, kWorld, kLinks, kHook, kCount };
const char* to_string(LoopStage s);

struct LoopSample {
  std::uint64_t t_us = 0;            // the step's scheduled time
  std::uint64_t late_us = 0;         // how far after its deadline this iteration ended
  std::uint64_t oversleep_us = 0;    // wake-up after the requested absolute time
  std::uint64_t stage_us[static_cast<int>(LoopStage::kCount)] = {};
  // Kernel accounting over the whole iteration (sleep + work); -1 where unavailable.
  std::int64_t cpu_us = -1;          // this thread's CPU time
  std::int64_t run_delay_us = -1;    // runnable but not running (schedstat field 2)
  std::int64_t minor_faults = -1;
  std::int64_t major_faults = -1;
  std::int64_t involuntary_switches = -1;
};

enum class StallCause : std::uint8_t {
  kNotScheduled = 0,  // the machine: most of the lateness was spent runnable, waiting for a CPU
                      // (a loaded guest, RT throttling, a higher-priority thread)
  kLateWakeup,        // the machine: the sleep ended late although the thread never waited on a
                      // run queue -- the timer was served late (on a VM: the vCPU not running)
  kOwnWork,           // this process: a stage of the step ran long on the CPU
  kBlocked,           // this process: a stage took wall time without CPU or run-queue wait
                      // (blocking I/O, a page fault)
  kUnknown,           // no kernel accounting to tell (schedstat unavailable)
};
constexpr int kStallCauses = 5;
const char* to_string(StallCause c);

struct StallRecord {
  LoopSample s;
  StallCause cause = StallCause::kUnknown;
  LoopStage slowest = LoopStage::kFswFrames;
};

class StallMonitor {
 public:
  static constexpr std::size_t kBuckets = 8;  // <=1, <=2, <=5, <=10, <=20, <=50, <=100, >100 ms
  static constexpr std::size_t kWorst = 8;
  explicit StallMonitor(std::uint64_t stall_us = 10000) : stall_us_(stall_us) {}

  void record(const LoopSample& s);
  static StallCause classify(const LoopSample& s, LoopStage* slowest);

  std::uint64_t iterations() const { return iterations_; }
  std::uint32_t bucket(std::size_t i) const { return i < kBuckets ? buckets_[i] : 0; }
  static std::uint64_t bucket_upper_us(std::size_t i);  // 0 for the last (open) bucket
  std::uint64_t stage_max_us(LoopStage s) const { return stage_max_us_[static_cast<int>(s)]; }
  std::uint64_t oversleep_max_us() const { return oversleep_max_us_; }
  std::uint32_t stalls() const { return stalls_; }
  std::uint32_t stalls_by(StallCause c) const { return by_cause_[static_cast<int>(c)]; }
  // The worst stalls seen, worst first.
  std::size_t worst_count() const { return n_worst_; }
  const StallRecord& worst(std::size_t i) const { return worst_[i]; }
  std::int64_t major_faults_total() const { return majflt_total_; }

 private:
  void keep_worst(const StallRecord& r);

  std::uint64_t stall_us_;
  std::uint64_t iterations_ = 0;
  std::uint32_t buckets_[kBuckets] = {};
  std::uint64_t stage_max_us_[static_cast<int>(LoopStage::kCount)] = {};
  std::uint64_t oversleep_max_us_ = 0;
  std::uint32_t stalls_ = 0;
  std::uint32_t by_cause_[kStallCauses] = {};
  StallRecord worst_[kWorst] = {};
  std::size_t n_worst_ = 0;
  std::int64_t majflt_total_ = 0;
};

// The calling thread's kernel accounting (open() in the thread to be measured). Reads
// /proc/thread-self/schedstat with pread on a descriptor opened once, getrusage(RUSAGE_THREAD)
// and CLOCK_THREAD_CPUTIME_ID: a few microseconds per read, no allocation.
struct ThreadCounters {
  std::int64_t cpu_us = -1;
  std::int64_t run_delay_us = -1;
  std::int64_t minor_faults = -1;
  std::int64_t major_faults = -1;
  std::int64_t involuntary_switches = -1;
};

class ThreadProbe {
 public:
  ~ThreadProbe();
  bool open();  // false: schedstat unavailable (the other counters still work)
  ThreadCounters read() const;
  // b - a into the sample's kernel fields (-1 where either side is missing).
  static void delta(const ThreadCounters& a, const ThreadCounters& b, LoopSample& out);

 private:
  int fd_ = -1;
};

}  // namespace plat

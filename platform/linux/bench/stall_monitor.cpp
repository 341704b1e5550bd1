#include "stall_monitor.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace plat {

namespace {
constexpr std::uint64_t kUpperUs[StallMonitor::kBuckets] = {1000, 2000, 5000, 10000, 20000, 50000, 100000, 0};

std::int64_t diff(std::int64_t a, std::int64_t b) { return (a < 0 || b < 0 || b < a) ? -1 : b - a; }
}  // namespace

const char* to_string(LoopStage s) {
  switch (s) {
    case LoopStage::kFswFrames: return "fsw_frames";
    case LoopStage::kWorld: return "world";
    case LoopStage::kLinks: return "links";
    case LoopStage::kHook: return "ground_hook";
    case LoopStage::kCount: break;
  }
  return "?";
}

const char* to_string(StallCause c) {
  switch (c) {
    case StallCause::kNotScheduled: return "waited_for_cpu";
    case StallCause::kLateWakeup: return "late_wakeup";
    case StallCause::kOwnWork: return "own_work";
    case StallCause::kBlocked: return "blocked";
    case StallCause::kUnknown: return "unknown";
  }
  return "?";
}

std::uint64_t StallMonitor::bucket_upper_us(std::size_t i) { return i < kBuckets ? kUpperUs[i] : 0; }

StallCause StallMonitor::classify(const LoopSample& s, LoopStage* slowest) {
  std::uint64_t work = 0, top = 0;
  int top_i = 0;
  for (int i = 0; i < static_cast<int>(LoopStage::kCount); ++i) {
    work += s.stage_us[i];
    if (s.stage_us[i] > top) {
      top = s.stage_us[i];
      top_i = i;
    }
  }
  if (slowest != nullptr) *slowest = static_cast<LoopStage>(top_i);
  if (s.run_delay_us < 0) return StallCause::kUnknown;
  // Half the lateness waiting for a CPU: the machine, not the bench, held the step back.
  const std::uint64_t lateness = s.late_us > 0 ? s.late_us : 1;
  if (static_cast<std::uint64_t>(s.run_delay_us) * 2 >= lateness) return StallCause::kNotScheduled;
  if (s.oversleep_us * 2 >= lateness) return StallCause::kLateWakeup;
  if (s.cpu_us >= 0 && static_cast<std::uint64_t>(s.cpu_us) * 2 >= work && work * 2 >= lateness) {
    return StallCause::kOwnWork;
  }
  return StallCause::kBlocked;
}

void StallMonitor::record(const LoopSample& s) {
  ++iterations_;
  std::size_t b = kBuckets - 1;
  for (std::size_t i = 0; i + 1 < kBuckets; ++i) {
    if (s.late_us <= kUpperUs[i]) {
      b = i;
      break;
    }
  }
  ++buckets_[b];
  for (int i = 0; i < static_cast<int>(LoopStage::kCount); ++i) {
    if (s.stage_us[i] > stage_max_us_[i]) stage_max_us_[i] = s.stage_us[i];
  }
  if (s.oversleep_us > oversleep_max_us_) oversleep_max_us_ = s.oversleep_us;
  if (s.major_faults > 0) majflt_total_ += s.major_faults;
  if (s.late_us < stall_us_) return;
  ++stalls_;
  StallRecord r;
  r.s = s;
  r.cause = classify(s, &r.slowest);
  ++by_cause_[static_cast<int>(r.cause)];
  keep_worst(r);
}

void StallMonitor::keep_worst(const StallRecord& r) {
  std::size_t at = n_worst_;
  for (std::size_t i = 0; i < n_worst_; ++i) {
    if (r.s.late_us > worst_[i].s.late_us) {
      at = i;
      break;
    }
  }
  if (at >= kWorst) return;
  const std::size_t last = n_worst_ < kWorst ? n_worst_ : kWorst - 1;
  for (std::size_t i = last; i > at; --i) worst_[i] = worst_[i - 1];
  worst_[at] = r;
  if (n_worst_ < kWorst) ++n_worst_;
}

ThreadProbe::~ThreadProbe() {
  if (fd_ >= 0) (void)::close(fd_);
}

bool ThreadProbe::open() {
  fd_ = ::open("/proc/thread-self/schedstat", O_RDONLY | O_CLOEXEC);
  return fd_ >= 0;
}

ThreadCounters ThreadProbe::read() const {
  ThreadCounters c;
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0) {
    c.cpu_us = static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
  }
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) == 0) {
    c.minor_faults = ru.ru_minflt;
    c.major_faults = ru.ru_majflt;
    c.involuntary_switches = ru.ru_nivcsw;
  }
  if (fd_ >= 0) {
    // "<ns on cpu> <ns waiting on a runqueue> <timeslices>"
    char buf[96];
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    if (n > 0) {
      buf[n] = '\0';
      char* end = nullptr;
      (void)std::strtoull(buf, &end, 10);
      if (end != nullptr && end != buf) {
        char* end2 = nullptr;
        const unsigned long long wait_ns = std::strtoull(end, &end2, 10);
        if (end2 != end) c.run_delay_us = static_cast<std::int64_t>(wait_ns / 1000ull);
      }
    }
  }
  return c;
}

void ThreadProbe::delta(const ThreadCounters& a, const ThreadCounters& b, LoopSample& out) {
  out.cpu_us = diff(a.cpu_us, b.cpu_us);
  out.run_delay_us = diff(a.run_delay_us, b.run_delay_us);
  out.minor_faults = diff(a.minor_faults, b.minor_faults);
  out.major_faults = diff(a.major_faults, b.major_faults);
  out.involuntary_switches = diff(a.involuntary_switches, b.involuntary_switches);
}

}  // namespace plat

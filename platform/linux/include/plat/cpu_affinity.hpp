// CPU placement of the flight executable's threads on the board: the scheduler thread (it runs
// every scheduled app, so it keeps the mission's time: control, touchdown, the drivers' polls)
// on one core, every other thread (the vision worker and the other background workers) on the
// cores given for them, so a long vision frame never delays a minor frame.
//
//   fsw --flight tables/hil/board.toml --rt-priority 50 --sched-cpu 1 --worker-cpus 2-3
//
// Start-up only: /proc/self/task is listed once after the workers exist; a thread created
// later inherits its creator's set.
#pragma once

#include <cstddef>
#include <cstdint>

namespace plat {

// A set of CPU numbers 0..63 as a bit mask.
struct CpuSet {
  std::uint64_t bits = 0;
  bool empty() const { return bits == 0; }
  bool has(int cpu) const { return cpu >= 0 && cpu < 64 && ((bits >> cpu) & 1u) != 0; }
  std::uint32_t count() const;
};

// Parses "2", "2,3", "1-3" or "0,2-3" (CPUs 0..63). False, with out unchanged, on anything else.
bool parse_cpu_list(const char* text, CpuSet& out);

// Pins one thread (a kernel tid) to the set. False with errno kept in *err on failure.
bool pin_thread(int tid, const CpuSet& set, int* err = nullptr);

struct PlacementResult {
  bool sched_pinned = false;
  std::uint32_t workers_pinned = 0;
  std::uint32_t workers_failed = 0;
  int first_errno = 0;
};
// The scheduler thread sched_tid to sched_set, every other thread of this process to worker_set.
PlacementResult place_threads(int sched_tid, const CpuSet& sched_set, const CpuSet& worker_set);

}  // namespace plat

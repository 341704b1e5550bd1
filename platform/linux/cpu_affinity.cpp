#include "plat/cpu_affinity.hpp"

#include <errno.h>
#include <sched.h>

#include <cstdlib>

#include "plat/thread_acct.hpp"

namespace plat {

std::uint32_t CpuSet::count() const {
  std::uint32_t n = 0;
  for (int c = 0; c < 64; ++c) n += has(c) ? 1u : 0u;
  return n;
}

namespace {
// Reads a CPU number 0..63 at *p; advances p. False if none or out of range.
bool read_cpu(const char*& p, int& cpu) {
  if (*p < '0' || *p > '9') return false;
  char* end = nullptr;
  const long v = std::strtol(p, &end, 10);
  if (end == p || v < 0 || v > 63) return false;
  cpu = static_cast<int>(v);
  p = end;
  return true;
}
}  // namespace

bool parse_cpu_list(const char* text, CpuSet& out) {
  if (text == nullptr || *text == '\0') return false;
  CpuSet s;
  const char* p = text;
  for (int item = 0; item < 64; ++item) {  // at most 64 items
    int lo = 0;
    if (!read_cpu(p, lo)) return false;
    int hi = lo;
    if (*p == '-') {
      ++p;
      if (!read_cpu(p, hi) || hi < lo) return false;
    }
    for (int c = lo; c <= hi; ++c) s.bits |= std::uint64_t{1} << c;
    if (*p == '\0') {
      out = s;
      return true;
    }
    if (*p != ',') return false;
    ++p;
  }
  return false;
}

bool pin_thread(int tid, const CpuSet& set, int* err) {
  cpu_set_t cs;
  CPU_ZERO(&cs);
  for (int c = 0; c < 64; ++c) {
    if (set.has(c)) CPU_SET(c, &cs);
  }
  if (sched_setaffinity(tid, sizeof(cs), &cs) == 0) return true;
  if (err != nullptr) *err = errno;
  return false;
}

PlacementResult place_threads(int sched_tid, const CpuSet& sched_set, const CpuSet& worker_set) {
  PlacementResult r;
  int err = 0;
  r.sched_pinned = pin_thread(sched_tid, sched_set, &err);
  if (!r.sched_pinned) r.first_errno = err;
  ThreadAcct threads[64];
  const std::size_t n = read_process_threads(threads, 64);
  for (std::size_t i = 0; i < n; ++i) {
    if (threads[i].tid == sched_tid) continue;
    if (pin_thread(threads[i].tid, worker_set, &err)) {
      ++r.workers_pinned;
    } else {
      ++r.workers_failed;
      if (r.first_errno == 0) r.first_errno = err;
    }
  }
  return r;
}

}  // namespace plat

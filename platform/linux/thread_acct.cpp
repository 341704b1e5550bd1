#include "plat/thread_acct.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "plat/clock.hpp"

namespace plat {

namespace {
bool read_small_file(const char* path, char* buf, std::size_t cap) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) return false;
  const std::size_t n = std::fread(buf, 1, cap - 1, f);
  std::fclose(f);
  buf[n] = '\0';
  return n > 0;
}

bool parse_schedstat(const char* buf, std::uint64_t& cpu_ns, std::uint64_t& wait_ns, std::uint64_t& slices) {
  unsigned long long a = 0, b = 0, c = 0;
  if (std::sscanf(buf, "%llu %llu %llu", &a, &b, &c) != 3) return false;
  cpu_ns = a;
  wait_ns = b;
  slices = c;
  return true;
}

bool read_schedstat(int tid, std::uint64_t& cpu_ns, std::uint64_t& wait_ns, std::uint64_t& slices) {
  char path[64], buf[128];
  std::snprintf(path, sizeof path, "/proc/self/task/%d/schedstat", tid);
  if (!read_small_file(path, buf, sizeof buf)) return false;
  return parse_schedstat(buf, cpu_ns, wait_ns, slices);
}

// The watch's periodic read: one descriptor opened once, pread each time (no allocation).
bool pread_schedstat(int fd, std::uint64_t& cpu_ns, std::uint64_t& wait_ns, std::uint64_t& slices) {
  char buf[128];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return false;
  buf[n] = '\0';
  return parse_schedstat(buf, cpu_ns, wait_ns, slices);
}
}  // namespace

const char* policy_name(int policy) {
  switch (policy) {
    case SCHED_OTHER: return "OTHER";
    case SCHED_FIFO: return "FIFO";
    case SCHED_RR: return "RR";
    case SCHED_BATCH: return "BATCH";
    case SCHED_IDLE: return "IDLE";
    default: return "?";
  }
}

bool read_thread_acct(int tid, ThreadAcct& out) {
  out = ThreadAcct{};
  out.tid = tid;
  if (!read_schedstat(tid, out.cpu_ns, out.wait_ns, out.slices)) return false;
  char path[64];
  std::snprintf(path, sizeof path, "/proc/self/task/%d/comm", tid);
  if (read_small_file(path, out.comm, sizeof out.comm)) {
    char* nl = std::strchr(out.comm, '\n');
    if (nl != nullptr) *nl = '\0';
  }
  const int pol = sched_getscheduler(tid);
  out.policy = pol < 0 ? 0 : pol;
  sched_param sp{};
  if (sched_getparam(tid, &sp) == 0) out.rt_priority = sp.sched_priority;
  return true;
}

std::size_t read_process_threads(ThreadAcct* out, std::size_t cap) {
  DIR* d = opendir("/proc/self/task");
  if (d == nullptr) return 0;
  std::size_t n = 0;
  for (dirent* e = readdir(d); e != nullptr && n < cap; e = readdir(d)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    if (read_thread_acct(std::atoi(e->d_name), out[n])) ++n;
  }
  closedir(d);
  return n;
}

void print_threads(const char* prefix) {
  ThreadAcct t[32];
  const std::size_t n = read_process_threads(t, 32);
  for (std::size_t i = 0; i < n; ++i) {
    std::printf("%s %d %s %s %d: cpu %.2f s, runnable-waiting %.3f s, timeslices %llu\n", prefix, t[i].tid, t[i].comm,
                policy_name(t[i].policy), t[i].rt_priority, t[i].cpu_ns * 1e-9, t[i].wait_ns * 1e-9,
                static_cast<unsigned long long>(t[i].slices));
  }
}

bool SchedWatch::start(int tid, std::uint32_t period_us) {
  std::uint64_t a, b, c;
  if (!read_schedstat(tid, a, b, c)) return false;
  stop_.store(false);
  th_ = std::thread(&SchedWatch::loop, this, tid, period_us);
  return true;
}

void SchedWatch::stop() {
  stop_.store(true);
  if (th_.joinable()) th_.join();
}

void SchedWatch::loop(int tid, std::uint32_t period_us) {
  char path[64];
  std::snprintf(path, sizeof path, "/proc/self/task/%d/schedstat", tid);
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;
  const std::uint64_t t0 = MonotonicClock::raw_us();
  std::uint64_t cpu = 0, wait = 0, slices = 0;
  if (!pread_schedstat(fd, cpu, wait, slices)) {
    (void)::close(fd);
    return;
  }
  std::uint64_t last = t0;
  while (!stop_.load()) {
    usleep(period_us);
    std::uint64_t c2 = 0, w2 = 0, s2 = 0;
    if (!pread_schedstat(fd, c2, w2, s2)) break;  // the thread is gone
    const std::uint64_t now = MonotonicClock::raw_us();
    if (now - last > max_gap_us_.load()) max_gap_us_.store(now - last);
    const std::uint64_t dw = w2 > wait ? w2 - wait : 0;
    if (dw > max_wait_step_ns_.load()) {
      max_wait_step_ns_.store(dw);
      max_wait_at_us_.store(now - t0);
    }
    if (dw > 10000000ull) over_10ms_.fetch_add(1);
    const std::uint64_t dc = c2 > cpu ? c2 - cpu : 0;
    if (dc > max_cpu_step_ns_.load()) {
      max_cpu_step_ns_.store(dc);
      max_cpu_at_us_.store(now - t0);
    }
    cpu = c2;
    wait = w2;
    last = now;
  }
  (void)::close(fd);
}

}  // namespace plat

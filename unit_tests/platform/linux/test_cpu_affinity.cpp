// CPU lists for --sched-cpu / --worker-cpus, and pinning this test's own threads.
#include <CppUTest/TestHarness.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "plat/cpu_affinity.hpp"

using namespace plat;

TEST_GROUP(CpuList){};

TEST(CpuList, ParsesSinglesListsAndRanges) {
  CpuSet s;
  CHECK(parse_cpu_list("2", s));
  CHECK_EQUAL(std::uint64_t{1} << 2, s.bits);
  CHECK(parse_cpu_list("0,2-3", s));
  CHECK_EQUAL(0xDu, s.bits);
  CHECK_EQUAL(3u, s.count());
  CHECK(parse_cpu_list("63", s));
  CHECK(s.has(63));
}

TEST(CpuList, RejectsAnythingElseAndKeepsTheOldSet) {
  CpuSet s;
  CHECK(parse_cpu_list("1", s));
  const char* bad[] = {"", "a", "1,", ",1", "3-1", "64", "-1", "1-", "1 2", "1;2", "99999999999999999999"};
  for (const char* b : bad) {
    CHECK_FALSE_TEXT(parse_cpu_list(b, s), b);
    CHECK_EQUAL(std::uint64_t{1} << 1, s.bits);
  }
  CHECK_FALSE(parse_cpu_list(nullptr, s));
}

TEST_GROUP(CpuPlacement){};

TEST(CpuPlacement, PinsTheSchedulerAndEveryOtherThread) {
  cpu_set_t allowed;
  CHECK_EQUAL(0, sched_getaffinity(0, sizeof allowed, &allowed));
  int first = -1;
  for (int c = 0; c < 64 && first < 0; ++c) {
    if (CPU_ISSET(c, &allowed)) first = c;
  }
  CHECK(first >= 0);
  CpuSet one;
  one.bits = std::uint64_t{1} << first;
  std::atomic<int> worker_tid{0};
  std::atomic<bool> stop{false};
  std::thread worker([&] {
    worker_tid = static_cast<int>(gettid());
    while (!stop) usleep(1000);
  });
  while (worker_tid == 0) usleep(1000);
  const PlacementResult r = place_threads(static_cast<int>(gettid()), one, one);
  cpu_set_t got;
  CHECK_EQUAL(0, sched_getaffinity(worker_tid, sizeof got, &got));
  const int worker_cpus = CPU_COUNT(&got);
  const bool worker_on_first = CPU_ISSET(first, &got);
  stop = true;
  worker.join();
  CHECK(r.sched_pinned);
  CHECK(r.workers_pinned >= 1u);
  CHECK_EQUAL(0u, r.workers_failed);
  CHECK_EQUAL(1, worker_cpus);
  CHECK(worker_on_first);
  CHECK(pin_thread(static_cast<int>(gettid()), CpuSet{allowed.__bits[0]}));  // give the rest back
  int err = 0;
  CHECK_FALSE(pin_thread(static_cast<int>(gettid()), CpuSet{}, &err));  // empty set: EINVAL
  CHECK_EQUAL(EINVAL, err);
}

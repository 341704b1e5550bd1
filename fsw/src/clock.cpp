#include "fsw/clock.hpp"

#include <cerrno>
#include <ctime>

namespace fsw {

std::uint64_t RealClock::monotonic_ns() {
  timespec ts{};
  // CLOCK_MONOTONIC cannot fail with a valid pointer; checked anyway per the rules.
  if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0;
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

RealClock::RealClock() : epoch_ns_(monotonic_ns()) {}

std::uint64_t RealClock::now_us() const { return (monotonic_ns() - epoch_ns_) / 1000u; }

void RealClock::sleep_until_us(std::uint64_t t_us) {
  const std::uint64_t abs_ns = epoch_ns_ + t_us * 1000u;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(abs_ns / 1000000000ull);
  ts.tv_nsec = static_cast<long>(abs_ns % 1000000000ull);
  // Absolute sleep: a signal interrupting it just resumes toward the same instant. Bounded:
  // each retry only happens on EINTR, and the caller's stop flag is checked by the loop above.
  for (int i = 0; i < 1000; ++i) {
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc != EINTR) return;
  }
}

void LockstepClock::advance_to(std::uint64_t t_us) {
  std::uint64_t cur = now_us_.load(std::memory_order_relaxed);
  while (t_us > cur && !now_us_.compare_exchange_weak(cur, t_us, std::memory_order_acq_rel)) {
  }
}

}  // namespace fsw

#include "plat/clock.hpp"

#include <ctime>

namespace plat {

std::uint64_t MonotonicClock::raw_us() {
  timespec ts{};
  // clock_gettime(CLOCK_MONOTONIC) cannot fail on Linux with a valid pointer; keep 0 if it does.
  if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0;
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec) / 1000ull;
}

MonotonicClock::MonotonicClock() : epoch_us_(raw_us()) {}

std::uint64_t MonotonicClock::now_us() const { return raw_us() - epoch_us_; }

}  // namespace plat

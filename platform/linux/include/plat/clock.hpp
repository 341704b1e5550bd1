// Time seam for the drivers. Drivers stamp samples on the mission clock through this
// interface, so tests drive time by hand and the flight build adapts the executive's clock.
#pragma once

#include <cstdint>

namespace plat {

class TimeSource {
 public:
  virtual ~TimeSource() = default;
  virtual std::uint64_t now_us() const = 0;
};

// CLOCK_MONOTONIC, zero at construction (mission time when built at executive start).
class MonotonicClock final : public TimeSource {
 public:
  MonotonicClock();
  std::uint64_t now_us() const override;
  // Raw CLOCK_MONOTONIC in microseconds (shared by processes on one machine: bench and fsw).
  static std::uint64_t raw_us();

 private:
  std::uint64_t epoch_us_;
};

// Hand-stepped clock for tests and lockstep tools.
class ManualClock final : public TimeSource {
 public:
  std::uint64_t now_us() const override { return t_us_; }
  void set(std::uint64_t t_us) { t_us_ = t_us; }
  void advance(std::uint64_t dt_us) { t_us_ += dt_us; }

 private:
  std::uint64_t t_us_ = 0;
};

}  // namespace plat

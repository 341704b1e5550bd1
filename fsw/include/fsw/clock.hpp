// Mission clock: microseconds since executive start, on one of two implementations.
//   RealClock      CLOCK_MONOTONIC; sleep_until_us() uses clock_nanosleep(TIMER_ABSTIME) so
//                  periodic schedules never accumulate drift.
//   LockstepClock  simulated time: it only moves when the scheduler advances it, so a run is
//                  deterministic and as fast as the CPU allows.
#pragma once

#include <atomic>
#include <cstdint>

namespace fsw {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::uint64_t now_us() const = 0;
  // Returns when now_us() >= t_us (real) or immediately after setting time (lockstep).
  virtual void sleep_until_us(std::uint64_t t_us) = 0;
  virtual bool is_lockstep() const = 0;
};

class RealClock final : public Clock {
 public:
  RealClock();  // epoch = construction time
  std::uint64_t now_us() const override;
  void sleep_until_us(std::uint64_t t_us) override;
  bool is_lockstep() const override { return false; }
  // Raw CLOCK_MONOTONIC in ns, for the epoch-independent measurements (execution times).
  static std::uint64_t monotonic_ns();

 private:
  std::uint64_t epoch_ns_;
};

class LockstepClock final : public Clock {
 public:
  explicit LockstepClock(std::uint64_t start_us = 0) : now_us_(start_us) {}
  std::uint64_t now_us() const override { return now_us_.load(std::memory_order_acquire); }
  // Time never goes backwards: an earlier t_us is ignored.
  void sleep_until_us(std::uint64_t t_us) override { advance_to(t_us); }
  void advance_to(std::uint64_t t_us);
  bool is_lockstep() const override { return true; }

 private:
  std::atomic<std::uint64_t> now_us_;
};

}  // namespace fsw

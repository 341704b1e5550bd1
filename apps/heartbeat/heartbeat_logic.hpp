// Heartbeat logic: no bus, no OS. Counts cycles, decides when to beat, and checks that cycles
// arrive at the expected interval.
#pragma once

#include <cstdint>

#include "heartbeat_table.hpp"

namespace heartbeat {

struct StepResult {
  bool beat = false;
  bool late = false;              // this cycle came later than the tolerance allows
  std::uint32_t interval_us = 0;  // since the previous cycle (0 on the first)
};

class HeartbeatLogic {
 public:
  void configure(const Params& p);
  StepResult step(std::uint64_t now_us);
  void reset_counters();

  const Params& params() const { return params_; }
  std::uint32_t cycles() const { return cycles_; }
  std::uint32_t beats() const { return beats_; }
  std::uint32_t late_cycles() const { return late_; }
  std::uint32_t last_interval_us() const { return last_interval_us_; }
  std::uint32_t max_interval_us() const { return max_interval_us_; }

 private:
  Params params_;
  std::uint64_t limit_us_ = 1200000;
  bool have_prev_ = false;
  std::uint64_t prev_us_ = 0;
  std::uint32_t cycles_ = 0;
  std::uint32_t beats_ = 0;
  std::uint32_t late_ = 0;
  std::uint32_t last_interval_us_ = 0;
  std::uint32_t max_interval_us_ = 0;
};

}  // namespace heartbeat

#include "heartbeat_logic.hpp"

namespace heartbeat {

void HeartbeatLogic::configure(const Params& p) {
  params_ = p;
  const double period_us = 1e6 / p.nominal_rate_hz;
  limit_us_ = static_cast<std::uint64_t>(period_us * (1.0 + p.late_tolerance));
}

StepResult HeartbeatLogic::step(std::uint64_t now_us) {
  StepResult r;
  if (have_prev_ && now_us >= prev_us_) {
    const std::uint64_t dt = now_us - prev_us_;
    r.interval_us = dt > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(dt);
    last_interval_us_ = r.interval_us;
    if (r.interval_us > max_interval_us_) max_interval_us_ = r.interval_us;
    if (dt > limit_us_) {
      r.late = true;
      ++late_;
    }
  }
  have_prev_ = true;
  prev_us_ = now_us;
  ++cycles_;
  r.beat = (cycles_ % static_cast<std::uint32_t>(params_.beat_divisor)) == 0;
  if (r.beat) ++beats_;
  return r;
}

void HeartbeatLogic::reset_counters() {
  late_ = 0;
  max_interval_us_ = 0;
}

}  // namespace heartbeat

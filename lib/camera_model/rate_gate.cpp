#include "rate_gate.hpp"

namespace camera {

void RateGate::configure(std::uint32_t period_us, std::uint32_t tolerance_us) {
  period_us_ = period_us;
  // A tolerance of a whole period or more would take every frame: keep it below half.
  tolerance_us_ = tolerance_us < period_us / 2 ? tolerance_us : period_us / 2;
}

bool RateGate::due(std::uint64_t t_us) const {
  if (period_us_ == 0) return false;
  if (!have_last_ || t_us < last_us_) return true;  // first frame, or the clock went back
  return t_us - last_us_ + tolerance_us_ >= period_us_;
}

void RateGate::take(std::uint64_t t_us) {
  last_us_ = t_us;
  have_last_ = true;
}

}  // namespace camera

#include "camera_logic.hpp"

#include <cmath>

namespace camera {

bool PoseInterpolator::add(std::uint64_t t, const double pos[3], const double q[4]) {
  if (count_ > 0 && t <= get(count_ - 1).t) return false;
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(n > 0.5 && n < 1.5) || !std::isfinite(pos[0] + pos[1] + pos[2])) return false;
  Sample& s = ring_[head_];
  s.t = t;
  for (int i = 0; i < 3; ++i) s.p[i] = pos[i];
  for (int i = 0; i < 4; ++i) s.q[i] = q[i] / n;
  head_ = (head_ + 1) % kCapacity;
  if (count_ < kCapacity) ++count_;
  return true;
}

PoseAt PoseInterpolator::at(std::uint64_t t, std::uint64_t max_gap_us) const {
  PoseAt out;
  if (count_ == 0) return out;
  const Sample& newest = get(count_ - 1);
  if (t >= newest.t) {
    // Exposure after the newest sample (pose latency): usable only if very close.
    if (t - newest.t > max_gap_us) return out;
    for (int i = 0; i < 3; ++i) out.position_m[i] = newest.p[i];
    for (int i = 0; i < 4; ++i) out.quat_wxyz[i] = newest.q[i];
    out.extrapolated = true;
    return out;
  }
  for (int i = count_ - 1; i > 0; --i) {
    const Sample& b = get(i);
    const Sample& a = get(i - 1);
    if (!(a.t <= t && t < b.t)) continue;
    if (b.t - a.t > max_gap_us) return out;
    const double f = static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t);
    for (int k = 0; k < 3; ++k) out.position_m[k] = a.p[k] + f * (b.p[k] - a.p[k]);
    double d = a.q[0] * b.q[0] + a.q[1] * b.q[1] + a.q[2] * b.q[2] + a.q[3] * b.q[3];
    double bq[4] = {b.q[0], b.q[1], b.q[2], b.q[3]};
    if (d < 0) { d = -d; for (double& v : bq) v = -v; }  // shortest arc
    double wa = 1 - f, wb = f;
    if (d < 0.9995) {
      const double th = std::acos(d), s = std::sin(th);
      wa = std::sin((1 - f) * th) / s;
      wb = std::sin(f * th) / s;
    }
    double n = 0;
    for (int k = 0; k < 4; ++k) { out.quat_wxyz[k] = wa * a.q[k] + wb * bq[k]; n += out.quat_wxyz[k] * out.quat_wxyz[k]; }
    n = std::sqrt(n);
    for (double& v : out.quat_wxyz) v /= n;
    out.valid = true;
    return out;
  }
  return out;  // older than every sample kept
}

bool FrameDemand::set(std::uint8_t consumer, std::uint32_t period_us, std::uint32_t tolerance_us) {
  if (consumer >= kMaxConsumers) return false;
  if (period_us != 0 && (period_us < kMinPeriodUs || period_us > kMaxPeriodUs)) return false;
  RateGate& g = gate_[consumer];
  const bool resumed = g.period_us() == 0 && period_us != 0;
  g.configure(period_us, tolerance_us);
  if (resumed) g.reset();  // after "no frames", the next frame is due at once
  registered_ = static_cast<std::uint8_t>(registered_ | (1u << consumer));
  return true;
}

bool FrameDemand::due(std::uint64_t t_us) const {
  if (registered_ == 0) return true;
  for (std::uint8_t i = 0; i < kMaxConsumers; ++i) {
    if ((registered_ & (1u << i)) != 0 && gate_[i].due(t_us)) return true;
  }
  return false;
}

void FrameDemand::taken(std::uint64_t exposure_us) {
  for (std::uint8_t i = 0; i < kMaxConsumers; ++i) {
    if ((registered_ & (1u << i)) != 0 && gate_[i].due(exposure_us)) gate_[i].take(exposure_us);
  }
}

std::uint32_t FrameDemand::period_us(std::uint8_t consumer) const {
  return consumer < kMaxConsumers ? gate_[consumer].period_us() : 0;
}

void FrameDemand::clear() {
  for (RateGate& g : gate_) g = RateGate{};
  registered_ = 0;
}

bool PendingFrames::push(const PendingFrame& f) {
  if (count_ == kCapacity) return false;
  ring_[(tail_ + count_) % kCapacity] = f;
  ++count_;
  return true;
}

void PendingFrames::pop_oldest() {
  if (count_ == 0) return;
  tail_ = (tail_ + 1) % kCapacity;
  --count_;
}

bool frame_pose_ready(const PoseInterpolator& poses, std::uint64_t exposure_mid_us, std::uint64_t now_us,
                      std::uint64_t pose_wait_us) {
  if (pose_wait_us == 0 || poses.brackets(exposure_mid_us)) return true;
  return now_us >= exposure_mid_us + pose_wait_us;
}

}  // namespace camera

// Vehicle pose at exposure: a fixed ring of recent POSE.STATE samples, linear interpolation
// of position and slerp of attitude between the two samples that bracket the exposure time.
// Plain class, no bus.
#pragma once

#include <cstdint>

#include "fsw/devices.hpp"
#include "fsw/frame_pool.hpp"
#include "rate_gate.hpp"

namespace camera {

struct PoseAt {
  double position_m[3] = {0, 0, 0};
  double quat_wxyz[4] = {1, 0, 0, 0};
  bool valid = false;         // bracketed and interpolated
  bool extrapolated = false;  // nearest sample used (exposure just past the newest sample)
};

class PoseInterpolator {
 public:
  static constexpr int kCapacity = 64;
  // Samples must arrive in time order; older or duplicate times are ignored (returns false).
  bool add(std::uint64_t time_us, const double pos[3], const double quat_wxyz[4]);
  // max_gap_us: widest bracket (or distance to the nearest sample) accepted.
  PoseAt at(std::uint64_t t_us, std::uint64_t max_gap_us) const;
  int size() const { return count_; }
  void clear() { count_ = 0; head_ = 0; }
  // A state newer than t_us has arrived, so at(t_us) interpolates instead of holding the
  // newest state.
  bool brackets(std::uint64_t t_us) const { return count_ > 0 && get(count_ - 1).t > t_us; }

 private:
  struct Sample {
    std::uint64_t t;
    double p[3];
    double q[4];
  };
  const Sample& get(int i) const { return ring_[(head_ - count_ + i + kCapacity) % kCapacity]; }  // 0 = oldest
  Sample ring_[kCapacity];
  int head_ = 0;   // next write
  int count_ = 0;
};


// Frame demand of the camera's consumers (CAMERA.SET_DEMAND): each consumer slot says how
// often it takes a frame. With on-demand grabbing the camera app grabs (and so, in SIL,
// renders) a frame only when some registered consumer is due. Before any consumer has
// registered every frame is due, so a consumer that never registers is never starved.
class FrameDemand {
 public:
  static constexpr std::uint8_t kMaxConsumers = 4;
  static constexpr std::uint32_t kMinPeriodUs = 1000;      // 1 kHz: faster is a bad command
  static constexpr std::uint32_t kMaxPeriodUs = 60000000;  // one frame a minute
  // period_us 0: this consumer takes no frames. False (nothing changed) for a consumer id
  // out of range or a period outside [kMinPeriodUs, kMaxPeriodUs].
  bool set(std::uint8_t consumer, std::uint32_t period_us, std::uint32_t tolerance_us);
  bool registered() const { return registered_ != 0; }
  // Tick-time test before a grab: t_us is the tick time (the exposure is at or before it).
  bool due(std::uint64_t t_us) const;
  // After a grab: every consumer due at the frame's exposure counts it as taken.
  void taken(std::uint64_t exposure_us);
  std::uint32_t period_us(std::uint8_t consumer) const;
  void clear();

 private:
  RateGate gate_[kMaxConsumers];
  std::uint8_t registered_ = 0;  // bit per consumer
};

// Frames grabbed but not yet announced: each waits until the pose source has delivered a
// state past its exposure. Motion capture arrives 10-30 ms late, so at grab time the newest
// state is older than the exposure; announcing then would hold that older state, a
// v x latency error in the camera position which, where the speed changes between the two
// frames of a pair, is an error in the baseline and so in the scale of everything vision
// measures. A fixed FIFO, no heap; the oldest leaves first so frames stay in order.
struct PendingFrame {
  fsw::FrameHandle handle;
  fsw::dev::CameraFrameMeta meta;
};

class PendingFrames {
 public:
  static constexpr int kCapacity = 4;
  bool push(const PendingFrame& f);  // false if full
  bool empty() const { return count_ == 0; }
  bool full() const { return count_ == kCapacity; }
  int size() const { return count_; }
  const PendingFrame& oldest() const { return ring_[tail_]; }
  void pop_oldest();

 private:
  PendingFrame ring_[kCapacity];
  int tail_ = 0;
  int count_ = 0;
};

// When a pending frame is announced: once a state past its exposure is in (its pose is then
// interpolated), or when pose_wait_us has passed since the exposure without one (it then goes
// out with the nearest state, or none, and is counted), or at once when the wait is 0.
bool frame_pose_ready(const PoseInterpolator& poses, std::uint64_t exposure_mid_us, std::uint64_t now_us,
                      std::uint64_t pose_wait_us);

}  // namespace camera

// Vehicle pose at exposure: a fixed ring of recent POSE.STATE samples, linear interpolation
// of position and slerp of attitude between the two samples that bracket the exposure time.
// Plain class, no bus.
#pragma once

#include <cstdint>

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

}  // namespace camera

// A consumer's frame rate out of a faster camera stream (the camera app's demand and the
// vision app's frame choice apply the same rule). Plain class, no bus.
#pragma once

#include <cstdint>

namespace camera {

// Takes frames at a consumer's rate out of a faster camera stream. A frame is due when its
// mid-exposure is at least one period after the last frame taken, less a tolerance of half a
// camera frame: the 30 Hz schedule steps 30 or 35 ms, so an exact period test would drift
// off the every-third-frame pattern a 10 Hz consumer expects. Period 0 means no frames.
// Plain class, no bus; the camera app (what to render) and the vision app (what to process)
// apply the same rule, so in lockstep the camera renders exactly the frames vision takes.
class RateGate {
 public:
  void configure(std::uint32_t period_us, std::uint32_t tolerance_us);
  bool due(std::uint64_t t_us) const;
  void take(std::uint64_t t_us);
  void reset() { have_last_ = false; }  // the next frame is due (after a pause)
  std::uint32_t period_us() const { return period_us_; }

 private:
  std::uint32_t period_us_ = 0;
  std::uint32_t tolerance_us_ = 0;
  std::uint64_t last_us_ = 0;
  bool have_last_ = false;
};

}  // namespace camera

// Accelerometer-only touchdown detector (paper section 3.4.1: "the onboard accelerometer
// readings are employed to detect touch down and cut off the motor power").
//
// Physics it relies on: in the final drop the controller holds thrust low, so the body-z
// specific force sits well below g (the vehicle is accelerating down). First contact stops
// the fall within a few milliseconds: the legs' reaction shows as a sharp, large rise of
// body-z specific force (an impulse), far steeper than anything the thrust can produce
// through the motor lag. The detector therefore fires on
//   (1) a median-of-3 filtered signal (one-sample spikes cannot pass),
//   (2) its rise above a slow baseline by at least impulse_mps2,
//   (3) with a jerk (rise over jerk_window samples) of at least jerk_mps3,
//   (4) held for persistence samples,
// and only while armed (autonomy arms it in final descent). The baseline freezes while a
// candidate is open so the impulse cannot drag it up.
#pragma once

#include <cstdint>

#include "fsw/devices.hpp"
#include "touchdown_params.hpp"

namespace touchdown {


struct DetectorStatus {
  bool armed = false;
  bool fired = false;
  std::uint64_t fire_time_us = 0;
  double filtered_fz_mps2 = 0;
  double baseline_fz_mps2 = 0;
  double peak_rise_mps2 = 0;     // largest filtered rise above baseline since arming
  std::uint32_t candidates = 0;  // candidates opened (and possibly abandoned) since arming
  std::uint32_t samples = 0;
  std::uint32_t gaps = 0;
};

class TouchdownDetector {
 public:
  static constexpr std::uint32_t kMaxWindow = 8;

  explicit TouchdownDetector(const DetectorConfig& cfg = DetectorConfig{}) : cfg_(cfg) {}
  void configure(const DetectorConfig& cfg) { cfg_ = cfg; }
  static bool config_valid(const DetectorConfig& cfg);

  void arm();
  void disarm();
  // Feed one sample; returns true on the sample that fires (latched until disarm/arm).
  bool feed(const fsw::dev::ImuSample& s);
  const DetectorStatus& status() const { return st_; }

 private:
  void restart_filters();
  double median3(double a, double b, double c) const;

  DetectorConfig cfg_;
  DetectorStatus st_;
  double raw_[3] = {0, 0, 0};
  std::uint32_t raw_n_ = 0;
  double hist_[kMaxWindow + 1] = {0};  // filtered values, ring
  std::uint32_t hist_n_ = 0;
  std::uint32_t hist_head_ = 0;
  std::uint64_t last_time_us_ = 0;
  std::uint32_t armed_samples_ = 0;
  std::uint32_t persist_ = 0;
  bool candidate_ = false;
  bool baseline_init_ = false;
};

}  // namespace touchdown

// Small estimators the missions build on, each with fixed storage (no heap): a scalar
// median, the vehicle's recent positions (velocity at a frame's exposure, windowed offsets),
// the platform's yaw from the views (landing) and the opening's edges (ingress).
#pragma once

#include <cmath>
#include <cstdint>

#include "mission_types.hpp"

namespace autonomy {

// Median of up to kCap samples: a few outliers must not move the estimate. Fixed storage.
class ScalarMedian {
 public:
  static constexpr std::uint32_t kCap = 128;
  void reset() { n_ = 0; }
  void add(double v);  // beyond kCap the oldest samples are overwritten
  std::uint32_t n() const { return n_ < kCap ? n_ : kCap; }
  double median() const;  // 0 when empty
  double mad() const;     // median absolute deviation from the median; 0 when empty

 private:
  double v_[kCap] = {};
  mutable double scratch_[kCap] = {};
  std::uint32_t n_ = 0;
};

// Recent vehicle positions, one per tick (kCap: 6.4 s at 20 Hz).
class PositionHistory {
 public:
  static constexpr std::uint32_t kCap = 128;
  // Keeps one sample per time: a sample not newer than the newest is dropped.
  void record(std::uint64_t t_us, const double p_m[3]);
  std::uint32_t size() const { return n_; }
  // The newest position, nullptr when empty.
  const double* newest_m() const;
  // Position at t, linearly interpolated between the samples around it (the newest when t is
  // at most one tick past it); false when t is outside the history.
  bool position_at(std::uint64_t t_us, double p_m[3]) const;
  // Velocity at t (central difference over +-0.1 s), m/s; false when t is outside the history.
  bool velocity_at(std::uint64_t t_us, double v_mps[3]) const;
  // Sum of the horizontal offsets from ref_m of the samples newer than now - window (newest
  // first), their count, and the time of the oldest one summed (now when none).
  std::uint32_t window_offset(std::uint64_t now_us, std::uint64_t window_us, const double ref_m[3],
                              double sum_xy_m[2], std::uint64_t* oldest_us) const;

 private:
  struct Sample {
    std::uint64_t t_us = 0;
    double p_m[3] = {0, 0, 0};
  };
  const Sample& newest() const { return s_[(head_ + kCap - 1) % kCap]; }
  Sample s_[kCap];
  std::uint32_t head_ = 0, n_ = 0;  // head_: next slot to write
};

// Vision's processing period, measured from the exposure times of the frames it processed
// (every VISION.WAYPOINT, valid or not): the median of the last kCap intervals. Intervals
// longer than kGapUs span an idle vision (autonomy idles it outside detection and
// refinement) and are not intervals of processing.
class FramePeriod {
 public:
  static constexpr std::uint32_t kCap = 8;
  static constexpr std::uint64_t kGapUs = 5000000;
  void reset() { n_ = 0; have_last_ = false; }
  void record(std::uint64_t exposure_us);
  // The measured period, or assumed_s while fewer than two frames have been seen.
  double period_s(double assumed_s) const;
  std::uint32_t intervals() const { return n_ < kCap ? n_ : kCap; }

 private:
  double dt_s_[kCap] = {};
  std::uint32_t n_ = 0;
  std::uint64_t last_us_ = 0;
  bool have_last_ = false;
};

// A waypoint's frame pair: the velocities at its two exposures agree within max_dv_mps (a
// pose-latency error in the pair's baseline is latency x velocity change). False when an
// exposure is outside the history or the reference time is unknown.
bool steady_pair(const PositionHistory& h, const VisionWaypoint& w, double max_dv_mps);
// ... the horizontal speed at both exposures is at most max_speed_mps.
bool slow_pair(const PositionHistory& h, const VisionWaypoint& w, double max_speed_mps);

// Landing: the platform top's size from the views' footprints, and how far a view's aim point
// may be off because its footprint covers only part of the top. A view that tracked features
// over part of the top gives a footprint with shorter sides, and its centre is off the top's
// centre by up to half of what is missing along each side.
// The top's size is the largest footprint that views spread over time agree on: at least
// kConfirmViews views within kSameSizeM of it in both sides, spanning at least kConfirmSpanUs.
// A footprint inflated by stray floor matches comes from one frame pair and the few frames
// that share its reference (a fraction of a second); the whole top is seen again from every
// vantage leg. Fragments agree too, but on a smaller size.
class TopSize {
 public:
  static constexpr std::uint32_t kCap = 256;          // beyond it the oldest views are overwritten
  static constexpr std::uint32_t kConfirmViews = 3;   // views that must agree on a size
  static constexpr double kSameSizeM = 0.02;          // footprints this close in both sides agree
  static constexpr std::uint64_t kConfirmSpanUs = 2000000;  // ... over at least this long
  // Two footprints agree: both sides within kSameSizeM (each given long side first).
  static bool same_size(double long_a_m, double short_a_m, double long_b_m, double short_b_m) {
    return std::fabs(long_a_m - long_b_m) <= kSameSizeM && std::fabs(short_a_m - short_b_m) <= kSameSizeM;
  }
  void reset() { n_ = head_ = 0; known_ = false; }
  // A view's footprint sides (either order) at its exposure time; ignored unless both are
  // finite and positive. Recomputes the size: O(kCap^2), once per view.
  void add(double long_m, double short_m, std::uint64_t time_us);
  std::uint32_t views() const { return n_; }
  // The largest size views spread over time agree on; false while none does.
  bool size(double& long_m, double& short_m) const;
  // Up to how far the centre of a footprint with these sides can be off the top's centre:
  // half of the largest shortfall against size(); 0 while the size is not known.
  double fragment_bias_m(double long_m, double short_m) const;

 private:
  void update_size();
  double long_[kCap] = {}, short_[kCap] = {};
  std::uint64_t time_us_[kCap] = {};
  std::uint32_t n_ = 0, head_ = 0;
  bool known_ = false;
  double size_long_m_ = 0, size_short_m_ = 0;
};

// Landing: the platform top's yaw from the views. A rectangle repeats every pi/2, so the
// samples are 4 x yaw on the circle.
class PlatformYaw {
 public:
  static constexpr std::uint32_t kCap = 128;  // beyond it the oldest samples are overwritten
  void reset() { c_ = s_ = 0; n_ = 0; }
  void add(double yaw_rad);
  std::uint32_t n() const { return n_; }
  // Yaw nearest to from_yaw_rad that squares the gear to the platform (the smallest turn, at
  // most pi/4 either way); robust: circular medoid refined over its inliers, else the circular
  // mean. False without a usable sample.
  bool gear_yaw(double from_yaw_rad, bool robust, double& out_rad) const;

 private:
  // The medoid (least summed circular distance to the others), refined by the circular mean
  // of the samples within kInlier4Rad (10 degrees of yaw) of it.
  double robust_yaw4() const;
  static constexpr double kInlier4Rad = 4.0 * 10.0 * 3.14159265358979323846 / 180.0;
  double c_ = 0, s_ = 0;  // sums of cos / sin of 4 x yaw
  double yaw4_[kCap] = {};  // 4 x yaw wrapped to (-pi, pi]
  std::uint32_t n_ = 0;
};

// Ingress: each edge of the opening (left/right along the wall tangent, bottom/top in height)
// and its depth along the heading, as medians over the sized waypoints.
class OpeningEdges {
 public:
  void reset();
  void add(const VisionWaypoint& w, double heading_rad);
  std::uint32_t n() const { return lo_.n(); }
  double width_m() const { return hi_.median() - lo_.median(); }
  double height_m() const { return top_.median() - bottom_.median(); }
  // Centre from the edge medians; false without any sized waypoint.
  bool centre(double heading_rad, double out_m[3]) const;

 private:
  ScalarMedian lo_, hi_, bottom_, top_, depth_;
};

}  // namespace autonomy

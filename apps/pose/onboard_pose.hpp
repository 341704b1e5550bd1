// OnboardPose: the pose app's onboard source. Runs the estimator (lib/estimation) on the IMU,
// range and barometer streams merged by time, and turns its state into the same
// VehicleState the mocap path gives, with a validity the rest of the flight software can
// trust: not valid while levelling, when the IMU falls silent, when the height sigma or (in
// the onboard mode) the horizontal sigma exceeds its bound.
//
// Pure logic (no bus, no OS): the app shell polls the devices and hands the samples over.
// Nothing is allocated; the only loop runs over the IMU batch it is given.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/devices.hpp"
#include "msg/pose_msgs.hpp"
#include "nav_filter.hpp"
#include "pose_monitor.hpp"
#include "pose_params.hpp"

namespace pose {

// The pose table's `source` text as a kind; false for anything else.
bool parse_source(const char* text, PoseSourceKind& out);

class OnboardPose {
 public:
  explicit OnboardPose(const PoseParams& p = PoseParams{}) { configure(p); }

  void configure(const PoseParams& p);
  // Back to levelling at the table's start position and heading, over the floor.
  void restart();

  // One cycle's samples: the IMU batch (oldest first) and the newest range and barometer
  // sample if there is one (null if not). A measurement is applied as soon as the filter has
  // integrated up to its time; one that is ahead of the IMU waits for the next batch.
  void feed(const fsw::dev::ImuSample* imu, std::size_t n, const fsw::dev::RangeSample* range,
            const fsw::dev::BaroSample* baro);
  // The visual-odometry seam (and, in onboard_height, the mocap velocity standing in for it).
  estimation::Verdict feed_velocity(const estimation::BodyVelocitySample& s);

  // The onboard state at now_us. For onboard_height, `mocap` supplies everything but the
  // height and the vertical speed and its validity is part of the result.
  void state(std::uint64_t now_us, const VehicleState* mocap, VehicleState& out) const;
  bool imu_fresh(std::uint64_t now_us) const;
  // Edges for events: the surface changes seen so far and whether the drift bound holds.
  std::uint32_t surface_changes() const { return filter_.counters().surface_changes; }

  const estimation::NavFilter& filter() const { return filter_; }
  void reset_counters() { filter_.reset_counters(); }
  // Fills the estimator part of POSE.NAV (everything but the header and device errors).
  void fill_nav(std::uint64_t now_us, PoseSourceKind source, PoseNavPkt& pkt) const;

 private:
  void apply_due();

  PoseParams params_;
  PoseSourceKind kind_ = PoseSourceKind::kMocap;
  estimation::NavFilter filter_;
  fsw::dev::RangeSample pending_range_{};
  fsw::dev::BaroSample pending_baro_{};
  bool have_range_ = false;
  bool have_baro_ = false;
};

}  // namespace pose

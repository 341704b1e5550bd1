// pose app shell: at 100 Hz, POSE.STATE from the source the table names. mocap: polls the
// pose source and runs PoseMonitor. onboard: drains the estimator's IMU reader, polls the range
// sensor and the barometer and runs OnboardPose (the pose source is never read). onboard_height:
// both, with the height and vertical speed from the estimator. The onboard modes also publish
// the estimator's health (POSE.NAV).
#pragma once

#include <memory>

#include "fsw/standard_app.hpp"
#include "onboard_pose.hpp"
#include "pose_monitor.hpp"
#include "msg/pose_msgs.hpp"
#include "pose_table.hpp"

namespace pose {

class PoseApp final : public fsw::ParamApp<PoseParams> {
 public:
  PoseApp() : ParamApp("pose", {kPoseTableSchema, kPoseCmdMid, "POSE_CMD"}) {}
  void register_app_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override { (void)cat.add(&kPoseTableSchema); }
  const PoseMonitor& monitor() const { return monitor_; }
  const OnboardPose& onboard() const { return onboard_; }
  static constexpr std::size_t kImuBatch = 128;  // > 2 cycles of a 1 kHz IMU at 100 Hz

 protected:
  void on_reset_counters() override;

 private:
  // New gates judge the next sample; the monitor keeps its state (seed, velocity filter,
  // stale timer) and its counters across a new table.
  void apply_params(const PoseParams& p, const PoseParams*) override {
    monitor_.configure(p);
    onboard_.configure(p);
  }
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;
  // True when a new mocap sample was accepted.
  bool poll_source();
  void step_onboard(std::uint64_t now_us);
  void feed_mocap_velocity();
  void note_device(fsw::dev::DevStatus st, fsw::dev::DevStatus& last, const char* what);
  void publish_state(std::uint64_t now_us);
  void publish_nav(std::uint64_t now_us);

  PoseMonitor monitor_;
  OnboardPose onboard_;
  PoseSourceKind source_ = PoseSourceKind::kMocap;
  fsw::dev::ImuSample imu_batch_[kImuBatch]{};
  PoseNavPkt nav_{};
  std::uint64_t last_nav_us_ = 0;
  std::uint32_t nav_device_errors_ = 0;
  fsw::dev::DevStatus last_imu_status_ = fsw::dev::DevStatus::kOk;
  fsw::dev::DevStatus last_range_status_ = fsw::dev::DevStatus::kOk;
  fsw::dev::DevStatus last_baro_status_ = fsw::dev::DevStatus::kOk;
  std::uint32_t surface_changes_seen_ = 0;
  bool drift_bound_held_ = true;
  VehicleStatePkt state_pkt_{};
  PoseHkPkt hk_{};
  std::uint32_t source_errors_ = 0;
  fsw::dev::DevStatus last_source_status_ = fsw::dev::DevStatus::kOk;
  bool have_published_ = false;
  bool ever_valid_ = false;  // "valid again" only after the state was valid once
};

std::unique_ptr<fsw::App> make_pose_app();

}  // namespace pose

// pose app shell: polls the pose source at 100 Hz, runs PoseMonitor, publishes POSE.STATE.
#pragma once

#include <memory>

#include "fsw/standard_app.hpp"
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

 protected:
  void on_reset_counters() override;

 private:
  // New gates judge the next sample; the monitor keeps its state (seed, velocity filter,
  // stale timer) and its counters across a new table.
  void apply_params(const PoseParams& p, const PoseParams*) override { monitor_.configure(p); }
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;
  void poll_source();
  void publish_state();

  PoseMonitor monitor_;
  VehicleStatePkt state_pkt_{};
  PoseHkPkt hk_{};
  std::uint32_t source_errors_ = 0;
  fsw::dev::DevStatus last_source_status_ = fsw::dev::DevStatus::kOk;
  bool have_published_ = false;
};

std::unique_ptr<fsw::App> make_pose_app();

}  // namespace pose

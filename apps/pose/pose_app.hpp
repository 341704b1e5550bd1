// pose app shell: polls the pose source at 100 Hz, runs PoseMonitor, publishes POSE.STATE.
#pragma once

#include <memory>

#include "fsw/app.hpp"
#include "pose_monitor.hpp"
#include "pose_msgs.hpp"
#include "pose_table.hpp"

namespace pose {

class PoseApp final : public fsw::App {
 public:
  PoseApp();
  void register_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  fsw::Status init(fsw::AppContext& ctx) override;
  void cycle(std::uint64_t now_us) override;

  const PoseMonitor& monitor() const { return monitor_; }
  const fsw::Table& table() const { return table_; }
  const PoseParams& params() const { return params_; }

 protected:
  void on_reset_counters() override;

 private:
  void activate_pending_table();
  void poll_source();
  void publish_state();
  void publish_hk(std::uint64_t now_us);

  fsw::Table table_;
  PoseParams params_;
  PoseMonitor monitor_;
  fsw::PipeId cmd_pipe_ = fsw::kInvalidPipe;
  VehicleStatePkt state_pkt_{};
  PoseHkPkt hk_{};
  std::uint64_t next_hk_us_ = 0;
  std::uint32_t source_errors_ = 0;
  fsw::dev::DevStatus last_source_status_ = fsw::dev::DevStatus::kOk;
  bool have_published_ = false;
};

std::unique_ptr<fsw::App> make_pose_app();

}  // namespace pose

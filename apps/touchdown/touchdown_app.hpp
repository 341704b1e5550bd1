// touchdown app shell: 200 Hz. Drains the IMU, runs the detector while autonomy has it
// armed, cuts the motors itself on detection (no round trip through the 20 Hz autonomy).
#pragma once

#include <memory>

#include "fsw/standard_app.hpp"
#include "pose_contact.hpp"
#include "touchdown_detector.hpp"
#include "msg/touchdown_msgs.hpp"
#include "touchdown_table.hpp"

namespace touchdown {

class TouchdownApp final : public fsw::ParamApp<TouchdownParams> {
 public:
  static constexpr std::size_t kImuBatch = 64;  // > 2 kHz / 200 Hz with margin

  TouchdownApp() : ParamApp("touchdown", {kTouchdownTableSchema, kTouchdownCmdMid, "TD_CMD"}) {}
  void register_app_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override { (void)cat.add(&kTouchdownTableSchema); }
  const TouchdownDetector& detector() const { return det_; }

 protected:
  void on_reset_counters() override;

 private:
  // The table is only taken while disarmed (TableActivation::kWhenDisarmed), so the
  // detector's baseline and persistence never change under a descent in progress.
  bool armed() const override { return det_.status().armed; }
  bool params_valid(const TouchdownParams& p, char* why, std::size_t cap) const override;
  void apply_params(const TouchdownParams& p, const TouchdownParams*) override {
    det_.configure(p);
    pose_contact_.configure({p.pose_contact_still_s, p.pose_contact_tol_m, p.pose_contact_below_m});
  }
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;
  void read_inputs();
  void check_pose_contact();
  void cut_motors();

  TouchdownDetector det_;
  PoseContact pose_contact_;
  // Latest POSE.STATE (new since the last cycle?) and the commanded height from AUTONOMY.STATUS.
  bool pose_new_ = false, pose_valid_ = false;
  std::uint64_t pose_time_us_ = 0;
  double pose_z_m_ = 0, setpoint_z_m_ = 0;
  fsw::PipeId in_pipe_ = fsw::kInvalidPipe;
  bool arm_request_ = false;
  bool motor_cut_ = false;
  std::uint32_t silent_cycles_ = 0;  // armed cycles without a sample (the armed error event)
  std::uint32_t quiet_cycles_ = 0;   // cycles without a sample, armed or not (saturates)
  fsw::dev::ImuSample batch_[kImuBatch];
  TouchdownStatusPkt status_{};
  TouchdownHkPkt hk_{};
  alignas(8) std::uint8_t rx_[fsw::kMaxPacketSize];
};

std::unique_ptr<fsw::App> make_touchdown_app();

}  // namespace touchdown

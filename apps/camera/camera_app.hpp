// Camera app shell (30 Hz slot): grabs from fsw::dev::CameraSource into the frame pool,
// attaches exposure meta and the vehicle pose at mid-exposure (interpolated from POSE.STATE,
// so a frame waits in PendingFrames until a state past its exposure has arrived), publishes
// CAMERA.FRAME. A missing camera or a failed grab is an event and a counter.
#pragma once

#include <memory>

#include "camera_logic.hpp"
#include "msg/camera_msgs.hpp"
#include "camera_calibration.hpp"
#include "fsw/standard_app.hpp"

namespace camera {

enum EventId : std::uint16_t {
  kEvtInit = 10,
  kEvtNoCamera = 11,
  kEvtGrabError = 12,
  kEvtDropped = 13,
  kEvtPoolFull = 14,
  kEvtNoPose = 15,
  kEvtSizeMismatch = 16,
  kEvtDemand = 18,
};

class CameraApp final : public fsw::ParamApp<Params> {
 public:
  static constexpr std::uint32_t kHkEveryCycles = 30;  // 1 Hz at the 30 Hz slot

  CameraApp() : ParamApp("camera", {kTableSchema, kCmdMid, "CAM_CMD", 8, kHkEveryCycles}) {}
  void register_app_messages(fsw::MessageDictionary& dict) const override { camera::register_messages(dict); }
  void register_tables(fsw::TableCatalog& cat) const override { (void)cat.add(&kTableSchema); }
  const HkPkt& hk() const { return hk_; }

 protected:
  void on_reset_counters() override;
  std::size_t command_length(std::uint8_t fc) const override;
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override;

 private:
  // Source, device, size and the camera model are start-up only (frame pool, device choice,
  // vision's copy): a table changing them is refused by the base; the rest is read per frame.
  void apply_params(const Params&, const Params*) override {}
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;
  void drain_poses();
  void grab(std::uint64_t now_us);
  void announce_ready(std::uint64_t now_us);   // pending frames whose pose is ready, oldest first
  void announce_oldest(std::uint64_t now_us);  // pool publish + CAMERA.FRAME with the pose at exposure
  std::uint32_t frame_tolerance_us() const;

  PoseInterpolator poses_;
  FrameDemand demand_;
  PendingFrames pending_;
  // Ticks not grabbed on purpose since the last grab: the source's sequence gap they leave
  // is not a drop.
  std::uint32_t not_grabbed_since_last_ = 0;
  fsw::dev::CameraSource* cam_ = nullptr;
  fsw::PipeId pose_pipe_ = fsw::kInvalidPipe;
  std::uint32_t last_source_seq_ = 0;
  bool have_seq_ = false;
  HkPkt hk_{};
  FramePkt frame_{};
};

std::unique_ptr<fsw::App> make_app();

}  // namespace camera

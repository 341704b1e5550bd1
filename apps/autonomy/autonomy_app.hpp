// autonomy app shell: 20 Hz, on the standard app base (fsw/standard_app.hpp). Feeds the mission
// core with POSE.STATE, vision waypoints, TOUCHDOWN.STATUS and operator commands; publishes
// AUTONOMY.STATUS and its events. Table policy: kOnGround (a ground table is taken only with
// the vehicle idle or motors off, refused in flight); MissionCore::config_valid is the check.
#pragma once

#include <cstdint>
#include <memory>

#include "msg/autonomy_msgs.hpp"
#include "autonomy_table.hpp"
#include "fsw/standard_app.hpp"
#include "mission_core.hpp"

namespace autonomy {

// Decodes one vision waypoint packet (vision_input.cpp, the only file that knows the vision
// app's packet layout). False if the packet is not a well-formed VISION.WAYPOINT (or a valid
// one has a non-finite position); out.valid false for a frame vision rejected (time_us set).
bool decode_vision_waypoint(const void* pkt, std::size_t len, VisionWaypoint& out);
fsw::MsgId vision_waypoint_mid();
// Modes whose logic consumes vision waypoints (vision_activity.cpp); vision idles elsewhere.
bool vision_needed(Mode m);
// VISION.SET_ACTIVE into buf; its length, or 0 if buf is too small or there is no vision app.
std::size_t build_vision_active_cmd(bool active, void* buf, std::size_t cap);

class AutonomyApp final : public fsw::ParamApp<AutonomyParams> {
 public:
  AutonomyApp();
  void register_app_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;

  const MissionCore& mission_core() const { return sm_; }

 protected:
  std::size_t command_length(std::uint8_t fc) const override;
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override;
  void on_reset_counters() override;

 private:
  bool params_valid(const AutonomyParams& p, char* why, std::size_t cap) const override;
  void apply_params(const AutonomyParams& p, const AutonomyParams* previous) override;
  // The table policy's condition: idle, or motors off after a landing (see autonomy_app.cpp).
  bool on_ground() const override;
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;

  // The camera's field of view from tables/camera.toml (the calibration's one source); false
  // if the table cannot be read.
  bool load_camera_view(fsw::AppContext& ctx);
  // The table's mission configuration with the camera's field of view.
  AutonomyConfig with_camera(const AutonomyConfig& c) const;

  void read_inputs();
  void drain_events();
  void publish_status(std::uint64_t now_us);
  // Tells vision to process or idle when the mode's need changes (retried until published).
  void update_vision_activity();

  MissionCore sm_;
  fsw::Table camera_table_;
  camera::CameraView camera_view_ = camera::camera_view(camera::Params{});
  // Latest pose, touchdown status, control output and camera HK (the last three: the
  // pre-flight gates' IMU, motor link and camera, and control's blind-descent cut).
  static constexpr std::uint32_t kInputMids = 4;
  fsw::PipeId in_pipe_ = fsw::kInvalidPipe;
  fsw::PipeId wp_pipe_ = fsw::kInvalidPipe;   // vision waypoints, queued
  AutonomyInput in_{};
  AutonomyStatusPkt status_{};
  AutonomyHkPkt hk_{};
  std::uint32_t transitions_ = 0;
  std::uint32_t wp_received_ = 0;
  std::uint32_t refused_ = 0;
  int vision_active_sent_ = -1;  // last VISION.SET_ACTIVE published: -1 none yet, 0 idle, 1 active
  alignas(8) std::uint8_t rx_[fsw::kMaxPacketSize];
};

std::unique_ptr<fsw::App> make_autonomy_app();

}  // namespace autonomy

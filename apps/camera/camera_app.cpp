#include "camera_app.hpp"

#include <cstddef>
#include <cstring>

#include "msg/pose_msgs.hpp"

namespace camera {

static_assert(FrameDemand::kMaxConsumers == kMaxDemandConsumers, "CAMERA.SET_DEMAND accepts one consumer id per FrameDemand slot");

void CameraApp::on_reset_counters() {
  const std::uint32_t present = hk_.camera_present;
  hk_ = HkPkt{};
  hk_.camera_present = present;
}

fsw::Status CameraApp::start(fsw::AppContext& ctx) {
  // Every pose sample (100 Hz) is kept so the exposure can be bracketed.
  if (ctx.sb->create_pipe("CAM_POSE", 16, pose_pipe_) != fsw::SbStatus::kOk) return fsw::Status::kError;
  if (ctx.sb->subscribe(pose_pipe_, pose::kPoseStateMid, 16) != fsw::SbStatus::kOk) return fsw::Status::kError;
  cam_ = params().forward ? ctx.devices.forward_camera : ctx.devices.down_camera;
  hk_.camera_present = cam_ != nullptr ? 1 : 0;
  if (cam_ == nullptr) {
    // Keep running: HK says so and the vision app simply gets no frames.
    event(kEvtNoCamera, fsw::EventType::kError, "no %s camera attached: no frames will be published",
          params().forward ? "forward" : "down");
  } else if (cam_->width() != params().width || cam_->height() != params().height) {
    event(kEvtSizeMismatch, fsw::EventType::kError, "camera %ux%u != table %lldx%lld", cam_->width(), cam_->height(),
          static_cast<long long>(params().width), static_cast<long long>(params().height));
    cam_ = nullptr;
    hk_.camera_present = 0;
  }
  // The camera table is the one source of the image size: the pool takes it here (start-up).
  if (ctx.frames == nullptr ||
      !ctx.frames->size_for_camera(static_cast<std::uint16_t>(params().width), static_cast<std::uint16_t>(params().height))) {
    event(kEvtSizeMismatch, fsw::EventType::kError, "frame pool missing or not %lldx%lld (it is %ux%u)",
          static_cast<long long>(params().width), static_cast<long long>(params().height),
          ctx.frames ? ctx.frames->width() : 0u, ctx.frames ? ctx.frames->height() : 0u);
    return fsw::Status::kError;
  }
  event(kEvtInit, fsw::EventType::kInfo, "initialized: source %s, %s mount, %lldx%lld, fx %.1f", params().source,
        params().mount, static_cast<long long>(params().width), static_cast<long long>(params().height), params().fx);
  return fsw::Status::kOk;
}

void CameraApp::drain_poses() {
  alignas(8) std::uint8_t buf[sizeof(pose::VehicleStatePkt)];
  for (int i = 0; i < 32; ++i) {  // bounded: more than a 30 Hz tick of 100 Hz poses
    std::size_t len = 0;
    if (ctx_->sb->receive(pose_pipe_, buf, sizeof buf, len, 0) != fsw::SbStatus::kOk) break;
    if (len != sizeof(pose::VehicleStatePkt)) continue;
    pose::VehicleStatePkt s;
    std::memcpy(&s, buf, sizeof s);
    if ((s.flags & pose::kFlagValid) == 0) continue;
    (void)poses_.add(s.time_us, s.position_m, s.quat_wxyz);
  }
}

std::uint32_t CameraApp::frame_tolerance_us() const {
  // Half a camera frame: see RateGate.
  return params().rate_hz > 0 ? static_cast<std::uint32_t>(0.5e6 / params().rate_hz) : 0u;
}

std::size_t CameraApp::command_length(std::uint8_t fc) const {
  return fc == kFcSetDemand ? sizeof(SetDemandCmd) : 0;
}

bool CameraApp::handle_command(std::uint8_t fc, const void* packet, std::size_t len) {
  if (fc != kFcSetDemand || len != sizeof(SetDemandCmd)) return false;
  SetDemandCmd c;
  std::memcpy(&c, packet, sizeof c);
  if (!demand_.set(c.consumer, c.period_us, frame_tolerance_us())) {
    event(kEvtDemand, fsw::EventType::kError, "demand refused: consumer %u (< %u), period %u us (0 or %u..%u)",
          c.consumer, FrameDemand::kMaxConsumers, c.period_us, FrameDemand::kMinPeriodUs, FrameDemand::kMaxPeriodUs);
    return false;
  }
  event(kEvtDemand, fsw::EventType::kInfo, "consumer %u takes %s%u us frames%s", c.consumer,
        c.period_us == 0 ? "no " : "", c.period_us, params().grab_on_demand ? "" : " (every frame grabbed: grab_on_demand off)");
  return true;
}

void CameraApp::grab(std::uint64_t now_us) {
  if (cam_ == nullptr) return;
  if (params().grab_on_demand && !demand_.due(now_us)) {
    // Nobody takes this frame: leave it in the source (a sim camera then never renders it).
    hk_.frames_not_demanded++;
    not_grabbed_since_last_++;
    return;
  }
  fsw::FrameHandle h;
  std::uint8_t* px = nullptr;
  if (!ctx_->frames->acquire(h, px)) {
    hk_.pool_full++;
    event(kEvtPoolFull, fsw::EventType::kError, "frame pool full: frame skipped");
    return;
  }
  fsw::dev::CameraFrameMeta meta;
  const fsw::dev::DevStatus st = cam_->grab(px, ctx_->frames->frame_bytes(), meta);
  if (st != fsw::dev::DevStatus::kOk) {
    ctx_->frames->abandon(h);
    if (st == fsw::dev::DevStatus::kNoData) {
      hk_.frames_no_data++;
    } else {
      hk_.grab_errors++;
      event(kEvtGrabError, fsw::EventType::kError, "grab failed: %s", fsw::dev::to_string(st));
    }
    return;
  }
  if (have_seq_ && meta.sequence != last_source_seq_ + 1) {
    // Frames left in the source on purpose (not demanded) replaced each other there.
    const std::uint32_t gap = meta.sequence - last_source_seq_ - 1;
    const std::uint32_t lost = gap > not_grabbed_since_last_ ? gap - not_grabbed_since_last_ : 0u;
    if (lost > 0) {
      hk_.frames_dropped += lost;
      event(kEvtDropped, fsw::EventType::kInfo, "%u frame(s) dropped by the source", lost);
    }
  }
  not_grabbed_since_last_ = 0;
  have_seq_ = true;
  last_source_seq_ = meta.sequence;
  demand_.taken(meta.exposure_mid_us);
  // Full only if poses stopped for longer than pose_wait_us across four grabs: the oldest goes
  // out now with what is known, so the queue never blocks the camera.
  if (pending_.full()) announce_oldest(now_us);
  (void)pending_.push(PendingFrame{h, meta});
}

void CameraApp::announce_ready(std::uint64_t now_us) {
  for (int i = 0; i < PendingFrames::kCapacity && !pending_.empty(); ++i) {
    const PendingFrame& f = pending_.oldest();
    if (!frame_pose_ready(poses_, f.meta.exposure_mid_us, now_us, static_cast<std::uint64_t>(params().pose_wait_us)))
      break;
    announce_oldest(now_us);
  }
}

void CameraApp::announce_oldest(std::uint64_t now_us) {
  const PendingFrame f = pending_.oldest();
  pending_.pop_oldest();
  if (!ctx_->frames->publish(f.handle, f.meta)) {
    ctx_->frames->abandon(f.handle);
    hk_.grab_errors++;
    return;
  }
  const PoseAt p = poses_.at(f.meta.exposure_mid_us, static_cast<std::uint64_t>(params().pose_max_gap_us));
  fsw::init_tlm(frame_, kFrameMid);
  fsw::set_timestamp_us(&frame_, now_us);
  frame_.handle = f.handle;
  frame_.exposure_mid_us = f.meta.exposure_mid_us;
  frame_.exposure_us = f.meta.exposure_us;
  frame_.sequence = f.meta.sequence;
  frame_.width = f.meta.width;
  frame_.height = f.meta.height;
  frame_.flags = (p.valid ? kFramePoseValid : 0u) | (p.extrapolated ? kFramePoseExtrap : 0u) |
                 (params().forward ? kFrameForward : 0u);
  std::memcpy(frame_.position_m, p.position_m, sizeof frame_.position_m);
  std::memcpy(frame_.quat_wxyz, p.quat_wxyz, sizeof frame_.quat_wxyz);
  if (p.extrapolated) hk_.frames_pose_nearest++;
  if (!p.valid && !p.extrapolated) {
    hk_.frames_no_pose++;
    event(kEvtNoPose, fsw::EventType::kInfo, "frame %u has no pose at exposure", f.meta.sequence);
  }
  (void)ctx_->sb->publish(&frame_, sizeof frame_);
  hk_.frames_published++;
}

void CameraApp::step(std::uint64_t now_us) {
  drain_poses();
  grab(now_us);
  announce_ready(now_us);
}

void CameraApp::publish_hk(std::uint64_t now_us) {
  // init_tlm zeroes the packet: carry the counters across.
  hk_.frames_pending = static_cast<std::uint32_t>(pending_.size());
  const HkPkt c = hk_;
  fsw::init_tlm(hk_, kHkMid);
  constexpr std::size_t off = offsetof(HkPkt, frames_published);
  std::memcpy(reinterpret_cast<std::uint8_t*>(&hk_) + off, reinterpret_cast<const std::uint8_t*>(&c) + off,
              sizeof(HkPkt) - off);
  fsw::set_timestamp_us(&hk_, now_us);
  fill_hk_common(hk_.common, table().crc());
  (void)ctx_->sb->publish(&hk_, sizeof hk_);
}

void register_messages(fsw::MessageDictionary& dict) {
  (void)fsw::add_tlm<FramePkt>(dict, "CAMERA.FRAME", kFrameMid, "New frame in the frame pool with the pose at exposure");
  (void)fsw::add_tlm<HkPkt>(dict, "CAMERA.HK", kHkMid, "Camera housekeeping");
  (void)fsw::add_cmd<SetDemandCmd>(dict, "CAMERA.SET_DEMAND", kCmdMid, kFcSetDemand, "A frame consumer's period (grab_on_demand grabs only frames a consumer is due for)");
}

std::unique_ptr<fsw::App> make_app() { return std::make_unique<CameraApp>(); }

}  // namespace camera

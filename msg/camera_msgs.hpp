// camera app messages and ids (block 0x1830 / 0x0830, docs/conventions.md).
//
// CAMERA.FRAME announces a frame in the fsw::FramePool: the handle (never pixels), exposure
// meta, and the vehicle pose at mid-exposure interpolated from POSE.STATE.
#pragma once

#include <cstdint>

#include "fsw/app.hpp"
#include "fsw/frame_pool.hpp"
#include "fsw/msg.hpp"

namespace camera {

constexpr std::uint16_t kApid = 0x030;
constexpr fsw::MsgId kCmdMid = fsw::make_cmd_mid(kApid);        // 0x1830
constexpr fsw::MsgId kHkMid = fsw::make_tlm_mid(kApid);         // 0x0830
constexpr fsw::MsgId kFrameMid = fsw::make_tlm_mid(kApid + 1);  // 0x0831

// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;
constexpr std::uint8_t kFcSetDemand = 2;   // SetDemandCmd: a consumer's frame period (0 = none)

// Consumer ids for CAMERA.SET_DEMAND: kMaxDemandConsumers slots (FrameDemand in the camera
// logic holds one per id; camera_app.cpp checks the two agree).
constexpr std::uint8_t kMaxDemandConsumers = 4;
constexpr std::uint8_t kConsumerVision = 0;

constexpr std::uint32_t kFramePoseValid = 1u << 0;    // pose interpolated between two states
constexpr std::uint32_t kFramePoseExtrap = 1u << 1;   // nearest state used (no bracket), short gap
constexpr std::uint32_t kFrameForward = 1u << 2;      // forward camera (else down)

#define CAMERA_FRAME_PACKET(F, A, R, P, M, D) \
  M(fsw::FrameHandle, handle) \
  D(handle.slot, "", "frame-pool slot") \
  D(handle.sequence, "", "frame-pool sequence") \
  F(std::uint64_t, exposure_mid_us, "us", "mid-exposure, mission clock") \
  F(std::uint32_t, exposure_us, "us", "exposure time") \
  F(std::uint32_t, sequence, "", "source frame counter") \
  F(std::uint16_t, width, "px", "width") \
  F(std::uint16_t, height, "px", "height") \
  F(std::uint32_t, flags, "", "bit0 pose interpolated, bit1 pose nearest, bit2 forward camera") /* kFrame* bits */ \
  A(double, position_m, 3, "m", "vehicle position at exposure, world") \
  A(double, quat_wxyz, 4, "", "vehicle attitude at exposure, body-to-world")
FSW_TLM_PACKET(FramePkt, CAMERA_FRAME_PACKET);

#define CAMERA_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, frames_published, "", "CAMERA.FRAME packets") \
  F(std::uint32_t, frames_no_data, "", "ticks without a new frame") /* grab() returned kNoData at a tick */ \
  F(std::uint32_t, frames_dropped, "", "source sequence gaps") \
  F(std::uint32_t, grab_errors, "", "grab errors") /* kError / kNotOpen / kStale */ \
  F(std::uint32_t, pool_full, "", "no free frame-pool slot") \
  F(std::uint32_t, frames_no_pose, "", "frames without a pose at exposure") \
  F(std::uint32_t, camera_present, "", "1 if a camera is attached") \
  F(std::uint32_t, frames_not_demanded, "", "grab_on_demand: ticks no consumer was due (frame not grabbed)") \
  F(std::uint32_t, frames_pose_nearest, "", "frames sent with the nearest older pose: no state past the exposure within pose_wait_us") \
  F(std::uint32_t, frames_pending, "", "frames grabbed and waiting for a pose past their exposure")
FSW_HK_PACKET(HkPkt, CAMERA_HK_PACKET);

// A frame consumer (vision) says how often it takes a frame. With grab_on_demand (camera
// table) the app grabs only frames some consumer is due for; without it every frame is
// grabbed and the demand is only recorded. period_us 0: this consumer takes none for now.
#define CAMERA_SET_DEMAND_CMD(F, A, R, P, M, D) \
  R(std::uint8_t, consumer, "", 0, kMaxDemandConsumers - 1, "consumer id (0 vision)") /* kConsumer* id */ \
  P(std::uint8_t, spare, 3) \
  F(std::uint32_t, period_us, "us", "frame period this consumer takes; 0 = none") /* 0, or 1000 .. 60,000,000 */
FSW_CMD_PACKET(SetDemandCmd, CAMERA_SET_DEMAND_CMD);

void register_messages(fsw::MessageDictionary& dict);

}  // namespace camera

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

// Consumer ids for CAMERA.SET_DEMAND (FrameDemand::kMaxConsumers slots).
constexpr std::uint8_t kConsumerVision = 0;

constexpr std::uint32_t kFramePoseValid = 1u << 0;    // pose interpolated between two states
constexpr std::uint32_t kFramePoseExtrap = 1u << 1;   // nearest state used (no bracket), short gap
constexpr std::uint32_t kFrameForward = 1u << 2;      // forward camera (else down)

struct FramePkt {
  fsw::TlmHeader hdr;
  fsw::FrameHandle handle;        // fsw::FramePool slot + sequence
  std::uint64_t exposure_mid_us;  // mission clock
  std::uint32_t exposure_us;
  std::uint32_t sequence;         // source's frame counter
  std::uint16_t width;
  std::uint16_t height;
  std::uint32_t flags;            // kFrame* bits
  double position_m[3];           // vehicle position at mid-exposure, world frame
  double quat_wxyz[4];            // vehicle attitude at mid-exposure, body-to-world
};

struct HkPkt {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint32_t frames_published;
  std::uint32_t frames_no_data;     // grab() returned kNoData at a tick
  std::uint32_t frames_dropped;     // source sequence gaps
  std::uint32_t grab_errors;        // kError / kNotOpen / kStale
  std::uint32_t pool_full;          // no free frame-pool slot
  std::uint32_t frames_no_pose;     // published without a usable pose
  std::uint32_t camera_present;     // 1 if a camera source is attached
  std::uint32_t frames_not_demanded;  // on-demand grabbing: ticks no consumer was due (not grabbed)
  std::uint32_t frames_pose_nearest;  // no pose state past the exposure within pose_wait_us: nearest used
  std::uint32_t frames_pending;       // grabbed, waiting for a pose past their exposure (now)
};

struct NoArgsCmd {
  fsw::CmdHeader hdr;
};

// A frame consumer (vision) says how often it takes a frame. With grab_on_demand (camera
// table) the app grabs only frames some consumer is due for; without it every frame is
// grabbed and the demand is only recorded. period_us 0: this consumer takes none for now.
struct SetDemandCmd {
  fsw::CmdHeader hdr;
  std::uint8_t consumer;   // kConsumer* id, < FrameDemand::kMaxConsumers
  std::uint8_t spare[3];
  std::uint32_t period_us; // 0, or 1000 .. 60,000,000
};

void register_messages(fsw::MessageDictionary& dict);

}  // namespace camera

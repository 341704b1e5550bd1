// pose app messages and ids (block 0x1820 / 0x0820, docs/conventions.md).
//
// POSE.STATE is the vehicle state every other app flies on: position, attitude, velocity at
// the time of validity of the pose sample it came from. The camera app interpolates the
// vehicle pose at exposure between consecutive POSE.STATE packets, so the packet carries the
// source sample's own time of validity (time_us), not the time it was published.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/app.hpp"
#include "fsw/msg.hpp"

namespace pose {

constexpr fsw::MsgId kPoseCmdMid = fsw::make_cmd_mid(0x20);    // 0x1820
constexpr fsw::MsgId kPoseHkMid = fsw::make_tlm_mid(0x20);     // 0x0820
constexpr fsw::MsgId kPoseStateMid = fsw::make_tlm_mid(0x21);  // 0x0821

// Function codes on kPoseCmdMid.
// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;

// State flag bits (VehicleStatePkt::flags).
constexpr std::uint32_t kFlagValid = 1u << 0;        // state usable for control
constexpr std::uint32_t kFlagStale = 1u << 1;        // no new sample within stale_timeout_us
constexpr std::uint32_t kFlagJump = 1u << 2;         // newest sample rejected as a jump
constexpr std::uint32_t kFlagReacquired = 1u << 3;   // state re-seeded after a jump run
constexpr std::uint32_t kFlagVelocityValid = 1u << 4;  // at least two samples differenced

struct VehicleStatePkt {
  fsw::TlmHeader hdr;
  std::uint64_t time_us;        // time of validity of the pose sample (mission clock)
  double position_m[3];         // world frame
  double velocity_mps[3];       // world frame, filtered difference of positions
  double quat_wxyz[4];          // body-to-world
  double euler_rad[3];          // roll, pitch, yaw (ZYX)
  std::uint32_t frame_number;   // source sequence number of the sample
  std::uint32_t flags;          // kFlag* bits
};

struct PoseHkPkt {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;      // command/error counters, table CRC
  std::uint32_t state_flags;    // newest VehicleStatePkt::flags
  std::uint32_t samples_accepted;
  std::uint32_t samples_rejected_jump;
  std::uint32_t samples_rejected_invalid;  // bad quaternion, non-finite, time going backwards
  std::uint32_t stale_events;
  std::uint32_t reacquisitions;
  std::uint32_t source_errors;            // PoseSource::poll returned kError/kNotOpen/kStale
  std::uint32_t spare;
};

// Event ids (10+; 1..9 belong to the App base).
enum PoseEventId : std::uint16_t {
  kEvPoseStarted = 10,
  kEvPoseStale = 11,
  kEvPoseJump = 12,
  kEvPoseReacquired = 13,
  kEvPoseInvalid = 14,
  kEvPoseSourceError = 15,
  kEvPoseRecovered = 16,
};

struct PoseNoArgCmd {
  fsw::CmdHeader hdr;
};

}  // namespace pose

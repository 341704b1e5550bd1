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

#define POSE_VEHICLE_STATE_PACKET(F, A, R, P, M, D) \
  F(std::uint64_t, time_us, "us", "time of validity of the pose sample") \
  A(double, position_m, 3, "m", "position, world frame") \
  A(double, velocity_mps, 3, "m/s", "velocity, world frame (filtered difference)") \
  A(double, quat_wxyz, 4, "", "attitude quaternion body-to-world (w,x,y,z)") \
  A(double, euler_rad, 3, "rad", "roll, pitch, yaw (ZYX)") \
  F(std::uint32_t, frame_number, "", "pose source frame number") /* source sequence number of the sample */ \
  F(std::uint32_t, flags, "", "bit0 valid, bit1 stale, bit2 jump, bit3 reacquired, bit4 velocity valid") /* kFlag* bits */
FSW_TLM_PACKET(VehicleStatePkt, POSE_VEHICLE_STATE_PACKET);

#define POSE_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, state_flags, "", "newest POSE.STATE flags") \
  F(std::uint32_t, samples_accepted, "", "pose samples accepted") \
  F(std::uint32_t, samples_rejected_jump, "", "samples rejected as implausible jumps") \
  F(std::uint32_t, samples_rejected_invalid, "", "samples rejected: bad quaternion, NaN, time backwards") /* bad quaternion, non-finite, time going backwards */ \
  F(std::uint32_t, stale_events, "", "times the state went stale") \
  F(std::uint32_t, reacquisitions, "", "re-seeds after a consistent run of jumps") \
  F(std::uint32_t, source_errors, "", "pose source errors (kError/kStale/kNotOpen)") /* PoseSource::poll returned kError/kNotOpen/kStale */ \
  P(std::uint32_t, spare, 1)
FSW_HK_PACKET(PoseHkPkt, POSE_HK_PACKET);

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

}  // namespace pose

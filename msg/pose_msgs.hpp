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
constexpr fsw::MsgId kPoseNavMid = fsw::make_tlm_mid(0x22);    // 0x0822 (onboard estimator health)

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
constexpr std::uint32_t kFlagOnboard = 1u << 5;        // the onboard estimator made (part of) this state
constexpr std::uint32_t kFlagDriftBound = 1u << 6;     // onboard: horizontal sigma beyond its bound (not valid)

// Pose sources (pose table key `source`; POSE.NAV source field).
enum class PoseSourceKind : std::uint32_t {
  kMocap = 0,          // the external (motion-capture) pose source
  kOnboard = 1,        // the onboard estimator only: IMU, range sensor, barometer
  kOnboardHeight = 2,  // height and vertical speed onboard, the rest from mocap (a test split)
};

// Onboard estimator status bits (PoseNavPkt::status).
constexpr std::uint32_t kNavLevelled = 1u << 0;
constexpr std::uint32_t kNavVerticalValid = 1u << 1;
constexpr std::uint32_t kNavHorizontalValid = 1u << 2;
constexpr std::uint32_t kNavImuFresh = 1u << 3;

#define POSE_VEHICLE_STATE_PACKET(F, A, R, P, M, D) \
  F(std::uint64_t, time_us, "us", "time of validity of the pose sample") \
  A(double, position_m, 3, "m", "position, world frame") \
  A(double, velocity_mps, 3, "m/s", "velocity, world frame (filtered difference)") \
  A(double, quat_wxyz, 4, "", "attitude quaternion body-to-world (w,x,y,z)") \
  A(double, euler_rad, 3, "rad", "roll, pitch, yaw (ZYX)") \
  F(std::uint32_t, frame_number, "", "pose source frame number") /* source sequence number of the sample */ \
  F(std::uint32_t, flags, "", "bit0 valid, bit1 stale, bit2 jump, bit3 reacquired, bit4 velocity valid, bit5 onboard, bit6 drift bound") /* kFlag* bits */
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

// Onboard estimator health (published only when the source is onboard or onboard_height).
// Ages count from the newest sample the filter used (0xFFFFFFFF: none yet).
#define POSE_NAV_PACKET(F, A, R, P, M, D) \
  F(std::uint64_t, time_us, "us", "filter time (newest IMU sample integrated)") \
  F(std::uint32_t, source, "", "0 mocap, 1 onboard, 2 onboard_height") /* PoseSourceKind */ \
  F(std::uint32_t, status, "", "bit0 levelled, bit1 vertical valid, bit2 horizontal valid, bit3 IMU fresh") /* kNav* bits */ \
  A(float, position_sigma_m, 3, "m", "position sigma, world x/y/z") \
  A(float, velocity_sigma_mps, 3, "m/s", "velocity sigma, world x/y/z") \
  A(float, attitude_sigma_rad, 3, "rad", "attitude error sigma, body x/y/z") \
  A(float, accel_bias_mps2, 3, "m/s^2", "estimated accelerometer bias, body") \
  A(float, gyro_bias_radps, 3, "rad/s", "estimated gyro bias, body") \
  F(float, accel_bias_z_sigma_mps2, "m/s^2", "sigma of the accelerometer z bias") \
  F(float, baro_bias_m, "m", "estimated barometer bias (reading minus height)") \
  F(float, surface_height_m, "m", "height of the surface the range sensor sees, world z") \
  F(float, range_innovation_m, "m", "newest range innovation (tilt-corrected height)") \
  F(float, range_innovation_sigma_m, "m", "its predicted sigma") \
  F(float, baro_innovation_m, "m", "newest barometer innovation") \
  F(float, baro_innovation_sigma_m, "m", "its predicted sigma") \
  A(float, velocity_innovation_mps, 3, "m/s", "newest body-velocity innovation") \
  F(float, velocity_nis, "", "its normalised innovation squared (3 dof)") \
  F(std::uint32_t, imu_age_us, "us", "since the newest IMU sample integrated") \
  F(std::uint32_t, range_age_us, "us", "since the newest range sample used") \
  F(std::uint32_t, baro_age_us, "us", "since the newest barometer sample used") \
  F(std::uint32_t, velocity_age_us, "us", "since the newest body-velocity sample used") \
  F(std::uint32_t, imu_used, "", "IMU samples integrated (or levelled on)") \
  F(std::uint32_t, imu_rejected, "", "IMU samples rejected: non-finite, out of order, no gyro, gap") \
  F(std::uint32_t, imu_gaps, "", "IMU gaps longer than max_imu_gap_us (not integrated)") \
  F(std::uint32_t, range_used, "", "range samples used") \
  F(std::uint32_t, range_rejected, "", "range samples rejected (gate, time, tilt, non-finite)") \
  F(std::uint32_t, range_out_of_window, "", "range samples with nothing in the sensor's window") \
  F(std::uint32_t, surface_changes, "", "surface steps under the beam (box edges) re-anchored") \
  F(std::uint32_t, baro_used, "", "barometer samples used") \
  F(std::uint32_t, baro_rejected, "", "barometer samples rejected") \
  F(std::uint32_t, velocity_used, "", "body-velocity samples used") \
  F(std::uint32_t, velocity_rejected, "", "body-velocity samples rejected") \
  F(std::uint32_t, covariance_repairs, "", "covariance diagonal terms forced back positive") \
  F(std::uint32_t, device_errors, "", "IMU, range or barometer device errors (kError/kStale/kNotOpen)") \
  P(std::uint32_t, spare, 1)
FSW_TLM_PACKET(PoseNavPkt, POSE_NAV_PACKET);

// Event ids (10+; 1..9 belong to the App base).
enum PoseEventId : std::uint16_t {
  kEvPoseStarted = 10,
  kEvPoseStale = 11,
  kEvPoseJump = 12,
  kEvPoseReacquired = 13,
  kEvPoseInvalid = 14,
  kEvPoseSourceError = 15,
  kEvPoseRecovered = 16,
  kEvPoseDriftBound = 17,     // onboard: horizontal drift bound exceeded (state not valid)
  kEvPoseSurfaceChange = 18,  // onboard: a new surface under the range beam
  kEvPoseNavDevice = 19,      // onboard: IMU, range or barometer device error
};

}  // namespace pose

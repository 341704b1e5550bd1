// touchdown app messages and ids (block 0x1870 / 0x0870, docs/conventions.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/app.hpp"
#include "fsw/msg.hpp"

namespace touchdown {

constexpr fsw::MsgId kTouchdownCmdMid = fsw::make_cmd_mid(0x70);     // 0x1870
constexpr fsw::MsgId kTouchdownHkMid = fsw::make_tlm_mid(0x70);      // 0x0870
constexpr fsw::MsgId kTouchdownStatusMid = fsw::make_tlm_mid(0x71);  // 0x0871

// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;

// TOUCHDOWN.STATUS, 200 Hz: monitor state and the motor cut.
#define TOUCHDOWN_STATUS_PACKET(F, A, R, P, M, D) \
  F(std::uint8_t, armed, "", "monitor armed") /* armed by autonomy (final descent, land here, emergency land) */ \
  F(std::uint8_t, fired, "", "touchdown detected (latched)") \
  F(std::uint8_t, motor_cut, "", "motor switch accepted the cut") \
  F(std::uint8_t, imu_silent, "", "1: no IMU sample for imu_silent_cycles cycles (autonomy's pre-flight gate)") /* or no IMU, armed or not */ \
  F(std::uint32_t, candidates, "", "impulse candidates since arming") \
  F(std::uint64_t, fire_time_us, "us", "IMU time of the detection") \
  F(float, filtered_fz_mps2, "m/s^2", "median-filtered body-z specific force") \
  F(float, baseline_fz_mps2, "m/s^2", "baseline") \
  F(float, peak_rise_mps2, "m/s^2", "largest rise since arming") \
  P(float, spare_f, 1)
FSW_TLM_PACKET(TouchdownStatusPkt, TOUCHDOWN_STATUS_PACKET);

#define TOUCHDOWN_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, imu_samples, "", "IMU samples drained") \
  F(std::uint32_t, imu_dropped, "", "IMU samples dropped by the source") /* source's own drop counter */ \
  F(std::uint32_t, detections, "", "touchdowns detected") \
  F(std::uint32_t, arm_count, "", "times armed") \
  F(std::uint32_t, cut_errors, "", "motor cut failures") /* MotorSwitch::cut() did not return kOk */ \
  F(std::uint32_t, no_imu_cycles, "", "armed cycles without an IMU sample") /* armed cycles with no sample (IMU silent) */
FSW_HK_PACKET(TouchdownHkPkt, TOUCHDOWN_HK_PACKET);

FSW_CMD_NO_ARGS(TouchdownNoArgCmd);

enum TouchdownEventId : std::uint16_t {
  kEvTdStarted = 10,
  kEvTdArmed = 11,
  kEvTdDisarmed = 12,
  kEvTdDetected = 13,
  kEvTdCutFailed = 14,
  kEvTdNoImu = 15,
  kEvTdPoseContact = 16,  // contact seen from the pose (IMU silent, or no impulse seen): motors cut
};

}  // namespace touchdown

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
struct TouchdownStatusPkt {
  fsw::TlmHeader hdr;
  std::uint8_t armed;          // armed by autonomy (final descent, land here, emergency land)
  std::uint8_t fired;          // touchdown detected (latched until disarmed)
  std::uint8_t motor_cut;      // 1 once the motor switch accepted cut()
  std::uint8_t imu_silent;     // 1: no IMU sample for imu_silent_cycles cycles (or no IMU), armed or not
  std::uint32_t candidates;    // impulse candidates opened since arming
  std::uint64_t fire_time_us;  // IMU sample time of the detection
  float filtered_fz_mps2;      // median-filtered body-z specific force
  float baseline_fz_mps2;
  float peak_rise_mps2;        // largest rise above baseline since arming
  float spare_f;
};

struct TouchdownHkPkt {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint32_t imu_samples;       // samples drained from the IMU
  std::uint32_t imu_dropped;       // source's own drop counter
  std::uint32_t detections;
  std::uint32_t arm_count;
  std::uint32_t cut_errors;        // MotorSwitch::cut() did not return kOk
  std::uint32_t no_imu_cycles;     // armed cycles with no sample (IMU silent)
};

struct TouchdownNoArgCmd {
  fsw::CmdHeader hdr;
};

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

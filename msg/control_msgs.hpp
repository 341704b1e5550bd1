// control app messages and ids (block 0x1860 / 0x0860, docs/conventions.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/app.hpp"
#include "fsw/msg.hpp"

namespace control {

constexpr fsw::MsgId kControlCmdMid = fsw::make_cmd_mid(0x60);     // 0x1860
constexpr fsw::MsgId kControlHkMid = fsw::make_tlm_mid(0x60);      // 0x0860
constexpr fsw::MsgId kControlOutputMid = fsw::make_tlm_mid(0x61);  // 0x0861

// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;

// ControlOutputPkt::mode
enum class OutputMode : std::uint8_t {
  kOff = 0,       // motors disabled: zero thrust, switch cut
  kPosition = 1,  // PID on the autonomy setpoint
  kBlind = 2,     // no usable pose or setpoint: blind descent (level, open-loop thrust)
  kIdle = 3,      // motors enabled, control not active (spin-up)
  kCut = 4,       // motors cut by control (blind-descent bound reached, or the inner loop
                  // refusing commands), latched until autonomy next turns the motors off
};

// CONTROL.OUTPUT, 100 Hz: what was sent to the inner loop and why.
struct ControlOutputPkt {
  fsw::TlmHeader hdr;
  std::uint8_t mode;            // OutputMode
  std::uint8_t tilt_limited;
  std::uint8_t thrust_limited;
  std::uint8_t sink_status;     // fsw::dev::DevStatus of the last send
  float roll_rad;
  float pitch_rad;
  float yaw_rad;
  float thrust_n;
  float tracked_setpoint_m[3];  // slewed setpoint the PID tracks
  float accel_demand_mps2[3];   // world frame, after limits
  float integrator_mps2[3];
};

struct ControlHkPkt {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint32_t commands_sent;
  std::uint32_t sink_errors;
  std::uint32_t blind_cycles;     // cycles flown level without pose
  std::uint32_t tilt_limited;     // cycles at the tilt limit
  std::uint32_t thrust_limited;   // cycles at a thrust limit
  std::uint32_t motor_arms;
  std::uint32_t motor_cuts;
  std::uint32_t stale_inputs;     // cycles with autonomy status older than the limit
};

struct ControlNoArgCmd {
  fsw::CmdHeader hdr;
};

enum ControlEventId : std::uint16_t {
  kEvCtlStarted = 10,
  kEvCtlSink = 11,
  kEvCtlMotor = 12,
  kEvCtlBlind = 13,
  kEvCtlStale = 14,     // control's own pose-age check: the pose state went stale
  kEvCtlBlindCut = 15,  // blind-descent bound reached: motors cut (what was lost, the bound)
  kEvCtlBlindEnd = 16,  // usable pose and setpoint again: blind descent ended
  kEvCtlLinkCut = 17,   // the inner loop refused sink_error_cut_cycles commands in a row: motors cut
};

}  // namespace control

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
#define CONTROL_OUTPUT_PACKET(F, A, R, P, M, D) \
  F(std::uint8_t, mode, "", "0 off, 1 position, 2 blind descent, 3 idle, 4 cut by control (blind-descent bound, inner loop lost)") /* OutputMode */ \
  F(std::uint8_t, tilt_limited, "", "1 if the tilt limit was hit") \
  F(std::uint8_t, thrust_limited, "", "1 if a thrust limit was hit") \
  F(std::uint8_t, sink_status, "", "DevStatus of the attitude sink") /* fsw::dev::DevStatus of the last send */ \
  F(float, roll_rad, "rad", "roll command") \
  F(float, pitch_rad, "rad", "pitch command") \
  F(float, yaw_rad, "rad", "yaw command") \
  F(float, thrust_n, "N", "collective thrust command") \
  A(float, tracked_setpoint_m, 3, "m", "slewed setpoint") /* slewed setpoint the PID tracks */ \
  A(float, accel_demand_mps2, 3, "m/s^2", "acceleration demand (world)") /* world frame, after limits */ \
  A(float, integrator_mps2, 3, "m/s^2", "integrator contribution")
FSW_TLM_PACKET(ControlOutputPkt, CONTROL_OUTPUT_PACKET);

#define CONTROL_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, commands_sent, "", "attitude commands sent") \
  F(std::uint32_t, sink_errors, "", "attitude sink errors") \
  F(std::uint32_t, blind_cycles, "", "cycles flown level without pose") \
  F(std::uint32_t, tilt_limited, "", "cycles at the tilt limit") \
  F(std::uint32_t, thrust_limited, "", "cycles at a thrust limit") \
  F(std::uint32_t, motor_arms, "", "motor switch arms") \
  F(std::uint32_t, motor_cuts, "", "motor switch cuts") \
  F(std::uint32_t, stale_inputs, "", "cycles with stale autonomy status") /* cycles with autonomy status older than the limit */
FSW_HK_PACKET(ControlHkPkt, CONTROL_HK_PACKET);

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

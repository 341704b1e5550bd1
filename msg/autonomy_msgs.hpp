// autonomy app messages and ids (block 0x1850 / 0x0850, docs/conventions.md).
//
// AUTONOMY.STATUS (20 Hz) is both telemetry (mode, estimate) and the bus input of control
// (setpoint, motor/control flags) and touchdown (monitor arming): one packet, so what the
// ground sees is exactly what the controllers were told.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/app.hpp"
#include "fsw/msg.hpp"

namespace autonomy {

constexpr fsw::MsgId kAutonomyCmdMid = fsw::make_cmd_mid(0x50);     // 0x1850
constexpr fsw::MsgId kAutonomyHkMid = fsw::make_tlm_mid(0x50);      // 0x0850
constexpr fsw::MsgId kAutonomyStatusMid = fsw::make_tlm_mid(0x51);  // 0x0851

// Function codes on kAutonomyCmdMid (all without arguments).
// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;
constexpr std::uint8_t kFcTakeoff = 2;
constexpr std::uint8_t kFcStart = 3;     // start the mission (landing or ingress, per table)
constexpr std::uint8_t kFcAbort = 4;
constexpr std::uint8_t kFcHold = 5;
constexpr std::uint8_t kFcLandHere = 6;

// AutonomyStatusPkt::flags bits.
constexpr std::uint32_t kStMotorsEnabled = 1u << 0;
constexpr std::uint32_t kStControlActive = 1u << 1;
constexpr std::uint32_t kStBlindDescent = 1u << 2;
constexpr std::uint32_t kStTouchdownArmed = 1u << 3;
constexpr std::uint32_t kStFinalEstimate = 1u << 4;  // final_m is valid
constexpr std::uint32_t kStPoseValid = 1u << 5;
constexpr std::uint32_t kStPreciseXy = 1u << 6;  // ingress align/transit: control's precise lateral gains

struct AutonomyStatusPkt {
  fsw::TlmHeader hdr;
  std::uint8_t mode;          // autonomy::Mode
  std::uint8_t mission;       // 0 landing, 1 ingress
  std::uint8_t outcome;       // autonomy::Outcome
  std::uint8_t spare;
  std::uint32_t flags;        // kSt* bits
  std::uint32_t waypoints;    // accepted waypoints in the current estimate
  std::uint32_t waypoints_rejected;
  double setpoint_m[3];       // position setpoint, world frame
  double yaw_sp_rad;
  double max_speed_z_mps;     // 0 = control's table default
  double estimate_m[3];       // running mean of the waypoints
  double cov_xy_m2[3];        // xx, xy, yy of the waypoints
  double final_m[3];          // frozen final estimate (approach target)
  double width_m;             // ingress: median opening width over refinement
  double height_m;            // ingress: median opening height over refinement
  double time_in_mode_s;
};

struct AutonomyHkPkt {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint32_t transitions;
  std::uint32_t waypoints_received;
  std::uint32_t waypoints_ignored;
  std::uint32_t commands_refused;   // valid packets refused by the state machine (wrong mode)
  std::uint32_t events_dropped;
  std::uint8_t mode;
  std::uint8_t outcome;
  std::uint8_t vision_active;       // last VISION.SET_ACTIVE sent: 1 processing, 0 idle
  std::uint8_t spare;
  // Why waypoints were ignored (the rest of waypoints_ignored: outside detection/refinement).
  std::uint32_t waypoints_too_old;
  std::uint32_t waypoints_no_size;
  std::uint32_t waypoints_out_of_range;
  std::uint32_t waypoints_unsteady;
  std::uint32_t waypoints_fast;
  std::uint32_t waypoints_aside;
  std::uint32_t waypoints_vantage_full;
};

struct AutonomyNoArgCmd {
  fsw::CmdHeader hdr;
};

enum AutonomyAppEventId : std::uint16_t {
  kEvAutStarted = 30,
  kEvAutTable = 31,
  kEvAutNoVision = 32,
  kEvAutVision = 33,  // vision told to process or idle (VISION.SET_ACTIVE)
};

}  // namespace autonomy

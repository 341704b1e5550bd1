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

// Function codes on kAutonomyCmdMid (without arguments but SELECT_TARGET).
// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;
constexpr std::uint8_t kFcTakeoff = 2;
constexpr std::uint8_t kFcStart = 3;     // start the mission (landing or ingress, per table)
constexpr std::uint8_t kFcAbort = 4;
constexpr std::uint8_t kFcHold = 5;
constexpr std::uint8_t kFcLandHere = 6;
constexpr std::uint8_t kFcSelectTarget = 7;  // SelectTargetCmd: the operator names the landing target

// AutonomyStatusPkt::flags bits.
constexpr std::uint32_t kStMotorsEnabled = 1u << 0;
constexpr std::uint32_t kStControlActive = 1u << 1;
constexpr std::uint32_t kStBlindDescent = 1u << 2;
constexpr std::uint32_t kStTouchdownArmed = 1u << 3;
constexpr std::uint32_t kStFinalEstimate = 1u << 4;  // final_m is valid
constexpr std::uint32_t kStPoseValid = 1u << 5;
constexpr std::uint32_t kStPreciseXy = 1u << 6;  // ingress align/transit: control's precise lateral gains

#define AUTONOMY_STATUS_PACKET(F, A, R, P, M, D) \
  F(std::uint8_t, mode, "", "mode (0 idle,1 takeoff,2 hold,3 detection,4 refinement,5 approach,6 final_descent,7 touchdown,8 motors_off,9 abort,10 emergency_land,11 land_here,12 ingress_align,13 ingress_transit,14 ingress_done)") /* autonomy::Mode */ \
  F(std::uint8_t, mission, "", "0 landing, 1 ingress") \
  F(std::uint8_t, outcome, "", "0 none,1 landed,2 aborted,3 no_target,4 refused,5 passed,6 timeout,7 emergency") /* autonomy::Outcome */ \
  P(std::uint8_t, spare, 1) \
  F(std::uint32_t, flags, "", "bit0 motors, bit1 control, bit2 blind descent, bit3 touchdown armed, bit4 final estimate, bit5 pose valid, bit6 precise lateral gains (ingress pass)") /* kSt* bits */ \
  F(std::uint32_t, waypoints, "", "waypoints in the estimate") \
  F(std::uint32_t, waypoints_rejected, "", "waypoints gated out") \
  A(double, setpoint_m, 3, "m", "position setpoint (world)") \
  F(double, yaw_sp_rad, "rad", "yaw setpoint") \
  F(double, max_speed_z_mps, "m/s", "vertical slew override (0 = default)") /* 0 = control's table default */ \
  A(double, estimate_m, 3, "m", "running mean of the waypoints") \
  A(double, cov_xy_m2, 3, "m^2", "waypoint covariance xx, xy, yy") /* xx, xy, yy of the waypoints */ \
  A(double, final_m, 3, "m", "final refined estimate") /* frozen final estimate (approach target) */ \
  F(double, width_m, "m", "ingress: median opening width over refinement") \
  F(double, height_m, "m", "ingress: median opening height over refinement") \
  F(double, time_in_mode_s, "s", "time since the last transition")
FSW_TLM_PACKET(AutonomyStatusPkt, AUTONOMY_STATUS_PACKET);

#define AUTONOMY_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, transitions, "", "mode transitions") \
  F(std::uint32_t, waypoints_received, "", "vision waypoints received") \
  F(std::uint32_t, waypoints_ignored, "", "waypoints ignored (wrong mode, too old, no size)") \
  F(std::uint32_t, commands_refused, "", "commands refused in the current mode") /* valid packets refused by the state machine (wrong mode) */ \
  F(std::uint32_t, events_dropped, "", "state-machine events lost to a full queue") \
  F(std::uint8_t, mode, "", "current mode") \
  F(std::uint8_t, outcome, "", "current outcome") \
  F(std::uint8_t, vision_active, "", "1 vision asked to process (detection, refinement), 0 idled") /* last VISION.SET_ACTIVE sent: 1 processing, 0 idle */ \
  P(std::uint8_t, spare, 1) \
  /* why waypoints were ignored (the rest of waypoints_ignored: outside detection/refinement) */ \
  F(std::uint32_t, waypoints_too_old, "", "ignored: older than waypoint_max_age_s") \
  F(std::uint32_t, waypoints_no_size, "", "ignored: ingress waypoint without an opening size") \
  F(std::uint32_t, waypoints_out_of_range, "", "ignored: ingress opening not on a wall within ingress_max_range_m") \
  F(std::uint32_t, waypoints_unsteady, "", "ignored: velocity changed between the pair's exposures") \
  F(std::uint32_t, waypoints_fast, "", "ignored: landing refinement faster than landing_max_speed_mps") \
  F(std::uint32_t, waypoints_aside, "", "ignored: refinement view from aside (landing: beyond max_view_offset_m; ingress: not level with the opening)") \
  F(std::uint32_t, waypoints_vantage_full, "", "ignored: max_per_vantage already taken at this vantage point") \
  F(std::uint32_t, waypoints_fragment, "", "ignored: landing refinement view of part of the top (aim bias beyond max_fragment_bias_m)")
FSW_HK_PACKET(AutonomyHkPkt, AUTONOMY_HK_PACKET);

FSW_CMD_NO_ARGS(AutonomyNoArgCmd);
// Landing with choose_target: the top nearest this point (within its half side) is the target,
// taken as soon as detection sees it; clear = 1 hands the choice back to the rule.
#define AUTONOMY_SELECT_TARGET_CMD(F, A, R, P, M, D)                            \
  R(double, x_m, "m", -1000, 1000, "world x of the top to land on")             \
  R(double, y_m, "m", -1000, 1000, "world y of the top to land on")             \
  R(std::uint8_t, clear, "", 0, 1, "1: forget the named target (the rule picks)") \
  P(std::uint8_t, spare, 7)
FSW_CMD_PACKET(SelectTargetCmd, AUTONOMY_SELECT_TARGET_CMD);

enum AutonomyAppEventId : std::uint16_t {
  kEvAutStarted = 30,
  kEvAutTable = 31,
  kEvAutNoVision = 32,
  kEvAutVision = 33,  // vision told to process or idle (VISION.SET_ACTIVE)
};

}  // namespace autonomy

// Autonomy's vocabulary, shared by the mission core, the missions and the app shell: modes,
// outcomes, commands, the core's input and output, waypoints and events. Pure data.
#pragma once

#include <cstdint>

namespace autonomy {

enum class Mode : std::uint8_t {
  kIdle = 0,          // on the ground, motors off
  kTakeoff = 1,
  kHold = 2,          // hover at a held point, waiting for a command
  kDetection = 3,     // flying the search pattern
  kRefinement = 4,
  kApproach = 5,      // landing: above the estimate, descending inside the radial tolerance
  kFinalDescent = 6,  // landing: fast drop, touchdown monitor armed
  kTouchdown = 7,     // touchdown detected, motors being cut
  kMotorsOff = 8,     // landed, motors off (terminal until a new takeoff)
  kAbort = 9,
  kEmergencyLand = 10,
  kLandHere = 11,     // operator "land here": descend at v_des, monitor armed
  kIngressAlign = 12, // ingress: in front of the opening on its normal
  kIngressTransit = 13,
  kIngressDone = 14,  // holding beyond the opening
};
const char* to_string(Mode m);

enum class Outcome : std::uint8_t {
  kNone = 0,
  kLanded = 1,
  kAborted = 2,
  kNoTarget = 3,
  kRefused = 4,   // ingress: the opening does not fit the vehicle
  kPassed = 5,    // ingress: through the opening and holding beyond
  kTimeout = 6,
  kEmergency = 7, // landed blind after pose loss
};
const char* to_string(Outcome o);

enum class Command : std::uint8_t { kTakeoff = 2, kStart = 3, kAbort = 4, kHold = 5, kLandHere = 6 };

// What the mission needs besides the pose, as the shell last heard it: TAKEOFF and START are
// refused (the rejection event says what is missing) unless all of it is there.
struct Readiness {
  bool imu_live = false;     // the touchdown monitor is getting IMU samples (contact detection)
  bool motor_link = false;   // a motor switch is attached and the inner loop takes commands
  bool camera = false;       // a camera is attached (vision has frames to look for the target)
};
inline Readiness all_ready() { return Readiness{true, true, true}; }

struct AutonomyInput {
  std::uint64_t now_us = 0;
  bool pose_valid = false;
  double position_m[3] = {0, 0, 0};
  double yaw_rad = 0;
  bool touchdown_detected = false;
  // Control cut the motors at its blind-descent bound (CONTROL.OUTPUT mode cut).
  bool motors_cut_by_control = false;
  Readiness ready;
};

struct VisionWaypoint {
  bool valid = true;          // false: vision processed the frame but has no waypoint from it
  // Landing, valid false: position_m is where part of a top was seen at the image border.
  bool sighting = false;
  std::uint64_t time_us = 0;  // exposure time of the frame it came from
  std::uint64_t ref_time_us = 0;  // exposure time of the pair's reference frame (0: unknown)
  double position_m[3] = {0, 0, 0};
  bool has_size = false;      // ingress: opening size measured
  double width_m = 0;
  double height_m = 0;
  // Landing: direction of a side of the platform top (world yaw; the top is a rectangle, so
  // the value is defined modulo pi/2).
  bool has_platform_yaw = false;
  double platform_yaw_rad = 0;
  // Landing, with the platform yaw: the sides of the top's footprint seen in this view (long,
  // short). A view that tracked only part of the top gives shorter sides, and its aim point is
  // off the top's centre by up to half of what is missing.
  double footprint_long_m = 0, footprint_short_m = 0;
  // Landing: the top's height above the floor plane vision fitted in the same view (0: none).
  double platform_height_m = 0;
  // Ingress: the measured wall plane's unit normal (world, from the wall toward the camera).
  bool has_wall_normal = false;
  double wall_normal[3] = {0, 0, 0};
};

struct AutonomyOutput {
  Mode mode = Mode::kIdle;
  bool motors_enabled = false;   // false: motors off / cut
  bool control_active = false;   // position control engaged (else idle thrust)
  bool blind_descent = false;    // pose lost: level attitude at reduced thrust
  bool touchdown_armed = false;
  double setpoint_m[3] = {0, 0, 0};
  double yaw_rad = 0;
  double max_speed_z_mps = 0;    // 0 = controller default
  // Ingress align and transit: control holds the line with its precise lateral gains (gusts
  // swing the vehicle +-50 mm at the table's, 20-50 mm a side is all a fitting opening leaves).
  bool precise_xy = false;
};

struct AutonomyEvent {
  std::uint16_t id = 0;
  std::uint8_t severity = 0;  // 0 debug, 1 info, 2 error, 3 critical
  char text[96] = {0};
};

// Event ids (also in msg/autonomy_msgs.hpp's docs).
enum EventId : std::uint16_t {
  kEvTransition = 10,
  kEvCmdRejected = 11,
  kEvWaypointRejected = 12,
  kEvTimeout = 13,
  kEvPoseLost = 14,
  kEvVisionLost = 15,
  kEvEstimate = 16,
  kEvNoFit = 17,
  kEvOutcome = 18,
  kEvEarlyContact = 19,
  kEvSighting = 20,      // detection turned toward part of a target seen at the image border
  kEvTarget = 21,        // landing: a target chosen among the candidates, or refused (the search goes on)
};

}  // namespace autonomy

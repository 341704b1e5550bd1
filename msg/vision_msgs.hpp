// vision app messages and ids (block 0x1840 / 0x0840, docs/conventions.md).
//
// VISION.WAYPOINT is what autonomy consumes: one packet per processed frame pair, valid or
// not (a rejected frame says why, so autonomy can tell "no target" from "no vision").
#pragma once

#include <cstdint>

#include "fsw/app.hpp"
#include "fsw/frame_pool.hpp"
#include "fsw/msg.hpp"

namespace vision {

constexpr std::uint16_t kApid = 0x040;
constexpr fsw::MsgId kCmdMid = fsw::make_cmd_mid(kApid);           // 0x1840
constexpr fsw::MsgId kHkMid = fsw::make_tlm_mid(kApid);            // 0x0840
constexpr fsw::MsgId kWaypointMid = fsw::make_tlm_mid(kApid + 1);  // 0x0841
constexpr fsw::MsgId kDiagMid = fsw::make_tlm_mid(kApid + 2);      // 0x0842

// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;
constexpr std::uint8_t kFcSetMode = 2;   // SetModeCmd: 0 landing, 1 ingress (clears tracking)
constexpr std::uint8_t kFcLoadTable = 3; // LoadTableCmd
constexpr std::uint8_t kFcSetActive = 4; // SetActiveCmd: 1 process frames, 0 idle (autonomy)

// Reject reasons (VisionResult::reason, WaypointPkt::reject_reason, HK counters index).
// Values match vision::Reject in pipeline.hpp.
constexpr int kNumRejectReasons = 15;

constexpr std::uint8_t kModeLanding = 0;
constexpr std::uint8_t kModeIngress = 1;
constexpr std::uint8_t kEdgesPlatformYaw = 4;  // WaypointPkt::edges_valid, landing
// WaypointPkt::edges_valid, landing, valid = 0: part of a top was seen at the image border and
// waypoint_m is the centroid of that part (a sighting the search may fly toward, not an aim).
constexpr std::uint8_t kEdgesSighting = 8;

struct WaypointPkt {
  fsw::TlmHeader hdr;
  std::uint64_t frame_time_us;      // mid-exposure of the current frame
  std::uint64_t ref_time_us;        // mid-exposure of the reference frame
  double waypoint_m[3];             // world frame: platform aim point / opening centre
  double platform_height_m;         // landing: platform top above the floor plane
  double opening_width_m;           // ingress: left-right edge distance on the wall
  double opening_height_m;          // ingress: top-bottom edge distance
  double opening_left_m[3];         // ingress: edge points on the wall, world frame
  double opening_right_m[3];
  double opening_top_m[3];
  double opening_bottom_m[3];
  float plane1_inlier_ratio;        // floor (landing) / wall (ingress) inliers / matches
  float plane2_inlier_ratio;        // platform inliers / off-plane, or opening outliers / off-wall
  float quality;                    // 0..1
  float baseline_m;                 // camera-centre separation of the pair
  std::uint16_t n_features;
  std::uint16_t n_matches;
  std::uint16_t n_plane1_inliers;
  std::uint16_t n_plane2_inliers;
  std::uint8_t valid;               // 1: waypoint usable
  std::uint8_t reject_reason;       // vision::Reject
  std::uint8_t mode;                // kModeLanding / kModeIngress
  std::uint8_t edges_valid;         // ingress bits: 1 width measured, 2 height measured;
                                    // landing bit 4: platform_yaw_rad measured, bit 8: sighting
  float platform_yaw_rad;           // landing: world direction of a side of the top's footprint,
                                    // [0, pi/2) (a rectangle: defined modulo pi/2)
};

struct HkPkt {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint32_t frames_processed;
  std::uint32_t waypoints_valid;
  std::uint32_t frames_skipped;     // frame could not be retained (recycled) or bad meta
  std::uint32_t last_process_us;    // wall time of the last pipeline run
  std::uint32_t reject_counts[kNumRejectReasons];  // by vision::Reject
  std::uint8_t mode;
  std::uint8_t active;              // 1 processing at process_rate_hz, 0 idle (SET_ACTIVE)
  std::uint8_t spare[2];
  std::uint32_t frames_not_due;     // frames passed over: not due at process_rate_hz, or idle
};

// Low-rate diagnostic image: a frame-pool handle holding the annotated image converted to
// grey is not possible (colour), so the packet carries a small JPEG in segments; the
// telemetry engineer's router reassembles by (image_id, segment).
constexpr std::size_t kDiagSegmentBytes = 800;
struct DiagPkt {
  fsw::TlmHeader hdr;
  std::uint32_t image_id;
  std::uint16_t segment;
  std::uint16_t segment_count;
  std::uint32_t total_bytes;
  std::uint16_t bytes;              // valid bytes in data
  std::uint16_t spare;
  std::uint8_t data[kDiagSegmentBytes];
};

struct NoArgsCmd {
  fsw::CmdHeader hdr;
};
struct SetModeCmd {
  fsw::CmdHeader hdr;
  std::uint8_t mode;
  std::uint8_t spare[7];
};
// Idle when no one needs waypoints (autonomy outside detection and refinement): the app
// takes no frames and tells the camera it needs none. Back to active clears tracking, so no
// reference frame from before the pause is paired with the new view.
struct SetActiveCmd {
  fsw::CmdHeader hdr;
  std::uint8_t active;
  std::uint8_t spare[7];
};
struct LoadTableCmd {
  fsw::CmdHeader hdr;
  char file[64];
};

void register_messages(fsw::MessageDictionary& dict);

}  // namespace vision

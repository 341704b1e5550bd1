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

#define VISION_WAYPOINT_PACKET(F, A, R, P, M, D) \
  F(std::uint64_t, frame_time_us, "us", "mid-exposure of the current frame") \
  F(std::uint64_t, ref_time_us, "us", "mid-exposure of the reference frame") \
  A(double, waypoint_m, 3, "m", "world waypoint: platform aim point / opening centre") \
  F(double, platform_height_m, "m", "platform top above the floor plane") \
  F(double, opening_width_m, "m", "opening width on the wall") /* ingress: left-right edge distance on the wall */ \
  F(double, opening_height_m, "m", "opening height on the wall") /* ingress: top-bottom edge distance */ \
  A(double, opening_left_m, 3, "m", "left edge point, world") /* ingress: edge points on the wall, world frame */ \
  A(double, opening_right_m, 3, "m", "right edge point, world") \
  A(double, opening_top_m, 3, "m", "top edge point, world") \
  A(double, opening_bottom_m, 3, "m", "bottom edge point, world") \
  F(float, plane1_inlier_ratio, "", "dominant-plane inliers / matches") /* floor (landing) / wall (ingress) inliers / matches */ \
  F(float, plane2_inlier_ratio, "", "second-plane / opening support ratio") /* platform inliers / off-plane, or opening outliers / off-wall */ \
  F(float, quality, "", "0..1") \
  F(float, baseline_m, "m", "camera travel between the frames") /* camera-centre separation of the pair */ \
  F(std::uint16_t, n_features, "", "features in the current frame") \
  F(std::uint16_t, n_matches, "", "correspondences with the reference") \
  F(std::uint16_t, n_plane1_inliers, "", "floor / wall inliers") \
  F(std::uint16_t, n_plane2_inliers, "", "platform inliers / opening outliers") \
  F(std::uint8_t, valid, "", "1 = waypoint usable") \
  F(std::uint8_t, reject_reason, "", "vision::Reject (docs/vision.md)") \
  F(std::uint8_t, mode, "", "0 landing, 1 ingress") /* kModeLanding / kModeIngress */ \
  F(std::uint8_t, edges_valid, "", "bit0 width measured, bit1 height measured, bit2 platform yaw, bit3 sighting (landing, valid = 0: waypoint_m is where part of a top was seen)") /* ingress bits: 1 width measured, 2 height measured; landing bit 4: platform_yaw_rad measured, bit 8: sighting */ \
  F(float, platform_yaw_rad, "rad", "landing: top side direction, world, [0, pi/2)") /* landing: world direction of a side of the top's footprint, [0, pi/2) (a rectangle: defined modulo pi/2) */ \
  F(float, footprint_long_m, "m", "landing (bit2 set): longer side of the top's footprint seen in this view") /* the minimum-area rectangle of the top's points: a view that tracks only part of the top gives a shorter side */ \
  F(float, footprint_short_m, "m", "landing (bit2 set): shorter side of the top's footprint seen in this view") \
  A(float, wall_normal, 3, "", "ingress: unit normal of the wall plane, world, toward the camera (0: none)")
FSW_TLM_PACKET(WaypointPkt, VISION_WAYPOINT_PACKET);

#define VISION_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, frames_processed, "", "pipeline runs") \
  F(std::uint32_t, waypoints_valid, "", "runs with a valid waypoint") \
  F(std::uint32_t, frames_skipped, "", "frames not processed (recycled, replaced, bad size)") /* frame could not be retained (recycled) or bad meta */ \
  F(std::uint32_t, last_process_us, "us", "wall time of the last run") \
  A(std::uint32_t, reject_counts, kNumRejectReasons, "", "rejects by vision::Reject index") \
  F(std::uint8_t, mode, "", "0 landing, 1 ingress") \
  F(std::uint8_t, active, "", "1 processing at process_rate_hz, 0 idle") \
  F(std::uint8_t, worker_state, "", "0 ok, 1 hung (a run past its 1 s deadline), 2 threw (no run completed since); 1 and 2: vision unavailable") \
  F(std::uint8_t, worker_exceptions, "", "pipeline runs that threw, saturating at 255") \
  F(std::uint32_t, frames_not_due, "", "frames passed over (not due at process_rate_hz, or idle)")
FSW_HK_PACKET(HkPkt, VISION_HK_PACKET);

// Low-rate diagnostic image: a frame-pool handle holding the annotated image converted to
// grey is not possible (colour), so the packet carries a small JPEG in segments; the
// telemetry engineer's router reassembles by (image_id, segment).
constexpr std::size_t kDiagSegmentBytes = 800;
#define VISION_DIAG_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, image_id, "", "image number") \
  F(std::uint16_t, segment, "", "segment index") \
  F(std::uint16_t, segment_count, "", "segments in the image") \
  F(std::uint32_t, total_bytes, "", "JPEG size") \
  F(std::uint16_t, bytes, "", "valid bytes in data") \
  P(std::uint16_t, spare, 1) \
  A(std::uint8_t, data, kDiagSegmentBytes, "", "JPEG bytes of this segment (the first `bytes` are valid)")
FSW_TLM_PACKET(DiagPkt, VISION_DIAG_PACKET);

#define VISION_SET_MODE_CMD(F, A, R, P, M, D) \
  R(std::uint8_t, mode, "", 0, 1, "0 landing, 1 ingress") \
  P(std::uint8_t, spare, 7)
FSW_CMD_PACKET(SetModeCmd, VISION_SET_MODE_CMD);
// Idle when no one needs waypoints (autonomy outside detection and refinement): the app
// takes no frames and tells the camera it needs none. Back to active clears tracking, so no
// reference frame from before the pause is paired with the new view.
#define VISION_SET_ACTIVE_CMD(F, A, R, P, M, D) \
  R(std::uint8_t, active, "", 0, 1, "1 process frames, 0 idle") \
  P(std::uint8_t, spare, 7)
FSW_CMD_PACKET(SetActiveCmd, VISION_SET_ACTIVE_CMD);
#define VISION_LOAD_TABLE_CMD(F, A, R, P, M, D) \
  A(char, file, 64, "", "table file, relative to tables/")
FSW_CMD_PACKET(LoadTableCmd, VISION_LOAD_TABLE_CMD);

void register_messages(fsw::MessageDictionary& dict);

}  // namespace vision

// The one place that knows the vision app's VISION.WAYPOINT layout (msg/vision_msgs.hpp).
#include "autonomy_app.hpp"

#include <cmath>
#include <cstring>

#if __has_include("msg/vision_msgs.hpp")
#include "msg/vision_msgs.hpp"
#define AUTONOMY_HAVE_VISION_MSGS 1
#endif

namespace autonomy {

#ifdef AUTONOMY_HAVE_VISION_MSGS
fsw::MsgId vision_waypoint_mid() { return vision::kWaypointMid; }

bool decode_vision_waypoint(const void* pkt, std::size_t len, VisionWaypoint& out) {
  if (len != sizeof(vision::WaypointPkt) || fsw::get_msg_id(pkt) != vision::kWaypointMid) return false;
  vision::WaypointPkt w;
  std::memcpy(&w, pkt, sizeof w);
  out.time_us = w.frame_time_us;
  out.ref_time_us = w.ref_time_us;
  out.valid = w.valid == 1;
  out.sighting = !out.valid && w.mode == vision::kModeLanding && (w.edges_valid & vision::kEdgesSighting) != 0 &&
                 std::isfinite(w.waypoint_m[0]) && std::isfinite(w.waypoint_m[1]) && std::isfinite(w.waypoint_m[2]);
  if (out.sighting) {
    for (int i = 0; i < 3; ++i) out.position_m[i] = w.waypoint_m[i];
  }
  if (!out.valid) return true;  // a rejected frame carries its reason, not a waypoint
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(w.waypoint_m[i])) return false;
    out.position_m[i] = w.waypoint_m[i];
  }
  // Ingress needs both edges pairs measured to judge the fit.
  out.has_size = w.mode == vision::kModeIngress && (w.edges_valid & 3u) == 3u && std::isfinite(w.opening_width_m) &&
                 std::isfinite(w.opening_height_m);
  out.width_m = out.has_size ? w.opening_width_m : 0.0;
  out.has_platform_yaw = w.mode == vision::kModeLanding && (w.edges_valid & vision::kEdgesPlatformYaw) != 0 &&
                         std::isfinite(w.platform_yaw_rad);
  out.platform_yaw_rad = out.has_platform_yaw ? w.platform_yaw_rad : 0.0;
  const bool sides = out.has_platform_yaw && std::isfinite(w.footprint_long_m) && std::isfinite(w.footprint_short_m) &&
                     w.footprint_long_m > 0 && w.footprint_short_m > 0;
  out.footprint_long_m = sides ? w.footprint_long_m : 0.0;
  out.footprint_short_m = sides ? w.footprint_short_m : 0.0;
  out.height_m = out.has_size ? w.opening_height_m : 0.0;
  out.platform_height_m =
      w.mode == vision::kModeLanding && std::isfinite(w.platform_height_m) && w.platform_height_m > 0 ? w.platform_height_m : 0.0;
  // Ingress: the wall's normal, used only as a unit vector (a zero or non-finite one is none).
  const double nn = std::sqrt(static_cast<double>(w.wall_normal[0]) * w.wall_normal[0] +
                              static_cast<double>(w.wall_normal[1]) * w.wall_normal[1] +
                              static_cast<double>(w.wall_normal[2]) * w.wall_normal[2]);
  out.has_wall_normal = w.mode == vision::kModeIngress && std::isfinite(nn) && std::fabs(nn - 1.0) < 0.01;
  for (int i = 0; i < 3; ++i) out.wall_normal[i] = out.has_wall_normal ? w.wall_normal[i] / nn : 0.0;
  return true;
}
#else
// Without the vision app there are no waypoints: detection ends in no_target at its timeout.
fsw::MsgId vision_waypoint_mid() { return fsw::make_tlm_mid(0x41); }
bool decode_vision_waypoint(const void*, std::size_t, VisionWaypoint&) { return false; }
#endif

}  // namespace autonomy

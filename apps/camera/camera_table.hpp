// Camera table schema (tables/camera.toml): source, device keys, intrinsics and mount.
// The vision app reads the same table (read-only) so both agree on the camera model.
#pragma once

#include <cstdint>

#include "fsw/table.hpp"

namespace camera {

struct Params {
  char source[16] = "sim";          // "sim" | "v4l2" | "replay"
  char device[64] = "/dev/video0";  // v4l2 device path
  char replay_path[96] = "";        // replay: frame log
  std::int64_t width = 640, height = 480;
  std::int64_t exposure_us = 4000;
  double rate_hz = 30.0;
  double fx = 420, fy = 420, cx = 319.5, cy = 239.5, k1 = 0, k2 = 0;
  char mount[16] = "down";          // "down" | "forward" | "custom" (uses mount_rpy_deg)
  double mount_rpy_deg[3] = {0, 0, 0};  // custom camera-to-body rotation, ZYX roll/pitch/yaw
  double lever_arm_m[3] = {0, 0, -0.05};  // camera centre in body frame
  std::int64_t pose_max_gap_us = 50000;   // pose bracket wider than this: frame has no pose
  std::int64_t pose_wait_us = 60000;      // a frame waits this long past exposure for a later pose
  bool grab_on_demand = false;      // grab only frames a consumer (CAMERA.SET_DEMAND) is due for
  bool forward = false;             // derived: mount == "forward"
  double r_cb[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};  // derived camera-to-body rotation
};

extern const fsw::TableSchema kTableSchema;
bool params_from_table(const fsw::TableImage& t, Params& out);
// Camera-to-body rotation for a named mount (conventions.md) or roll/pitch/yaw in degrees.
bool mount_rotation(const char* mount, const double rpy_deg[3], double r_cb[9]);

}  // namespace camera

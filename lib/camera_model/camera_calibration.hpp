// Camera parameters (tables/camera.toml), declared once, here: the one source of the image size,
// intrinsics, distortion, mount and lever arm. The camera app owns the table; the vision app
// (its camera model) and autonomy (the field of view its vantage points keep the target in)
// read the same file at start-up, read-only, so every app flies the same calibration.
#pragma once

#include <cstdint>

#include "fsw/params.hpp"

namespace camera {

// name, [type,] unit, min, max, default, flags, description. The calibration of the fitted
// camera (size, intrinsics, mount, lever arm) is required: a default would fly a wrong model.
// It is also start-up only: the vision app reads its copy of this table once at init, so a
// ground table changing the camera model is refused rather than leaving vision on the old one.
#define CAMERA_PARAMS(F, I, B, S, A)                                                                     \
  S(source, 1, 15, "sim", fsw::kRequired | fsw::kStartupOnly, "frame source: sim | v4l2 | replay")       \
  S(device, 1, 63, "/dev/video0", fsw::kStartupOnly, "V4L2 device path")                                \
  S(replay_path, 0, 63, "", fsw::kStartupOnly, "replay frame log (source = replay)")                    \
  I(width, std::int64_t, "px", 64, 2048, 640, fsw::kRequired | fsw::kStartupOnly, "image width")         \
  I(height, std::int64_t, "px", 64, 2048, 480, fsw::kRequired | fsw::kStartupOnly, "image height")       \
  I(exposure_us, std::int64_t, "us", 10, 100000, 4000, fsw::kStartupOnly,                                \
    "exposure time requested from the driver")                                                          \
  F(rate_hz, "Hz", 1, 120, 30.0, fsw::kTunable, "frame rate the schedule runs the app at")              \
  F(fx, "px", 10, 10000, 420.0, fsw::kRequired | fsw::kStartupOnly, "focal length x")                                       \
  F(fy, "px", 10, 10000, 420.0, fsw::kRequired | fsw::kStartupOnly, "focal length y")                                       \
  F(cx, "px", 0, 2048, 319.5, fsw::kRequired | fsw::kStartupOnly, "principal point x (pixel centres at integers)")          \
  F(cy, "px", 0, 2048, 239.5, fsw::kRequired | fsw::kStartupOnly, "principal point y")                                      \
  F(k1, "", -1, 1, 0.0, fsw::kRequired | fsw::kStartupOnly, "radial distortion r^2")                                        \
  F(k2, "", -1, 1, 0.0, fsw::kRequired | fsw::kStartupOnly, "radial distortion r^4")                                        \
  S(mount, 1, 15, "down", fsw::kRequired | fsw::kStartupOnly, "down | forward | custom")                 \
  A(mount_rpy_deg, double, "deg", -180, 180, 3, 3, (0.0, 0.0, 0.0), fsw::kStartupOnly,                      \
    "mount misalignment: body-frame rotation, roll pitch yaw (ZYX), applied after the mount (custom: after the down mount)")           \
  A(lever_arm_m, double, "m", -1, 1, 3, 3, (0.0, 0.0, -0.05), fsw::kRequired | fsw::kStartupOnly,                           \
    "camera centre in body frame (FLU)")                                                                \
  I(pose_max_gap_us, std::int64_t, "us", 1000, 1000000, 50000, fsw::kTunable,                           \
    "widest POSE.STATE bracket the exposure pose may be interpolated across")                          \
  I(pose_wait_us, std::int64_t, "us", 0, 200000, 60000, fsw::kTunable,                                  \
    "longest a grabbed frame waits after its exposure for a pose state past it before it goes out "    \
    "with the nearest older state (0: at once); at least the pose latency plus one pose period")       \
  B(grab_on_demand, false, fsw::kTunable,                                                               \
    "grab only frames a registered consumer is due for (SIL: frames nobody takes are never rendered)")

struct TableParams {
  FSW_PARAM_FIELDS(CAMERA_PARAMS)
};

// The table's values and what follows from them.
struct Params : TableParams {
  bool forward = false;                              // mount == "forward"
  double r_cb[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};  // camera-to-body rotation of the mount
};

// The field of view around the principal point: the nearer image border on each axis over
// the focal length (tan of the half angle a target stays in view within).
struct CameraView {
  double tan_half_w = 0;
  double tan_half_h = 0;
};
inline CameraView camera_view(const TableParams& c) {
  const double half_w_px = c.cx + 0.5 < c.width - 0.5 - c.cx ? c.cx + 0.5 : c.width - 0.5 - c.cx;
  const double half_h_px = c.cy + 0.5 < c.height - 0.5 - c.cy ? c.cy + 0.5 : c.height - 0.5 - c.cy;
  return CameraView{half_w_px / c.fx, half_h_px / c.fy};
}

extern const fsw::TableSchema kTableSchema;
bool read_params(const fsw::TableImage& t, TableParams& out);
// The table's values plus the derived mount; false if the mount is unknown.
bool read_params(const fsw::TableImage& t, Params& out);
// An app's read-only copy of the calibration: loads and activates the table file at path
// into t and reads it into out; false if the file is missing or invalid or the mount unknown
// (the table's load events name the app).
bool load_calibration(fsw::Table& t, const char* path, fsw::EventService* events, const char* app, Params& out);
// Camera-to-body rotation: the named mount (conventions.md; custom = down) followed by the
// body-frame roll/pitch/yaw in degrees (zero: the named mount itself).
bool mount_rotation(const char* mount, const double rpy_deg[3], double r_cb[9]);

}  // namespace camera

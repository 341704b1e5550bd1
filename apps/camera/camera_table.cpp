#include "camera_table.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>

namespace camera {
namespace {

const fsw::ParamDesc kParams[] = {
    {"source", fsw::ParamType::kString, "", 1, 15, true, "frame source: sim | v4l2 | replay"},
    {"device", fsw::ParamType::kString, "", 1, 63, false, "V4L2 device path", 0, "/dev/video0"},
    {"replay_path", fsw::ParamType::kString, "", 0, 95, false, "replay frame log (source = replay)", 0, ""},
    {"width", fsw::ParamType::kInt, "px", 64, 2048, true, "image width"},
    {"height", fsw::ParamType::kInt, "px", 64, 2048, true, "image height"},
    {"exposure_us", fsw::ParamType::kInt, "us", 10, 100000, true, "exposure time requested from the driver"},
    {"rate_hz", fsw::ParamType::kFloat, "Hz", 1, 120, true, "frame rate the schedule runs the app at"},
    {"fx", fsw::ParamType::kFloat, "px", 10, 10000, true, "focal length x"},
    {"fy", fsw::ParamType::kFloat, "px", 10, 10000, true, "focal length y"},
    {"cx", fsw::ParamType::kFloat, "px", 0, 2048, true, "principal point x (pixel centres at integers)"},
    {"cy", fsw::ParamType::kFloat, "px", 0, 2048, true, "principal point y"},
    {"k1", fsw::ParamType::kFloat, "", -1, 1, true, "radial distortion r^2"},
    {"k2", fsw::ParamType::kFloat, "", -1, 1, true, "radial distortion r^4"},
    {"mount", fsw::ParamType::kString, "", 1, 15, true, "down | forward | custom"},
    {"mount_rpy_deg", fsw::ParamType::kFloatArray, "deg", -180, 180, false,
     "custom mount: camera-to-body rotation, roll pitch yaw (ZYX), applied to the down mount", 0, "", 3, 3},
    {"lever_arm_m", fsw::ParamType::kFloatArray, "m", -1, 1, true, "camera centre in body frame (FLU)", 0, "", 3, 3},
    {"pose_max_gap_us", fsw::ParamType::kInt, "us", 1000, 1000000, true,
     "widest POSE.STATE bracket the exposure pose may be interpolated across"},
    {"pose_wait_us", fsw::ParamType::kInt, "us", 0, 200000, false,
     "longest a grabbed frame waits after its exposure for a pose state past it before it goes out with the nearest "
     "older state (0: at once); at least the pose latency plus one pose period",
     60000},
    {"grab_on_demand", fsw::ParamType::kBool, "", 0, 0, false,
     "grab only frames a registered consumer is due for (SIL: frames nobody takes are never rendered)", 0},
};

bool rule_source(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const char* s = t.get_string("source");
  if (!std::strcmp(s, "sim") || !std::strcmp(s, "v4l2") || !std::strcmp(s, "replay")) return true;
  std::snprintf(msg, cap, "source '%s' is not sim, v4l2 or replay", s);
  return false;
}
bool rule_mount(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const char* m = t.get_string("mount");
  if (!std::strcmp(m, "down") || !std::strcmp(m, "forward") || !std::strcmp(m, "custom")) return true;
  std::snprintf(msg, cap, "mount '%s' is not down, forward or custom", m);
  return false;
}
bool rule_principal(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_float("cx") < t.get_int("width") && t.get_float("cy") < t.get_int("height")) return true;
  std::snprintf(msg, cap, "principal point outside the image");
  return false;
}
bool rule_replay(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (std::strcmp(t.get_string("source"), "replay") != 0 || t.get_string("replay_path")[0] != '\0') return true;
  std::snprintf(msg, cap, "source = replay needs replay_path");
  return false;
}

const fsw::CrossRule kRules[] = {
    {"source_known", "source is sim, v4l2 or replay", rule_source},
    {"mount_known", "mount is down, forward or custom", rule_mount},
    {"principal_inside", "cx < width and cy < height", rule_principal},
    {"replay_has_path", "replay source names its log", rule_replay},
};

}  // namespace

const fsw::TableSchema kTableSchema = {"camera", "camera.toml",
                                       "Camera app: frame source, device keys, intrinsics and mount.", kParams,
                                       std::size(kParams), kRules, std::size(kRules)};

bool mount_rotation(const char* mount, const double rpy[3], double r[9]) {
  static const double kDown[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};
  static const double kForward[9] = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  if (!std::strcmp(mount, "down")) { std::memcpy(r, kDown, sizeof kDown); return true; }
  if (!std::strcmp(mount, "forward")) { std::memcpy(r, kForward, sizeof kForward); return true; }
  if (std::strcmp(mount, "custom") != 0) return false;
  // Body-frame rotation (ZYX) applied after the down mount: R_c = Rz Ry Rx * R_down.
  const double d2r = M_PI / 180.0;
  const double cr = std::cos(rpy[0] * d2r), sr = std::sin(rpy[0] * d2r);
  const double cp = std::cos(rpy[1] * d2r), sp = std::sin(rpy[1] * d2r);
  const double cy = std::cos(rpy[2] * d2r), sy = std::sin(rpy[2] * d2r);
  const double R[9] = {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
                       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
                       -sp,     cp * sr,                cp * cr};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += R[i * 3 + k] * kDown[k * 3 + j];
      r[i * 3 + j] = s;
    }
  return true;
}

bool params_from_table(const fsw::TableImage& t, Params& o) {
  if (t.index_of("fx") < 0 || t.index_of("lever_arm_m") < 0) return false;
  std::snprintf(o.source, sizeof o.source, "%s", t.get_string("source"));
  std::snprintf(o.device, sizeof o.device, "%s", t.get_string("device"));
  std::snprintf(o.replay_path, sizeof o.replay_path, "%s", t.get_string("replay_path"));
  std::snprintf(o.mount, sizeof o.mount, "%s", t.get_string("mount"));
  o.width = t.get_int("width", o.width);
  o.height = t.get_int("height", o.height);
  o.exposure_us = t.get_int("exposure_us", o.exposure_us);
  o.rate_hz = t.get_float("rate_hz", o.rate_hz);
  o.fx = t.get_float("fx", o.fx);
  o.fy = t.get_float("fy", o.fy);
  o.cx = t.get_float("cx", o.cx);
  o.cy = t.get_float("cy", o.cy);
  o.k1 = t.get_float("k1", o.k1);
  o.k2 = t.get_float("k2", o.k2);
  o.pose_max_gap_us = t.get_int("pose_max_gap_us", o.pose_max_gap_us);
  o.pose_wait_us = t.get_int("pose_wait_us", o.pose_wait_us);
  o.grab_on_demand = t.get_bool("grab_on_demand", false);
  if (t.get_array("mount_rpy_deg", o.mount_rpy_deg, 3) != 3) {
    o.mount_rpy_deg[0] = o.mount_rpy_deg[1] = o.mount_rpy_deg[2] = 0;
  }
  if (t.get_array("lever_arm_m", o.lever_arm_m, 3) != 3) return false;
  o.forward = std::strcmp(o.mount, "forward") == 0;
  return mount_rotation(o.mount, o.mount_rpy_deg, o.r_cb);
}

}  // namespace camera

#include "camera_calibration.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>

namespace camera {
namespace {

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(CAMERA_PARAMS)};

bool source_known(const TableParams& p, char* msg, std::size_t cap) {
  const char* s = p.source;
  if (!std::strcmp(s, "sim") || !std::strcmp(s, "v4l2") || !std::strcmp(s, "replay")) return true;
  std::snprintf(msg, cap, "source '%s' is not sim, v4l2 or replay", s);
  return false;
}
bool mount_known(const TableParams& p, char* msg, std::size_t cap) {
  const char* m = p.mount;
  if (!std::strcmp(m, "down") || !std::strcmp(m, "forward") || !std::strcmp(m, "custom")) return true;
  std::snprintf(msg, cap, "mount '%s' is not down, forward or custom", m);
  return false;
}
bool principal_inside(const TableParams& p, char* msg, std::size_t cap) {
  if (p.cx < p.width && p.cy < p.height) return true;
  std::snprintf(msg, cap, "principal point outside the image");
  return false;
}
bool replay_has_path(const TableParams& p, char* msg, std::size_t cap) {
  if (std::strcmp(p.source, "replay") != 0 || p.replay_path[0] != '\0') return true;
  std::snprintf(msg, cap, "source = replay needs replay_path");
  return false;
}

const fsw::CrossRule kRules[] = {
    {"source_known", "source is sim, v4l2 or replay", fsw::typed_rule<TableParams, &source_known>},
    {"mount_known", "mount is down, forward or custom", fsw::typed_rule<TableParams, &mount_known>},
    {"principal_inside", "cx < width and cy < height", fsw::typed_rule<TableParams, &principal_inside>},
    {"replay_has_path", "replay source names its log", fsw::typed_rule<TableParams, &replay_has_path>},
};

}  // namespace

const fsw::TableSchema kTableSchema = {"camera", "camera.toml",
                                       "Camera app: frame source, device keys, intrinsics and mount.", kParams,
                                       std::size(kParams), kRules, std::size(kRules),
                                       fsw::TableActivation::kAnyCycle};

bool mount_rotation(const char* mount, const double rpy[3], double r[9]) {
  static const double kDown[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};
  static const double kForward[9] = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  const double* base = nullptr;
  if (!std::strcmp(mount, "down") || !std::strcmp(mount, "custom")) base = kDown;
  if (!std::strcmp(mount, "forward")) base = kForward;
  if (base == nullptr) return false;
  // Body-frame rotation (ZYX) applied after the mount: R_c = Rz Ry Rx * R_mount (custom: the
  // down mount). With zero angles the named mount itself.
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
      for (int k = 0; k < 3; ++k) s += R[i * 3 + k] * base[k * 3 + j];
      r[i * 3 + j] = s;
    }
  return true;
}

FSW_PARAM_READER(TableParams, CAMERA_PARAMS)

bool read_params(const fsw::TableImage& t, Params& o) {
  if (!read_params(t, static_cast<TableParams&>(o)) || o.lever_arm_m_count != 3 || o.mount_rpy_deg_count != 3) {
    return false;
  }
  o.forward = std::strcmp(o.mount, "forward") == 0;
  return mount_rotation(o.mount, o.mount_rpy_deg, o.r_cb);
}

bool load_calibration(fsw::Table& t, const char* path, fsw::EventService* events, const char* app, Params& out) {
  return t.load(path, events, app) == fsw::TableStatus::kOk && t.activate() && read_params(t.active(), out);
}

}  // namespace camera

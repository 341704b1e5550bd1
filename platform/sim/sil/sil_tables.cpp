#include "sil_tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include "camera_model.hpp"

namespace sil {

bool read_file(const std::string& path, std::string& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::ostringstream s;
  s << f.rdbuf();
  out = s.str();
  return true;
}

bool write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  return static_cast<bool>(f);
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", v);
  return b;
}

std::string array_of(const double* v, std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + fmt(v[i]);
  return s + "]";
}

// Ingress: the search pattern runs along the wall (tangent to the mission heading) through the
// scenario's search centre, at the takeoff altitude; the camera faces the heading.
void ingress_overrides(std::string& aut, const sim::Scenario& sc) {
  const double h = sc.mission.search_heading_deg * M_PI / 180.0;
  const double tx = -std::sin(h), ty = std::cos(h);
  const double r = sc.mission.search_radius_m;
  const double cx = sc.mission.search_center_xy_m[0], cy = sc.mission.search_center_xy_m[1];
  const double z = sc.mission.takeoff_altitude_m;
  const double xs[3] = {cx - tx * r, cx + tx * r, cx};
  const double ys[3] = {cy - ty * r, cy + ty * r, cy};
  const double zs[3] = {z, z, z};
  set_key(aut, "mission", "\"ingress\"");
  set_key(aut, "ingress.ingress_yaw_rad", fmt(h));
  set_key(aut, "search_x_m", array_of(xs, 3));
  set_key(aut, "search_y_m", array_of(ys, 3));
  set_key(aut, "search_z_m", array_of(zs, 3));
  set_key(aut, "takeoff_alt_m", fmt(z));
}

// ZYX roll/pitch/yaw (degrees) of a rotation matrix, and back.
Eigen::Vector3d rpy_deg_of(const Eigen::Matrix3d& r) {
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), std::asin(-r(2, 0)), std::atan2(r(1, 0), r(0, 0))) * 180.0 / M_PI;
}
Eigen::Matrix3d rotation_of_rpy_deg(const std::array<double, 3>& rpy_deg) {
  const double d2r = M_PI / 180.0;
  return (Eigen::AngleAxisd(rpy_deg[2] * d2r, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_deg[1] * d2r, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_deg[0] * d2r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The scenario defines the camera in SIL: size and exposure from [camera]; intrinsics, mount and
// lever arm are what the flight believes: [camera] plus the [flight_camera] errors (all zero by
// default, so the flight table carries the true calibration).
void camera_overrides(std::string& cam, const sim::Scenario& sc) {
  const sim::CameraSpec& c = sc.camera;
  const sim::FlightCameraSpec& e = sc.flight_camera;
  set_key(cam, "source", "\"sim\"");
  set_key(cam, "width", std::to_string(c.width_px));
  set_key(cam, "height", std::to_string(c.height_px));
  set_key(cam, "fx", fmt(c.fx_px * (1.0 + e.fx_error_frac)));
  set_key(cam, "fy", fmt(c.fy_px * (1.0 + e.fy_error_frac)));
  set_key(cam, "cx", fmt(c.cx_px + e.cx_error_px));
  set_key(cam, "cy", fmt(c.cy_px + e.cy_error_px));
  set_key(cam, "k1", fmt(c.k1 + e.k1_error));
  set_key(cam, "k2", fmt(c.k2));
  set_key(cam, "exposure_us", std::to_string(static_cast<long>(c.exposure_us)));
  double lever_arm[3];
  for (std::size_t i = 0; i < 3; ++i) lever_arm[i] = c.lever_arm_m[i] + e.lever_arm_error_m[i];
  set_key(cam, "lever_arm_m", array_of(lever_arm, 3));
  // Grabbing renders in the simulated world: only frames a consumer takes (vision's
  // process_rate_hz, nothing while vision is idle) are worth drawing. The logger, which takes
  // any frame without a demand, is off in SIL (sil_runner.cpp).
  set_key(cam, "grab_on_demand", "true");
  const bool mount_error = e.mount_error_rpy_deg != std::array<double, 3>{0.0, 0.0, 0.0};
  if (c.mount == sim::MountKind::kCustom) {
    // The table's custom mount is R(mount_rpy_deg) x the down mount (lib/camera_model), so the
    // believed camera-to-body rotation R_err x R_true is written as R(rpy) = R_err R_true R_down^T.
    const Eigen::Matrix3d believed = rotation_of_rpy_deg(e.mount_error_rpy_deg) * sim::CameraModel::from_spec(c).R_cb();
    const Eigen::Vector3d rpy = rpy_deg_of(believed * sim::CameraModel::down_mount().transpose());
    set_key(cam, "mount", "\"custom\"");
    set_key(cam, "mount_rpy_deg", array_of(rpy.data(), 3));
    return;
  }
  set_key(cam, "mount", c.mount == sim::MountKind::kForward ? "\"forward\"" : "\"down\"");
  // A named mount's misalignment is the rotation applied after it: the error itself.
  if (mount_error) set_key(cam, "mount_rpy_deg", array_of(e.mount_error_rpy_deg.data(), 3));
}

// Landing: a lawnmower over the scenario's search square (centre +- radius), lanes 1 m apart
// along x (the down camera sees about +-0.7 m across track at 1.5 m), at the table's altitude.
void landing_overrides(std::string& aut, const sim::Scenario& sc) {
  const double cx = sc.mission.search_center_xy_m[0], cy = sc.mission.search_center_xy_m[1];
  const double r = sc.mission.search_radius_m;
  const int lanes = std::max(2, std::min(8, static_cast<int>(std::ceil(2.0 * r / 1.0)) + 1));
  double xs[16], ys[16], zs[16];
  int n = 0;
  for (int i = 0; i < lanes && n + 2 <= 16; ++i) {
    const double y = cy - r + (2.0 * r) * i / (lanes - 1);
    const bool fwd = (i % 2) == 0;
    xs[n] = fwd ? cx - r : cx + r;
    ys[n] = y;
    xs[n + 1] = fwd ? cx + r : cx - r;
    ys[n + 1] = y;
    n += 2;
  }
  for (int i = 0; i < n; ++i) zs[i] = 1.5;
  set_key(aut, "search_x_m", array_of(xs, static_cast<std::size_t>(n)));
  set_key(aut, "search_y_m", array_of(ys, static_cast<std::size_t>(n)));
  set_key(aut, "search_z_m", array_of(zs, static_cast<std::size_t>(n)));
}

bool apply_scenario_overrides(const std::string& name, std::string& text, const sim::Scenario& sc) {
  if (name == "camera.toml") {
    camera_overrides(text, sc);
  } else if (name == "autonomy.toml") {
    if (sc.mission.kind == sim::MissionKind::kIngress) {
      ingress_overrides(text, sc);
    } else {
      landing_overrides(text, sc);
    }
  } else if (name == "vision.toml") {
    set_key(text, "mode", sc.mission.kind == sim::MissionKind::kIngress ? "\"ingress\"" : "\"landing\"");
  } else {
    return false;
  }
  return true;
}

}  // namespace sil

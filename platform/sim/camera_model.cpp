#include "camera_model.hpp"

#include <cmath>

namespace sim {

Eigen::Matrix3d CameraModel::down_mount() {
  // Columns are the camera axes in body coordinates: x_c = -y_b, y_c = -x_b, z_c = -z_b.
  Eigen::Matrix3d R;
  R << 0, -1, 0,
      -1, 0, 0,
       0, 0, -1;
  return R;
}

Eigen::Matrix3d CameraModel::forward_mount() {
  // x_c = -y_b, y_c = -z_b, z_c = x_b.
  Eigen::Matrix3d R;
  R << 0, 0, 1,
      -1, 0, 0,
       0, -1, 0;
  return R;
}

CameraModel CameraModel::from_spec(const CameraSpec& s) {
  CameraModel m;
  m.width_ = s.width_px;
  m.height_ = s.height_px;
  m.fx_ = s.fx_px;
  m.fy_ = s.fy_px;
  m.cx_ = s.cx_px;
  m.cy_ = s.cy_px;
  m.k1_ = s.k1;
  m.k2_ = s.k2;
  switch (s.mount) {
    case MountKind::kDown: m.R_cb_ = down_mount(); break;
    case MountKind::kForward: m.R_cb_ = forward_mount(); break;
    case MountKind::kCustom:
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) m.R_cb_(i, j) = s.rotation_cb[static_cast<std::size_t>(3 * i + j)];
      }
      break;
  }
  m.t_cb_ = Eigen::Vector3d(s.lever_arm_m[0], s.lever_arm_m[1], s.lever_arm_m[2]);
  return m;
}

Eigen::Matrix3d CameraModel::K() const {
  Eigen::Matrix3d K;
  K << fx_, 0, cx_, 0, fy_, cy_, 0, 0, 1;
  return K;
}

void CameraModel::camera_pose(const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& p_wb, Eigen::Matrix3d& R_wc,
                              Eigen::Vector3d& C_w) const {
  R_wc = R_wb * R_cb_;
  C_w = p_wb + R_wb * t_cb_;
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& xn) const {
  const double r2 = xn.squaredNorm();
  return xn * (1.0 + k1_ * r2 + k2_ * r2 * r2);
}

bool CameraModel::project_cam(const Eigen::Vector3d& p_c, Eigen::Vector2d& px) const {
  if (p_c.z() <= 1e-9) return false;
  const Eigen::Vector2d xd = distort(Eigen::Vector2d(p_c.x() / p_c.z(), p_c.y() / p_c.z()));
  px = Eigen::Vector2d(fx_ * xd.x() + cx_, fy_ * xd.y() + cy_);
  return true;
}

bool CameraModel::project_world(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& C_w, const Eigen::Vector3d& p_w,
                                Eigen::Vector2d& px) const {
  return project_cam(R_wc.transpose() * (p_w - C_w), px);
}

Eigen::Vector2d CameraModel::pixel_to_normalized(double u, double v) const {
  const Eigen::Vector2d xd((u - cx_) / fx_, (v - cy_) / fy_);
  if (k1_ == 0.0 && k2_ == 0.0) return xd;
  // Fixed-point iteration x = x_d / (1 + k1 r^2 + k2 r^4); bounded count, converges for the
  // validated distortion range over the image.
  Eigen::Vector2d x = xd;
  for (int i = 0; i < 50; ++i) {
    const double r2 = x.squaredNorm();
    const double f = 1.0 + k1_ * r2 + k2_ * r2 * r2;
    if (std::fabs(f) < 1e-6) break;
    x = xd / f;
  }
  return x;
}

Eigen::Matrix3d rotation_from_euler_zyx(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace sim

#include "camera_geometry.hpp"

#include <cmath>

namespace vision {

Eigen::Matrix3d mount_rotation(const CameraModel& cam) {
  Eigen::Matrix3d R;
  R << cam.r_cb[0], cam.r_cb[1], cam.r_cb[2], cam.r_cb[3], cam.r_cb[4], cam.r_cb[5], cam.r_cb[6], cam.r_cb[7], cam.r_cb[8];
  return R;
}

Eigen::Vector3d mount_lever(const CameraModel& cam) { return Eigen::Vector3d(cam.t_cb_m[0], cam.t_cb_m[1], cam.t_cb_m[2]); }

Eigen::Vector3d camera_centre_w(const VehiclePose& v, const CameraModel& cam) {
  return v.p_w + v.q_wb.toRotationMatrix() * mount_lever(cam);
}

void relative_motion(const VehiclePose& v1, const VehiclePose& v2, const CameraModel& cam, Eigen::Matrix3d& R,
                     Eigen::Vector3d& T_m) {
  const Eigen::Matrix3d Rc = mount_rotation(cam);
  const Eigen::Matrix3d Rwc1 = v1.q_wb.toRotationMatrix() * Rc, Rwc2 = v2.q_wb.toRotationMatrix() * Rc;
  R = Rwc2.transpose() * Rwc1;
  T_m = Rwc2.transpose() * (camera_centre_w(v1, cam) - camera_centre_w(v2, cam));
}

double scale_from_pose(const VehiclePose& v1, const VehiclePose& v2, const CameraModel& cam) {
  // |t_V - R_V1 t_c + R_V2 t_c| (eq. 3): the camera centre moves with the lever arm.
  const Eigen::Vector3d tc = mount_lever(cam);
  return ((v2.p_w - v1.p_w) - v1.q_wb.toRotationMatrix() * tc + v2.q_wb.toRotationMatrix() * tc).norm();
}

CamPlane plane_in_cam2(const Eigen::Matrix3d& R, const Eigen::Vector3d& tau_unit, const Eigen::Vector3d& m, double s_m) {
  CamPlane p;
  const double mn = m.norm();
  if (mn < 1e-12) { p.d_m = 0; return p; }
  const Eigen::Vector3d N1 = m / mn;
  const double d1 = s_m / mn;
  p.n = R * N1;
  p.d_m = d1 + p.n.dot(s_m * tau_unit);
  return p;
}

bool ray_plane(const CamPlane& pl, double x, double y, Eigen::Vector3d& X_c) {
  const Eigen::Vector3d r(x, y, 1.0);
  const double den = pl.n.dot(r);
  if (den < 1e-6 || pl.d_m <= 0) return false;
  X_c = pl.d_m * r / den;
  return true;
}

Eigen::Vector3d cam_to_world(const VehiclePose& v2, const CameraModel& cam, const Eigen::Vector3d& X_c) {
  const Eigen::Matrix3d Rv = v2.q_wb.toRotationMatrix();
  return v2.p_w + Rv * mount_lever(cam) + Rv * mount_rotation(cam) * X_c;
}

Eigen::Matrix3d camera_matrix(const CameraModel& cam) {
  Eigen::Matrix3d K;
  K << cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1;
  return K;
}

Point2 undistort_normalise(const CameraModel& cam, double u, double v) {
  const double xd = (u - cam.cx) / cam.fx, yd = (v - cam.cy) / cam.fy;
  if (cam.k1 == 0.0 && cam.k2 == 0.0) return Point2{xd, yd};
  double x = xd, y = yd;
  for (int i = 0; i < 8; ++i) {
    const double r2 = x * x + y * y;
    const double f = 1.0 + cam.k1 * r2 + cam.k2 * r2 * r2;
    x = xd / f;
    y = yd / f;
  }
  return Point2{x, y};
}

Point2 project_normalised(const CameraModel& cam, double x, double y) {
  const double r2 = x * x + y * y;
  const double f = 1.0 + cam.k1 * r2 + cam.k2 * r2 * r2;
  return Point2{cam.fx * x * f + cam.cx, cam.fy * y * f + cam.cy};
}

Eigen::Vector3d world_to_cam(const VehiclePose& v, const CameraModel& cam, const Eigen::Vector3d& X_w) {
  const Eigen::Matrix3d Rwc = v.q_wb.toRotationMatrix() * mount_rotation(cam);
  return Rwc.transpose() * (X_w - camera_centre_w(v, cam));
}

}  // namespace vision

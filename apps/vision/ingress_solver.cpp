#include "ingress_solver.hpp"

#include <algorithm>

namespace vision {

bool IngressSolver::init(const VisionParams& p) {
  p_ = p;
  K_ = camera_matrix(p.camera);
  return opening_.init(p.camera.width, p.camera.height, p.ingress, p.detector.max_features);
}

double IngressSolver::plane_depth_m(const TrackedFrame& ref, const TrackedFrame& cur, const PlaneFitter& fit,
                                    const Eigen::Matrix3d& H, const std::uint8_t* mask, const Correspondences& c,
                                    double baseline_m) const {
  VisionResult scratch;
  PlaneMotion m;
  Eigen::Matrix3d Hn;
  if (!fit.choose_motion(ref, cur, H, mask, c, m, Hn, scratch)) return -1.0;
  // Mean depth of the plane's own features along the optical axis, not the plane's
  // perpendicular distance: the floor seen through the opening is close in that sense
  // (camera height) but its features are far behind the wall.
  const CamPlane pl = plane_in_cam2(m.R, m.t_over_d.normalized(), m.n * m.t_over_d.norm(), baseline_m);
  double sum_z = 0;
  int n = 0;
  for (int i = 0; i < c.n; ++i) {
    if (!mask[i]) continue;
    Eigen::Vector3d X_c;
    if (!ray_plane(pl, c.x2[i].x, c.x2[i].y, X_c) || !(X_c.z() > 0)) continue;
    sum_z += X_c.z();
    ++n;
  }
  return n > 0 ? sum_z / n : -1.0;
}

void IngressSolver::choose_wall_plane(const TrackedFrame& ref, const TrackedFrame& cur, PlaneFitter& fit,
                                      Correspondences& c, VisionResult& r) const {
  const int np = c.n;
  // The dominant plane need not be the wall: a richly textured room seen through a wide
  // opening can out-feature a plain wall. Everything seen through the opening is behind the
  // wall, so of the two strongest planes the nearer one is the wall.
  VisionResult second = r;
  if (!fit.fit_second_plane(c, second)) return;
  const double d1 = plane_depth_m(ref, cur, fit, c.h1, c.in1.data(), c, r.baseline_m);
  const double d2 = plane_depth_m(ref, cur, fit, c.h2, c.in2.data(), c, r.baseline_m);
  if (!(d2 > 0) || (d1 > 0 && d2 >= kNearerPlaneFrac * d1)) return;
  c.h1 = c.h2;
  int n1 = 0;
  for (int i = 0; i < np; ++i) {
    c.in1[i] = c.in2[i];
    c.in2[i] = 0;
    n1 += c.in1[i];
  }
  r.n_plane1_inliers = n1;
  r.plane1_inlier_ratio = np > 0 ? static_cast<double>(n1) / np : 0.0;
}

bool IngressSolver::opening_behind_wall(const TrackedFrame& ref, const TrackedFrame& cur, const CamPlane& wall_c,
                                        const Correspondences& c) const {
  Eigen::Matrix3d R;
  Eigen::Vector3d T;
  relative_motion(ref.pose, cur.pose, p_.camera, R, T);  // X2 = R X1 + T, metres
  return opening_behind_plane(c.x1.data(), c.x2.data(), c.in2.data(), c.n, R, T, wall_c, kDepthOrderFrac,
                              kMinBehindFrac);
}

bool IngressSolver::solve(const TrackedFrame& ref, const TrackedFrame& cur, const cv::Mat& gray, PlaneFitter& fit,
                          Correspondences& c, VisionResult& r) {
  const int np = c.n;
  choose_wall_plane(ref, cur, fit, c, r);
  OpeningBox box;
  // Wall motion current -> reference in pixels (c.h1 maps reference to current, normalised).
  opening_.set_wall_motion(&ref.gray, K_ * c.h1.inverse() * K_.inverse());
  opening_.set_roll(camera_roll_rad(cur.pose, p_.camera), p_.camera.cx, p_.camera.cy);
  if (!opening_.detect(gray, c.px2.data(), c.in1.data(), np, box)) { r.reason = Reject::kNoOpening; return false; }
  r.box = box;  // upright pixels (the camera's roll taken out), see OpeningDetector::set_roll
  // Opening features are the outliers inside the box: mark them as "plane 2" for diagnostics.
  int n_out = 0;
  for (int i = 0; i < np; ++i) {
    const bool inside = opening_.in_box(box, c.px2[i]);
    c.in2[i] = (!c.in1[i] && inside) ? 1 : 0;
    n_out += c.in2[i];
  }
  r.n_plane2_inliers = n_out;
  r.plane2_inlier_ratio = np > r.n_plane1_inliers ? static_cast<double>(n_out) / (np - r.n_plane1_inliers) : 0.0;
  PlaneMotion wall_m;
  Eigen::Matrix3d Hn1;
  if (!fit.choose_motion(ref, cur, c.h1, c.in1.data(), c, wall_m, Hn1, r)) return false;
  const CamPlane wall_c =
      plane_in_cam2(wall_m.R, wall_m.t_over_d.normalized(), wall_m.n * wall_m.t_over_d.norm(), r.baseline_m);
  if (!opening_behind_wall(ref, cur, wall_c, c)) {
    r.reason = Reject::kBadGeometry;
    return false;
  }
  auto to_world = [&](double u_up, double v_up, Eigen::Vector3d& out) {
    double u = u_up, v = v_up;
    opening_.to_image(u_up, v_up, u, v);
    const Point2 q = undistort_normalise(p_.camera, u, v);
    Eigen::Vector3d X_c;
    if (!ray_plane(wall_c, q.x, q.y, X_c)) return false;
    out = cam_to_world(cur.pose, p_.camera, X_c);
    return true;
  };
  const double cu = 0.5 * (box.left_px + box.right_px), cv_ = 0.5 * (box.top_px + box.bottom_px);
  double aim_u = cu, aim_v = cv_;
  opening_.to_image(cu, cv_, aim_u, aim_v);
  r.aim_px = Eigen::Vector3d(aim_u, aim_v, 1.0);
  c.aim_px = r.aim_px;
  if (!to_world(cu, cv_, r.waypoint_w) || !to_world(box.left_px, cv_, r.opening_left_w) ||
      !to_world(box.right_px, cv_, r.opening_right_w) || !to_world(cu, box.top_px, r.opening_top_w) ||
      !to_world(cu, box.bottom_px, r.opening_bottom_w)) {
    r.reason = Reject::kBadGeometry;
    return false;
  }
  // The plane's normal points from the camera toward the wall (n . X = d > 0 in camera 2);
  // the world normal is reported toward the camera, the side the vehicle approaches from.
  r.wall_normal_w = -(cur.pose.q_wb.toRotationMatrix() * mount_rotation(p_.camera) * wall_c.n).normalized();
  r.opening_width_m = (r.opening_right_w - r.opening_left_w).norm();
  r.opening_height_m = (r.opening_top_w - r.opening_bottom_w).norm();
  // An edge on the image border is where the view ends, not where the opening ends.
  r.width_valid = box.left_is_line && box.right_is_line;
  r.height_valid = box.top_is_line && box.bottom_is_line;
  r.platform_height_m = 0;
  r.quality = std::clamp(r.plane1_inlier_ratio, 0.0, 1.0) * std::min(1.0, n_out / (2.0 * p_.ingress.min_opening_outliers)) *
              (r.width_valid ? 1.0 : 0.5);
  return true;
}

}  // namespace vision

#include "landing_solver.hpp"

#include <algorithm>
#include <cmath>

#include "plane_alignment.hpp"

namespace vision {

bool LandingSolver::init(const VisionParams& p) {
  p_ = p;
  const auto n = static_cast<std::size_t>(p.detector.max_features);
  plat_xy_.assign(n, Eigen::Vector2d::Zero());
  plat_work_.assign(2 * n, 0.0);
  footprint_ref_.reset();
  return true;
}

bool LandingSolver::solve(const TrackedFrame& ref, const TrackedFrame& cur, bool align, const PlaneFitter& fit,
                          Correspondences& c, VisionResult& r) {
  CamPlane floor_c, plat_c;
  if (!planes_in_cam2(ref, cur, align, fit, c, r, floor_c, plat_c)) return false;
  const int n_plat = r.n_plane2_inliers;
  double ax = 0, ay = 0;
  const Aim aim = aim_ray(ref, cur, plat_c, c, r, ax, ay);
  if (aim == Aim::kNone) return false;
  Eigen::Vector3d X_c;
  if (!ray_plane(plat_c, ax, ay, X_c) || floor_c.d_m <= 0) { r.reason = Reject::kBadGeometry; return false; }
  r.platform_height_m = floor_c.d_m - floor_c.n.dot(X_c);
  const double normal_angle = std::acos(std::clamp(floor_c.n.dot(plat_c.n), -1.0, 1.0));
  // A platform is above the floor, in front of the camera, and roughly parallel to it.
  if (!(r.platform_height_m > 0.0) || r.platform_height_m > floor_c.d_m || X_c.z() > 50.0 ||
      normal_angle > p_.landing.max_normal_angle_rad) {
    r.reason = Reject::kBadGeometry;
    return false;
  }
  r.waypoint_w = cam_to_world(cur.pose, p_.camera, X_c);
  if (aim == Aim::kPartial) {
    // Part of the top is out of view: not a waypoint, but a sighting of where a top is (the
    // centroid of the part seen), which the search can fly toward.
    r.reason = Reject::kPlatformAtEdge;
    r.sighting = true;
    return false;
  }
  if (p_.landing.aim_box_centre) {
    r.has_platform_yaw = true;  // the footprint passed the completeness and view checks
    r.platform_yaw_rad = last_footprint_.yaw_rad;
    r.footprint_long_m = std::max(last_footprint_.length_m, last_footprint_.width_m);
    r.footprint_short_m = std::min(last_footprint_.length_m, last_footprint_.width_m);
  }
  const double support = std::min(1.0, static_cast<double>(n_plat) / (3.0 * p_.landing.min_platform_inliers));
  r.quality = std::clamp(r.plane1_inlier_ratio, 0.0, 1.0) * support * std::exp(-r.rot_err_rad / 0.05);
  return true;
}

bool LandingSolver::planes_in_cam2(const TrackedFrame& ref, const TrackedFrame& cur, bool align,
                                   const PlaneFitter& fit, Correspondences& c, VisionResult& r, CamPlane& floor_c,
                                   CamPlane& plat_c) {
  const int np = c.n;
  // Floor motion, consistent with the pose source.
  const Eigen::Matrix3d& H2 = c.h2;
  PlaneMotion floor_m;
  Eigen::Matrix3d Hn1, Hn2;
  if (!fit.choose_motion(ref, cur, c.h1, c.in1.data(), c, floor_m, Hn1, r)) return false;
  const double s_m = r.baseline_m;
  Eigen::Matrix3d R;
  Eigen::Vector3d tau_f, tau_p, m_f, m_p;
  if (align) {
    if (p_.landing.parallel_platform) {
      // Platform support re-selected under the floor's motion: one parameter (its depth),
      // so faces of the box and stray matches cannot pass as the top.
      double alpha = 1;
      int n2 = fit_parallel_plane(c.x1.data(), c.x2.data(), c.in1.data(), np, floor_m.R,
                                  floor_m.t_over_d.normalized(), floor_m.n * floor_m.t_over_d.norm(),
                                  p_.ransac.threshold_px / p_.camera.fx, alpha, c.in2.data());
      if (n2 < p_.landing.min_platform_inliers) n2 = swap_if_top_dominant(c, floor_m, alpha, r);
      r.n_plane2_inliers = n2;
      if (n2 < p_.landing.min_platform_inliers) { r.reason = Reject::kNoPlatform; return false; }
      Hn2 = floor_m.R + floor_m.t_over_d * (alpha * floor_m.n.transpose());
    } else if (!c.h2_valid || !normalise_homography(H2, c.x1.data(), c.x2.data(), c.in2.data(), np, Hn2)) {
      r.reason = c.h2_valid ? Reject::kDegenerateHomography : Reject::kNoPlatform;
      return false;
    }
    TwoPlaneMotion tm;
    if (!align_two_planes(c.x1.data(), c.x2.data(), c.in1.data(), c.in2.data(), np, floor_m, Hn2,
                          p_.landing.parallel_platform, tm)) {
      r.reason = Reject::kNoDecomposition;
      return false;
    }
    R = tm.R;
    tau_f = tau_p = tm.tau;
    m_f = tm.m1;
    m_p = tm.m2;
    r.align_rms_before = tm.rms_before;
    r.align_rms_after = tm.rms_after;
  } else {
    // Each plane decomposed on its own: two estimates of one motion that need not agree.
    PlaneMotion plat_m;
    if (!c.h2_valid) { r.reason = Reject::kNoPlatform; return false; }
    if (!fit.choose_motion(ref, cur, H2, c.in2.data(), c, plat_m, Hn2, r)) return false;
    R = floor_m.R;
    tau_f = floor_m.t_over_d.normalized();
    m_f = floor_m.n * floor_m.t_over_d.norm();
    tau_p = plat_m.t_over_d.normalized();
    m_p = plat_m.n * plat_m.t_over_d.norm();
  }
  floor_c = plane_in_cam2(R, tau_f, m_f, s_m);
  plat_c = plane_in_cam2(R, tau_p, m_p, s_m);
  return true;
}

LandingSolver::Aim LandingSolver::aim_ray(const TrackedFrame& ref, const TrackedFrame& cur, const CamPlane& plat_c,
                                          Correspondences& c, VisionResult& r, double& ax, double& ay) {
  const int np = c.n;
  // Aim point: centre of the platform's features in the current frame.
  double au = 0, av = 0;
  ax = 0;
  ay = 0;
  for (int i = 0; i < np; ++i) {
    if (!c.in2[i]) continue;
    ax += c.x2[i].x; ay += c.x2[i].y; au += c.px2[i].x; av += c.px2[i].y;
  }
  const int n_plat = r.n_plane2_inliers;
  ax /= n_plat; ay /= n_plat; au /= n_plat; av /= n_plat;
  if (p_.landing.aim_box_centre) {
    // Centre of the platform features' bounding box: unlike the centroid it does not follow
    // where the texture happens to have more features.
    double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
    // Both frames: a pair only carries the part of the top seen in the reference frame too,
    // so a top cut by the reference frame's border is as partial as one cut in this frame.
    for (int i = 0; i < np; ++i) {
      if (!c.in2[i]) continue;
      u0 = std::min(u0, std::min(c.px2[i].x, c.px1[i].x)); u1 = std::max(u1, std::max(c.px2[i].x, c.px1[i].x));
      v0 = std::min(v0, std::min(c.px2[i].y, c.px1[i].y)); v1 = std::max(v1, std::max(c.px2[i].y, c.px1[i].y));
    }
    // Features up to the border: part of the platform is out of view and the box centre
    // would not be the platform's centre.
    // Measured from where features can exist: nothing is detected inside the detector's
    // border, so a margin from the image edge alone (20 px inside a 24 px border) never fired
    // and a top cut by the frame passed with its centre pulled toward the camera.
    const double mg = p_.detector.border_px + p_.landing.min_edge_margin_px;
    if (u0 < mg || v0 < mg || u1 > p_.camera.width - 1 - mg || v1 > p_.camera.height - 1 - mg) {
      r.reason = Reject::kPlatformAtEdge;
      return Aim::kPartial;  // ax, ay: the centroid of the part in view
    }
    const double cx_n = ax, cy_n = ay;
    // Platform centre: the minimum-area rectangle of the features on the top plane.
    if (!aim_at_footprint(cur, plat_c, c, ax, ay)) {
      r.reason = Reject::kBadGeometry;
      return Aim::kNone;
    }
    if (!footprint_in_view(ref, cur)) {
      r.reason = Reject::kPlatformAtEdge;
      ax = cx_n;
      ay = cy_n;
      return Aim::kPartial;
    }
    // Features over only part of the top (the rest not tracked since the reference frame)
    // give a small footprint whose centre is off the platform's: counted as partly in view.
    // Every footprint teaches the reference (a short ring): stray floor matches during
    // takeoff (epipole at the nadir) make 0.2 m^2 "platforms" that must age out quickly.
    const double area_m2 = last_footprint_.length_m * last_footprint_.width_m;
    const bool complete = footprint_ref_.complete(area_m2);
    footprint_ref_.add(area_m2);
    if (!complete) {
      r.reason = Reject::kPlatformAtEdge;
      ax = cx_n;
      ay = cy_n;
      return Aim::kPartial;
    }
    const Point2 a = project_normalised(p_.camera, ax, ay);
    au = a.x;
    av = a.y;
  }
  r.aim_px = Eigen::Vector3d(au, av, 1.0);
  c.aim_px = r.aim_px;
  return Aim::kWhole;
}

int LandingSolver::swap_if_top_dominant(Correspondences& c, PlaneMotion& floor_m, double& alpha,
                                        VisionResult& r) const {
  const int np = c.n;
  // Nothing nearer than the dominant plane: it may be the top itself (a large, well-textured
  // top straight below fills the view with more features than the floor around it). Look
  // for a parallel plane farther away with the support a floor needs.
  double a_f = 1;
  const int nf = fit_parallel_plane(c.x1.data(), c.x2.data(), c.in1.data(), np, floor_m.R,
                                    floor_m.t_over_d.normalized(), floor_m.n * floor_m.t_over_d.norm(),
                                    p_.ransac.threshold_px / p_.camera.fx, kMinFloorAlpha, 1.0, a_f, c.in2.data());
  if (nf < p_.landing.min_floor_inliers || !(a_f > 0)) return 0;
  // Swap roles: the far plane is the floor (plane 1), the dominant one the platform (plane 2).
  int n_top = 0;
  for (int i = 0; i < np; ++i) {
    const std::uint8_t t = c.in1[i];
    c.in1[i] = c.in2[i];
    c.in2[i] = t;
    n_top += t;
  }
  floor_m.t_over_d *= a_f;  // H_floor = R + (T / d_top) a_f N^T
  alpha = 1.0 / a_f;        // the top relative to the floor
  r.n_plane1_inliers = nf;
  r.plane1_inlier_ratio = np > 0 ? static_cast<double>(nf) / np : 0.0;
  return n_top;
}

bool LandingSolver::aim_at_footprint(const TrackedFrame& cur, const CamPlane& plat_c, const Correspondences& c,
                                     double& ax, double& ay) {
  int m = 0;
  double z_sum = 0;
  for (int i = 0; i < c.n && m < static_cast<int>(plat_xy_.size()); ++i) {
    if (!c.in2[i]) continue;
    Eigen::Vector3d X_c;
    if (!ray_plane(plat_c, c.x2[i].x, c.x2[i].y, X_c)) continue;
    const Eigen::Vector3d X_w = cam_to_world(cur.pose, p_.camera, X_c);
    plat_xy_[static_cast<std::size_t>(m)] = X_w.head<2>();
    z_sum += X_w.z();
    ++m;
  }
  PlatformFootprint fp;
  if (m == 0 || !platform_footprint(plat_xy_.data(), m, plat_work_.data(), fp)) return false;
  // Back to a ray of camera 2: the waypoint itself then comes from the plane intersection
  // in solve(), like any aim point.
  const Eigen::Vector3d C_w(fp.centre_xy.x(), fp.centre_xy.y(), z_sum / m);
  const Eigen::Vector3d C_c = world_to_cam(cur.pose, p_.camera, C_w);
  if (!(C_c.z() > 1e-6)) return false;
  ax = C_c.x() / C_c.z();
  ay = C_c.y() / C_c.z();
  last_footprint_ = fp;
  last_footprint_z_m_ = C_w.z();
  return true;
}

bool LandingSolver::footprint_in_view(const TrackedFrame& ref, const TrackedFrame& cur) const {
  Eigen::Vector2d corners[4];
  footprint_corners(last_footprint_, corners);
  const double mg = p_.detector.border_px + p_.landing.min_edge_margin_px;
  const TrackedFrame* frames[2] = {&ref, &cur};
  for (const TrackedFrame* s : frames) {
    for (const Eigen::Vector2d& q_w : corners) {
      const Eigen::Vector3d X_c =
          world_to_cam(s->pose, p_.camera, Eigen::Vector3d(q_w.x(), q_w.y(), last_footprint_z_m_));
      if (!(X_c.z() > 1e-6)) return false;
      const Point2 q = project_normalised(p_.camera, X_c.x() / X_c.z(), X_c.y() / X_c.z());
      if (q.x < mg || q.y < mg || q.x > p_.camera.width - 1 - mg || q.y > p_.camera.height - 1 - mg) return false;
    }
  }
  return true;
}

}  // namespace vision

#include "plane_fit.hpp"

#include "refine.hpp"

namespace vision {

void Correspondences::allocate(int max_pairs) {
  const auto m = static_cast<std::size_t>(max_pairs);
  x1.assign(m, Point2{}); x2.assign(m, Point2{}); px1.assign(m, Point2{}); px2.assign(m, Point2{});
  in1.assign(m, 0); in2.assign(m, 0);
  n = 0;
  n_drawn = 0;
}

int Correspondences::build(const TrackedFrame& ref, const TrackedFrame& cur, const Match* matches, int nm,
                           const CameraModel& cam) {
  int np = 0;
  for (int k = 0; k < nm; ++k) {
    const Feature& fa = ref.feats[matches[k].a];
    const Feature& fb = cur.feats[matches[k].b];
    x1[np] = undistort_normalise(cam, fa.x, fa.y);
    x2[np] = undistort_normalise(cam, fb.x, fb.y);
    px1[np] = Point2{fa.x, fa.y};
    px2[np] = Point2{fb.x, fb.y};
    ++np;
  }
  n = np;
  return np;
}

bool PlaneFitter::init(const VisionParams& p) {
  p_ = p;
  const int nf = p.detector.max_features;
  if (!ransac_.init(nf, p.ransac)) return false;
  K_ = camera_matrix(p.camera);
  const auto n = static_cast<std::size_t>(nf);
  sub1_.assign(n, Point2{}); sub2_.assign(n, Point2{});
  sub_idx_.assign(n, 0);
  sub_in_.assign(n, 0);
  return true;
}

bool PlaneFitter::fit_first_plane(Correspondences& c, VisionResult& r) {
  const int np = c.n;
  const double thr = p_.ransac.threshold_px / p_.camera.fx;
  int n1 = 0;
  const HomographyStatus st = ransac_.estimate(c.x1.data(), c.x2.data(), np, thr, c.h1, c.in1.data(), n1);
  r.n_plane1_inliers = n1;
  r.plane1_inlier_ratio = static_cast<double>(n1) / np;
  if (st == HomographyStatus::kDegenerate) { r.reason = Reject::kDegenerateHomography; return false; }
  if (st != HomographyStatus::kOk || n1 < p_.landing.min_floor_inliers ||
      r.plane1_inlier_ratio < p_.landing.min_floor_inlier_ratio) {
    r.reason = Reject::kNoDominantPlane;
    return false;
  }
  for (int i = 0; i < np; ++i) c.in2[i] = 0;
  return true;
}

bool PlaneFitter::fit_second_plane(Correspondences& c, VisionResult& r) {
  // Second plane among the off-floor features.
  int ns = 0;
  for (int i = 0; i < c.n; ++i) {
    if (c.in1[i]) continue;
    sub1_[ns] = c.x1[i];
    sub2_[ns] = c.x2[i];
    sub_idx_[ns] = i;
    ++ns;
  }
  if (ns < p_.landing.min_platform_inliers) { r.reason = Reject::kNoPlatform; return false; }
  Eigen::Matrix3d H2;
  int n2 = 0;
  const HomographyStatus st =
      ransac_.estimate(sub1_.data(), sub2_.data(), ns, p_.ransac.threshold_px / p_.camera.fx, H2, sub_in_.data(), n2);
  if (st != HomographyStatus::kOk || n2 < p_.landing.min_platform_inliers) { r.reason = Reject::kNoPlatform; return false; }
  for (int k = 0; k < ns; ++k) c.in2[sub_idx_[k]] = sub_in_[k];
  r.n_plane2_inliers = n2;
  r.plane2_inlier_ratio = static_cast<double>(n2) / ns;
  c.h2 = H2;
  return true;
}

void PlaneFitter::refine_plane(const cv::Mat& ref_gray, const cv::Mat& cur_gray, const Eigen::Matrix3d& Hn,
                               const std::uint8_t* mask, Correspondences& c) const {
  const Eigen::Matrix3d H_px = K_ * Hn * K_.inverse();
  for (int i = 0; i < c.n; ++i) {
    if (!mask[i]) continue;
    Point2 q = c.px2[i];
    if (!refine_correspondence(ref_gray, cur_gray, H_px, c.px1[i], q)) continue;
    c.px2[i] = q;
    c.x2[i] = undistort_normalise(p_.camera, q.x, q.y);
  }
}

bool PlaneFitter::choose_motion(const TrackedFrame& ref, const TrackedFrame& cur, const Eigen::Matrix3d& H,
                                const std::uint8_t* mask, const Correspondences& c, PlaneMotion& out,
                                Eigen::Matrix3d& Hn, VisionResult& r) const {
  if (!normalise_homography(H, c.x1.data(), c.x2.data(), mask, c.n, Hn)) {
    r.reason = Reject::kDegenerateHomography;
    return false;
  }
  PlaneMotion sols[4];
  const int ns = decompose_homography(Hn, c.x1.data(), mask, c.n, sols);
  if (ns == 0) {
    r.reason = Reject::kNoDecomposition;
    return false;
  }
  Eigen::Matrix3d Rp;
  Eigen::Vector3d Tp;
  relative_motion(ref.pose, cur.pose, p_.camera, Rp, Tp);
  double rot_err = 0;
  const int k = choose_solution(sols, ns, Rp, Tp, p_.landing.max_rotation_disagreement_rad, &rot_err);
  r.rot_err_rad = rot_err;
  if (k < 0) {
    r.reason = Reject::kInconsistentMotion;
    return false;
  }
  out = sols[k];
  return true;
}

}  // namespace vision

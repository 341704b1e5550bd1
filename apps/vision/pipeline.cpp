#include "pipeline.hpp"

#include "refine.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vision {

const char* to_string(Reject r) {
  switch (r) {
    case Reject::kNone: return "none";
    case Reject::kBadImage: return "bad_image";
    case Reject::kNoPose: return "no_pose";
    case Reject::kTooFewFeatures: return "too_few_features";
    case Reject::kNoReference: return "no_reference";
    case Reject::kSmallBaseline: return "small_baseline";
    case Reject::kTooFewMatches: return "too_few_matches";
    case Reject::kNoDominantPlane: return "no_dominant_plane";
    case Reject::kDegenerateHomography: return "degenerate_homography";
    case Reject::kNoPlatform: return "no_platform";
    case Reject::kNoDecomposition: return "no_decomposition";
    case Reject::kInconsistentMotion: return "inconsistent_motion";
    case Reject::kBadGeometry: return "bad_geometry";
    case Reject::kNoOpening: return "no_opening";
    case Reject::kPlatformAtEdge: return "platform_at_edge";
    case Reject::kCount: break;
  }
  return "unknown";
}

namespace {

void alloc_slot(std::vector<Feature>& f, std::vector<std::int32_t>& p, std::vector<std::int32_t>& t, int n) {
  f.assign(static_cast<std::size_t>(n), Feature{});
  p.assign(static_cast<std::size_t>(n), -1);
  t.assign(static_cast<std::size_t>(n), 0);
}

VisionResult reject(VisionResult r, Reject why) {
  r.valid = false;
  r.reason = why;
  return r;
}

}  // namespace

bool VisionPipeline::init(const VisionParams& p, Mode mode) {
  p_ = p;
  mode_ = mode;
  const int nf = p.detector.max_features;
  if (nf < 16 || p.tracker.history < 1 || p.tracker.history > 120) return false;
  if (!extractor_.init(p) || !matcher_.init(nf, p.matcher) || !ransac_.init(nf, p.ransac)) return false;
  if (!opening_.init(p.camera.width, p.camera.height, p.ingress, nf)) return false;
  slots_.resize(static_cast<std::size_t>(p.tracker.history + 1));
  for (Slot& s : slots_) alloc_slot(s.feats, s.prev, s.track, nf);
  alloc_slot(pair_a_.feats, pair_a_.prev, pair_a_.track, nf);
  alloc_slot(pair_b_.feats, pair_b_.prev, pair_b_.track, nf);
  for (Slot& s : slots_) s.gray.create(p.camera.height, p.camera.width, CV_8U);
  pair_a_.gray.create(p.camera.height, p.camera.width, CV_8U);
  pair_b_.gray.create(p.camera.height, p.camera.width, CV_8U);
  const auto n = static_cast<std::size_t>(nf);
  matches_.assign(n, Match{});
  pred_.assign(n, Feature{});
  x1_.assign(n, Point2{}); x2_.assign(n, Point2{}); px1_.assign(n, Point2{}); px2_.assign(n, Point2{});
  K_ << p.camera.fx, 0, p.camera.cx, 0, p.camera.fy, p.camera.cy, 0, 0, 1;
  sub1_.assign(n, Point2{}); sub2_.assign(n, Point2{});
  sub_idx_.assign(n, 0);
  in1_.assign(n, 0); in2_.assign(n, 0); sub_in_.assign(n, 0);
  plat_xy_.assign(n, Eigen::Vector2d::Zero());
  plat_work_.assign(2 * n, 0.0);
  reset();
  return true;
}

void VisionPipeline::reset() {
  head_ = -1;
  frames_ = 0;
  for (Slot& s : slots_) s.used = false;
  footprint_ref_.reset();
}

bool VisionPipeline::extract(const FrameIn& in, Slot& s) {
  s.n = 0;
  s.time_us = in.time_us;
  s.pose = in.pose;
  s.pose_valid = in.pose_valid;
  s.used = true;
  if (in.gray == nullptr || in.gray->empty() || in.gray->type() != CV_8UC1 || in.gray->cols != p_.camera.width ||
      in.gray->rows != p_.camera.height)
    return false;
  in.gray->copyTo(s.gray);  // same size and type: reuses the slot's buffer
  s.n = extractor_.extract(*in.gray, s.feats.data(), static_cast<int>(s.feats.size()));
  return true;
}

int VisionPipeline::build_pairs_from_matches(const Slot& a, const Slot& b, int nm) {
  int np = 0;
  for (int k = 0; k < nm; ++k) {
    const Feature& fa = a.feats[matches_[k].a];
    const Feature& fb = b.feats[matches_[k].b];
    x1_[np] = undistort_normalise(p_.camera, fa.x, fa.y);
    x2_[np] = undistort_normalise(p_.camera, fb.x, fb.y);
    px1_[np] = Point2{fa.x, fa.y};
    px2_[np] = Point2{fb.x, fb.y};
    ++np;
  }
  return np;
}

VisionResult VisionPipeline::process_pair(const FrameIn& ref, const FrameIn& cur, bool align) {
  VisionResult r;
  r.mode = mode_;
  r.frame_time_us = cur.time_us;
  r.ref_time_us = ref.time_us;
  if (!extract(ref, pair_a_) || !extract(cur, pair_b_)) return reject(r, Reject::kBadImage);
  const int nm = matcher_.match(pair_a_.feats.data(), pair_a_.n, pair_b_.feats.data(), pair_b_.n, 0.f,
                                matches_.data(), static_cast<int>(matches_.size()));
  const int np = build_pairs_from_matches(pair_a_, pair_b_, nm);
  VisionResult out = solve(pair_a_, pair_b_, *cur.gray, np, align);
  return out;
}

void VisionPipeline::process_pair_both(const FrameIn& ref, const FrameIn& cur, VisionResult& aligned,
                                       VisionResult& single) {
  aligned = process_pair(ref, cur, true);
  // Re-solve the same matches without alignment (extraction and matching are deterministic).
  const int nm = matcher_.match(pair_a_.feats.data(), pair_a_.n, pair_b_.feats.data(), pair_b_.n, 0.f,
                                matches_.data(), static_cast<int>(matches_.size()));
  const int np = build_pairs_from_matches(pair_a_, pair_b_, nm);
  single = (aligned.reason == Reject::kBadImage) ? aligned : solve(pair_a_, pair_b_, *cur.gray, np, false);
}

VisionResult VisionPipeline::process_frame(const FrameIn& in) {
  VisionResult r;
  r.mode = mode_;
  r.frame_time_us = in.time_us;
  const int ns = static_cast<int>(slots_.size());
  const int cur_i = (head_ + 1) % ns;
  Slot& cur = slots_[static_cast<std::size_t>(cur_i)];
  if (!extract(in, cur)) {
    cur.used = false;
    return reject(r, Reject::kBadImage);
  }
  // Track against the previous frame inside a search radius.
  const bool has_prev = head_ >= 0 && slots_[static_cast<std::size_t>(head_)].used;
  for (int j = 0; j < cur.n; ++j) { cur.prev[j] = -1; cur.track[j] = 0; }
  if (has_prev) {
    const Slot& prev = slots_[static_cast<std::size_t>(head_)];
    const int nm = matcher_.match(predict_tracks(prev, in.pose, in.pose_valid), prev.n, cur.feats.data(), cur.n,
                                  p_.matcher.track_radius_px,
                                  matches_.data(), static_cast<int>(matches_.size()));
    for (int k = 0; k < nm; ++k) {
      cur.prev[matches_[k].b] = matches_[k].a;
      cur.track[matches_[k].b] = prev.track[matches_[k].a] + 1;
    }
  }
  head_ = cur_i;
  frames_ = std::min(frames_ + 1, ns);
  r.n_features = cur.n;
  if (cur.n < p_.landing.min_matches) return reject(r, Reject::kTooFewFeatures);
  if (!in.pose_valid) return reject(r, Reject::kNoPose);
  // Oldest past frame with enough continuous tracks and enough baseline (landing: within
  // tracker.max_baseline_m, so a small top that entered the view since still has tracks).
  int back = -1;
  for (int k = frames_ - 1; k >= 1; --k) {
    const Slot& ref = slots_[static_cast<std::size_t>((cur_i - k + ns) % ns)];
    if (!ref.used || !ref.pose_valid) continue;
    int tracked = 0;
    for (int j = 0; j < cur.n; ++j) tracked += cur.track[j] >= k ? 1 : 0;
    if (tracked < p_.tracker.min_tracked) continue;
    if (!baseline_usable(ref.pose, in.pose)) continue;
    back = k;
    break;
  }
  if (back < 0) return reject(r, Reject::kNoReference);
  VisionResult out = solve_back(cur_i, back, in);
  if (mode_ == Mode::kIngress && out.reason == Reject::kNoOpening && p_.ingress.retry_baseline_m > 0) {
    // One retry, bounded: a nearer reference keeps more of the room behind the opening tracked.
    // Its result replaces the first only when it finds the opening (the diagnostic image then
    // shows the retry's features either way).
    const int nearer = retry_reference(cur_i, back, in.pose);
    if (nearer > 0) {
      const VisionResult again = solve_back(cur_i, nearer, in);
      if (again.valid) return again;
    }
  }
  return out;
}

int VisionPipeline::retry_reference(int cur_i, int back, const VehiclePose& cur) const {
  const int ns = static_cast<int>(slots_.size());
  for (int k = back - 1; k >= 1; --k) {  // bounded: the history, oldest first
    const Slot& ref = slots_[static_cast<std::size_t>((cur_i - k + ns) % ns)];
    if (!ref.used || !ref.pose_valid) continue;
    if (scale_from_pose(ref.pose, cur, p_.camera) > p_.ingress.retry_baseline_m) continue;
    // Tracks reaching `back` frames reach k < back too: min_tracked holds.
    if (baseline_usable(ref.pose, cur)) return k;
  }
  return -1;
}

VisionResult VisionPipeline::solve_back(int cur_i, int back, const FrameIn& in) {
  const int ns = static_cast<int>(slots_.size());
  const Slot& cur = slots_[static_cast<std::size_t>(cur_i)];
  const Slot& ref = slots_[static_cast<std::size_t>((cur_i - back + ns) % ns)];
  // Correspondences: follow each continuous track back 'back' frames.
  int nm = 0;
  for (int j = 0; j < cur.n && nm < static_cast<int>(matches_.size()); ++j) {
    if (cur.track[j] < back) continue;
    int idx = j;
    for (int k = 0; k < back && idx >= 0; ++k) {
      idx = slots_[static_cast<std::size_t>((cur_i - k + ns) % ns)].prev[idx];
    }
    if (idx < 0) continue;
    matches_[nm++] = Match{idx, j, 0};
  }
  const int np = build_pairs_from_matches(ref, cur, nm);
  VisionResult out = solve(ref, cur, *in.gray, np, p_.landing.align_homographies);
  out.ref_time_us = ref.time_us;
  return out;
}

// Where the previous frame's features should be in this one, from the pose source's motion
// between the two exposures: the floor-plane homography for the down camera (the floor is at
// z = 0 in the world, so its distance is known), the rotation alone for the forward camera
// (the wall's distance is what vision measures). The tracking radius then only has to cover
// the prediction error (platform parallax, pose noise), not the vehicle's tilt and travel,
// which between two frames at 10 Hz move the image further than the radius.
const Feature* VisionPipeline::predict_tracks(const Slot& prev, const VehiclePose& cur, bool cur_valid) {
  if (!p_.matcher.predict_motion || !prev.pose_valid || !cur_valid) return prev.feats.data();
  Eigen::Matrix3d R;
  Eigen::Vector3d T;
  relative_motion(prev.pose, cur, p_.camera, R, T);  // X2 = R X1 + T
  Eigen::Matrix3d H = R;
  if (mode_ == Mode::kLanding) {
    const Eigen::Matrix3d Rwc1 = prev.pose.q_wb.toRotationMatrix() * mount_rotation(p_.camera);
    const double h_m = camera_centre_w(prev.pose, p_.camera).z();
    if (h_m > 0.05) {
      const Eigen::Vector3d n1 = -(Rwc1.transpose() * Eigen::Vector3d::UnitZ()) / h_m;  // n1 . X1 = 1 on the floor
      H = R + T * n1.transpose();
    }
  }
  for (int i = 0; i < prev.n; ++i) {
    Feature& f = pred_[static_cast<std::size_t>(i)];
    f = prev.feats[static_cast<std::size_t>(i)];
    const Point2 a = undistort_normalise(p_.camera, f.x, f.y);
    const Eigen::Vector3d b = H * Eigen::Vector3d(a.x, a.y, 1.0);
    if (!(b.z() > 1e-6)) continue;  // not in front of the camera: keep the old position
    const Point2 q = project_normalised(p_.camera, b.x() / b.z(), b.y() / b.z());
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || std::fabs(q.x) > 1e5 || std::fabs(q.y) > 1e5) continue;
    f.x = static_cast<float>(q.x);
    f.y = static_cast<float>(q.y);
  }
  return pred_.data();
}

bool VisionPipeline::baseline_usable(const VehiclePose& ref, const VehiclePose& cur) const {
  if (mode_ != Mode::kIngress) {
    const double b_m = scale_from_pose(ref, cur, p_.camera);
    const double cap_m = p_.tracker.max_baseline_m;
    return b_m >= p_.tracker.min_baseline_m && (cap_m <= 0 || b_m <= cap_m);
  }
  // Forward camera (ingress): split the camera-centre motion along and across the current
  // optical axis. Only the part across it separates the wall from the room behind the opening.
  const Eigen::Vector3d dc = camera_centre_w(cur, p_.camera) - camera_centre_w(ref, p_.camera);
  const Eigen::Vector3d axis = cur.q_wb.toRotationMatrix() * mount_rotation(p_.camera) * Eigen::Vector3d::UnitZ();
  const double along = std::fabs(dc.dot(axis));
  const double across = (dc - dc.dot(axis) * axis).norm();
  return across >= p_.tracker.min_baseline_m && along <= p_.ingress.max_axial_baseline_ratio * across;
}

bool VisionPipeline::choose_motion(const Slot& ref, const Slot& cur, const Eigen::Matrix3d& H, const std::uint8_t* mask,
                                   int np, PlaneMotion& out, Eigen::Matrix3d& Hn, VisionResult& r) {
  if (!normalise_homography(H, x1_.data(), x2_.data(), mask, np, Hn)) {
    r.reason = Reject::kDegenerateHomography;
    return false;
  }
  PlaneMotion sols[4];
  const int ns = decompose_homography(Hn, x1_.data(), mask, np, sols);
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

VisionResult VisionPipeline::solve(const Slot& ref, const Slot& cur, const cv::Mat& cur_gray, int np, bool align) {
  VisionResult r;
  r.mode = mode_;
  r.frame_time_us = cur.time_us;
  r.ref_time_us = ref.time_us;
  r.n_features = cur.n;
  r.n_matches = np;
  last_np_ = 0;
  if (ref.n < p_.landing.min_matches || cur.n < p_.landing.min_matches) return reject(r, Reject::kTooFewFeatures);
  if (!ref.pose_valid || !cur.pose_valid) return reject(r, Reject::kNoPose);
  r.baseline_m = scale_from_pose(ref.pose, cur.pose, p_.camera);
  if (r.baseline_m < p_.tracker.min_baseline_m) return reject(r, Reject::kSmallBaseline);
  if (np < p_.landing.min_matches) return reject(r, Reject::kTooFewMatches);
  // With the parallel-platform model the platform is searched for under the floor's motion
  // later, so a failed general second-plane fit is not final there.
  const bool second_optional = align && p_.landing.parallel_platform;
  if (!fit_first_plane(np, r)) return r;
  bool have_h2 = mode_ == Mode::kLanding && fit_second_plane(np, r);
  if (mode_ == Mode::kLanding && !have_h2 && !second_optional) return r;
  if (p_.refine_correspondences) {
    // Re-align each plane's correspondences under its homography, then re-fit on them.
    refine_plane(ref.gray, cur.gray, h1_, in1_.data(), np);
    if (have_h2) refine_plane(ref.gray, cur.gray, h2_, in2_.data(), np);
    if (!fit_first_plane(np, r)) return r;
    have_h2 = mode_ == Mode::kLanding && fit_second_plane(np, r);
    if (mode_ == Mode::kLanding && !have_h2 && !second_optional) return r;
  }
  h2_valid_ = have_h2;
  last_np_ = np;
  const bool ok = mode_ == Mode::kLanding ? solve_landing(ref, cur, np, align, r) : solve_ingress(ref, cur, cur_gray, np, r);
  r.valid = ok;
  if (ok) r.reason = Reject::kNone;
  return r;
}

bool VisionPipeline::fit_second_plane(int np, VisionResult& r) {
  // Second plane among the off-floor features.
  int ns = 0;
  for (int i = 0; i < np; ++i) {
    if (in1_[i]) continue;
    sub1_[ns] = x1_[i];
    sub2_[ns] = x2_[i];
    sub_idx_[ns] = i;
    ++ns;
  }
  if (ns < p_.landing.min_platform_inliers) { r.reason = Reject::kNoPlatform; return false; }
  Eigen::Matrix3d H2;
  int n2 = 0;
  const HomographyStatus st =
      ransac_.estimate(sub1_.data(), sub2_.data(), ns, p_.ransac.threshold_px / p_.camera.fx, H2, sub_in_.data(), n2);
  if (st != HomographyStatus::kOk || n2 < p_.landing.min_platform_inliers) { r.reason = Reject::kNoPlatform; return false; }
  for (int k = 0; k < ns; ++k) in2_[sub_idx_[k]] = sub_in_[k];
  r.n_plane2_inliers = n2;
  r.plane2_inlier_ratio = static_cast<double>(n2) / ns;

  h2_ = H2;
  return true;
}

bool VisionPipeline::fit_first_plane(int np, VisionResult& r) {
  const double thr = p_.ransac.threshold_px / p_.camera.fx;
  int n1 = 0;
  const HomographyStatus st = ransac_.estimate(x1_.data(), x2_.data(), np, thr, h1_, in1_.data(), n1);
  r.n_plane1_inliers = n1;
  r.plane1_inlier_ratio = static_cast<double>(n1) / np;
  if (st == HomographyStatus::kDegenerate) { r.reason = Reject::kDegenerateHomography; return false; }
  if (st != HomographyStatus::kOk || n1 < p_.landing.min_floor_inliers ||
      r.plane1_inlier_ratio < p_.landing.min_floor_inlier_ratio) {
    r.reason = Reject::kNoDominantPlane;
    return false;
  }
  for (int i = 0; i < np; ++i) in2_[i] = 0;
  return true;
}

void VisionPipeline::refine_plane(const cv::Mat& img1, const cv::Mat& img2, const Eigen::Matrix3d& Hn,
                                  const std::uint8_t* mask, int np) {
  const Eigen::Matrix3d H_px = K_ * Hn * K_.inverse();
  for (int i = 0; i < np; ++i) {
    if (!mask[i]) continue;
    Point2 q = px2_[i];
    if (!refine_correspondence(img1, img2, H_px, px1_[i], q)) continue;
    px2_[i] = q;
    x2_[i] = undistort_normalise(p_.camera, q.x, q.y);
  }
}

bool VisionPipeline::solve_landing(const Slot& ref, const Slot& cur, int np, bool align, VisionResult& r) {
  // Floor motion, consistent with the pose source.
  const Eigen::Matrix3d& H2 = h2_;
  PlaneMotion floor_m;
  Eigen::Matrix3d Hn1, Hn2;
  if (!choose_motion(ref, cur, h1_, in1_.data(), np, floor_m, Hn1, r)) return false;
  const double s_m = r.baseline_m;
  Eigen::Matrix3d R;
  Eigen::Vector3d tau_f, tau_p, m_f, m_p;
  if (align) {
    if (p_.landing.parallel_platform) {
      // Platform support re-selected under the floor's motion: one parameter (its depth),
      // so faces of the box and stray matches cannot pass as the top.
      double alpha = 1;
      int n2 = fit_parallel_plane(x1_.data(), x2_.data(), in1_.data(), np, floor_m.R,
                                  floor_m.t_over_d.normalized(), floor_m.n * floor_m.t_over_d.norm(),
                                  p_.ransac.threshold_px / p_.camera.fx, alpha, in2_.data());
      if (n2 < p_.landing.min_platform_inliers) n2 = swap_if_top_dominant(np, floor_m, alpha, r);
      r.n_plane2_inliers = n2;
      if (n2 < p_.landing.min_platform_inliers) { r.reason = Reject::kNoPlatform; return false; }
      Hn2 = floor_m.R + floor_m.t_over_d * (alpha * floor_m.n.transpose());
    } else if (!h2_valid_ || !normalise_homography(H2, x1_.data(), x2_.data(), in2_.data(), np, Hn2)) {
      r.reason = h2_valid_ ? Reject::kDegenerateHomography : Reject::kNoPlatform;
      return false;
    }
    TwoPlaneMotion tm;
    if (!align_two_planes(x1_.data(), x2_.data(), in1_.data(), in2_.data(), np, floor_m, Hn2, p_.landing.parallel_platform, tm)) {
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
    if (!h2_valid_) { r.reason = Reject::kNoPlatform; return false; }
    if (!choose_motion(ref, cur, H2, in2_.data(), np, plat_m, Hn2, r)) return false;
    R = floor_m.R;
    tau_f = floor_m.t_over_d.normalized();
    m_f = floor_m.n * floor_m.t_over_d.norm();
    tau_p = plat_m.t_over_d.normalized();
    m_p = plat_m.n * plat_m.t_over_d.norm();
  }
  const CamPlane floor_c = plane_in_cam2(R, tau_f, m_f, s_m);
  const CamPlane plat_c = plane_in_cam2(R, tau_p, m_p, s_m);
  // Aim point: centre of the platform's features in the current frame.
  double ax = 0, ay = 0, au = 0, av = 0;
  for (int i = 0; i < np; ++i) {
    if (!in2_[i]) continue;
    ax += x2_[i].x; ay += x2_[i].y; au += px2_[i].x; av += px2_[i].y;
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
      if (!in2_[i]) continue;
      u0 = std::min(u0, std::min(px2_[i].x, px1_[i].x)); u1 = std::max(u1, std::max(px2_[i].x, px1_[i].x));
      v0 = std::min(v0, std::min(px2_[i].y, px1_[i].y)); v1 = std::max(v1, std::max(px2_[i].y, px1_[i].y));
    }
    // Features up to the border: part of the platform is out of view and the box centre
    // would not be the platform's centre.
    // Measured from where features can exist: nothing is detected inside the detector's
    // border, so a margin from the image edge alone (20 px inside a 24 px border) never fired
    // and a top cut by the frame passed with its centre pulled toward the camera.
    const double mg = p_.detector.border_px + p_.landing.min_edge_margin_px;
    if (u0 < mg || v0 < mg || u1 > p_.camera.width - 1 - mg || v1 > p_.camera.height - 1 - mg) {
      r.reason = Reject::kPlatformAtEdge;
      return false;
    }
    // Platform centre: the minimum-area rectangle of the features on the top plane.
    if (!aim_at_footprint(cur, plat_c, np, ax, ay)) {
      r.reason = Reject::kBadGeometry;
      return false;
    }
    if (!footprint_in_view(ref, cur)) {
      r.reason = Reject::kPlatformAtEdge;
      return false;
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
      return false;
    }
    const Point2 a = project_normalised(p_.camera, ax, ay);
    au = a.x;
    av = a.y;
  }
  r.aim_px = Eigen::Vector3d(au, av, 1.0);
  last_aim_px_ = r.aim_px;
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
  if (p_.landing.aim_box_centre) {
    r.has_platform_yaw = true;  // the footprint passed the completeness and view checks
    r.platform_yaw_rad = last_footprint_.yaw_rad;
  }
  const double support = std::min(1.0, static_cast<double>(n_plat) / (3.0 * p_.landing.min_platform_inliers));
  r.quality = std::clamp(r.plane1_inlier_ratio, 0.0, 1.0) * support * std::exp(-r.rot_err_rad / 0.05);
  return true;
}

int VisionPipeline::swap_if_top_dominant(int np, PlaneMotion& floor_m, double& alpha, VisionResult& r) {
  // Nothing nearer than the dominant plane: it may be the top itself (a large, well-textured
  // top straight below fills the view with more features than the floor around it). Look
  // for a parallel plane farther away with the support a floor needs.
  double a_f = 1;
  const int nf = fit_parallel_plane(x1_.data(), x2_.data(), in1_.data(), np, floor_m.R, floor_m.t_over_d.normalized(),
                                    floor_m.n * floor_m.t_over_d.norm(), p_.ransac.threshold_px / p_.camera.fx,
                                    kMinFloorAlpha, 1.0, a_f, in2_.data());
  if (nf < p_.landing.min_floor_inliers || !(a_f > 0)) return 0;
  // Swap roles: the far plane is the floor (plane 1), the dominant one the platform (plane 2).
  int n_top = 0;
  for (int i = 0; i < np; ++i) {
    const std::uint8_t t = in1_[i];
    in1_[i] = in2_[i];
    in2_[i] = t;
    n_top += t;
  }
  floor_m.t_over_d *= a_f;  // H_floor = R + (T / d_top) a_f N^T
  alpha = 1.0 / a_f;        // the top relative to the floor
  r.n_plane1_inliers = nf;
  r.plane1_inlier_ratio = np > 0 ? static_cast<double>(nf) / np : 0.0;
  return n_top;
}

bool VisionPipeline::aim_at_footprint(const Slot& cur, const CamPlane& plat_c, int np, double& ax, double& ay) {
  int m = 0;
  double z_sum = 0;
  for (int i = 0; i < np && m < static_cast<int>(plat_xy_.size()); ++i) {
    if (!in2_[i]) continue;
    Eigen::Vector3d X_c;
    if (!ray_plane(plat_c, x2_[i].x, x2_[i].y, X_c)) continue;
    const Eigen::Vector3d X_w = cam_to_world(cur.pose, p_.camera, X_c);
    plat_xy_[static_cast<std::size_t>(m)] = X_w.head<2>();
    z_sum += X_w.z();
    ++m;
  }
  PlatformFootprint fp;
  if (m == 0 || !platform_footprint(plat_xy_.data(), m, plat_work_.data(), fp)) return false;
  // Back to a ray of camera 2: the waypoint itself then comes from the plane intersection
  // below, like any aim point.
  const Eigen::Vector3d C_w(fp.centre_xy.x(), fp.centre_xy.y(), z_sum / m);
  const Eigen::Vector3d C_c = world_to_cam(cur.pose, p_.camera, C_w);
  if (!(C_c.z() > 1e-6)) return false;
  ax = C_c.x() / C_c.z();
  ay = C_c.y() / C_c.z();
  last_footprint_ = fp;
  last_footprint_z_m_ = C_w.z();
  return true;
}

bool VisionPipeline::footprint_in_view(const Slot& ref, const Slot& cur) const {
  Eigen::Vector2d corners[4];
  footprint_corners(last_footprint_, corners);
  const double mg = p_.detector.border_px + p_.landing.min_edge_margin_px;
  const Slot* frames[2] = {&ref, &cur};
  for (const Slot* s : frames) {
    for (const Eigen::Vector2d& c : corners) {
      const Eigen::Vector3d X_c = world_to_cam(s->pose, p_.camera, Eigen::Vector3d(c.x(), c.y(), last_footprint_z_m_));
      if (!(X_c.z() > 1e-6)) return false;
      const Point2 q = project_normalised(p_.camera, X_c.x() / X_c.z(), X_c.y() / X_c.z());
      if (q.x < mg || q.y < mg || q.x > p_.camera.width - 1 - mg || q.y > p_.camera.height - 1 - mg) return false;
    }
  }
  return true;
}

double VisionPipeline::plane_depth_m(const Slot& ref, const Slot& cur, const Eigen::Matrix3d& H, const std::uint8_t* mask,
                                     int np, double baseline_m) {
  VisionResult scratch;
  PlaneMotion m;
  Eigen::Matrix3d Hn;
  if (!choose_motion(ref, cur, H, mask, np, m, Hn, scratch)) return -1.0;
  // Mean depth of the plane's own features along the optical axis, not the plane's
  // perpendicular distance: the floor seen through the opening is close in that sense
  // (camera height) but its features are far behind the wall.
  const CamPlane pl = plane_in_cam2(m.R, m.t_over_d.normalized(), m.n * m.t_over_d.norm(), baseline_m);
  double sum_z = 0;
  int n = 0;
  for (int i = 0; i < np; ++i) {
    if (!mask[i]) continue;
    Eigen::Vector3d X_c;
    if (!ray_plane(pl, x2_[i].x, x2_[i].y, X_c) || !(X_c.z() > 0)) continue;
    sum_z += X_c.z();
    ++n;
  }
  return n > 0 ? sum_z / n : -1.0;
}

void VisionPipeline::choose_wall_plane(const Slot& ref, const Slot& cur, int np, VisionResult& r) {
  // The dominant plane need not be the wall: a richly textured room seen through a wide
  // opening can out-feature a plain wall. Everything seen through the opening is behind the
  // wall, so of the two strongest planes the nearer one is the wall.
  VisionResult second = r;
  if (!fit_second_plane(np, second)) return;
  const double d1 = plane_depth_m(ref, cur, h1_, in1_.data(), np, r.baseline_m);
  const double d2 = plane_depth_m(ref, cur, h2_, in2_.data(), np, r.baseline_m);
  if (!(d2 > 0) || (d1 > 0 && d2 >= kNearerPlaneFrac * d1)) return;
  h1_ = h2_;
  int n1 = 0;
  for (int i = 0; i < np; ++i) {
    in1_[i] = in2_[i];
    in2_[i] = 0;
    n1 += in1_[i];
  }
  r.n_plane1_inliers = n1;
  r.plane1_inlier_ratio = np > 0 ? static_cast<double>(n1) / np : 0.0;
}

bool VisionPipeline::opening_behind_wall(const Slot& ref, const Slot& cur, const CamPlane& wall_c, int np) const {
  Eigen::Matrix3d R;
  Eigen::Vector3d T;
  relative_motion(ref.pose, cur.pose, p_.camera, R, T);  // X2 = R X1 + T, metres
  return opening_behind_plane(x1_.data(), x2_.data(), in2_.data(), np, R, T, wall_c, kDepthOrderFrac, kMinBehindFrac);
}

bool VisionPipeline::solve_ingress(const Slot& ref, const Slot& cur, const cv::Mat& gray, int np, VisionResult& r) {
  choose_wall_plane(ref, cur, np, r);
  OpeningBox box;
  // Wall motion current -> reference in pixels (h1_ maps reference to current, normalised).
  opening_.set_wall_motion(&ref.gray, K_ * h1_.inverse() * K_.inverse());
  opening_.set_roll(camera_roll_rad(cur.pose, p_.camera), p_.camera.cx, p_.camera.cy);
  if (!opening_.detect(gray, px2_.data(), in1_.data(), np, box)) { r.reason = Reject::kNoOpening; return false; }
  r.box = box;  // upright pixels (the camera's roll taken out), see OpeningDetector::set_roll
  // Opening features are the outliers inside the box: mark them as "plane 2" for diagnostics.
  int n_out = 0;
  for (int i = 0; i < np; ++i) {
    const bool inside = opening_.in_box(box, px2_[i]);
    in2_[i] = (!in1_[i] && inside) ? 1 : 0;
    n_out += in2_[i];
  }
  r.n_plane2_inliers = n_out;
  r.plane2_inlier_ratio = np > r.n_plane1_inliers ? static_cast<double>(n_out) / (np - r.n_plane1_inliers) : 0.0;
  PlaneMotion wall_m;
  Eigen::Matrix3d Hn1;
  if (!choose_motion(ref, cur, h1_, in1_.data(), np, wall_m, Hn1, r)) return false;
  const CamPlane wall_c =
      plane_in_cam2(wall_m.R, wall_m.t_over_d.normalized(), wall_m.n * wall_m.t_over_d.norm(), r.baseline_m);
  if (!opening_behind_wall(ref, cur, wall_c, np)) {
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
  last_aim_px_ = r.aim_px;
  if (!to_world(cu, cv_, r.waypoint_w) || !to_world(box.left_px, cv_, r.opening_left_w) ||
      !to_world(box.right_px, cv_, r.opening_right_w) || !to_world(cu, box.top_px, r.opening_top_w) ||
      !to_world(cu, box.bottom_px, r.opening_bottom_w)) {
    r.reason = Reject::kBadGeometry;
    return false;
  }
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

bool VisionPipeline::draw_diagnostic(const cv::Mat& gray, cv::Mat& bgr) const {
  if (gray.empty() || bgr.empty() || bgr.type() != CV_8UC3 || bgr.size() != gray.size()) return false;
  try {
    cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
    for (int i = 0; i < last_np_; ++i) {
      const cv::Scalar c = in1_[i] ? cv::Scalar(0, 200, 0) : (in2_[i] ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 80, 0));
      cv::circle(bgr, cv::Point(static_cast<int>(px2_[i].x), static_cast<int>(px2_[i].y)), 3, c, 1);
    }
    if (last_np_ > 0) {
      const cv::Point a(static_cast<int>(last_aim_px_.x()), static_cast<int>(last_aim_px_.y()));
      cv::drawMarker(bgr, a, cv::Scalar(0, 255, 255), cv::MARKER_CROSS, 21, 2);
    }
  } catch (const cv::Exception&) {
    return false;
  }
  return true;
}

bool VisionPipeline::draw_diagnostic_gray(const cv::Mat& gray, cv::Mat& out) const {
  // Paper figure 5 style: plane-1 features white circles, plane-2 black squares, others
  // small grey crosses, the aim point a large white cross.
  if (gray.empty() || out.empty() || out.type() != CV_8UC1 || out.size() != gray.size()) return false;
  try {
    gray.copyTo(out);
    for (int i = 0; i < last_np_; ++i) {
      const cv::Point p(static_cast<int>(px2_[i].x), static_cast<int>(px2_[i].y));
      if (in1_[i]) cv::circle(out, p, 3, cv::Scalar(255), 1);
      else if (in2_[i]) cv::rectangle(out, p - cv::Point(3, 3), p + cv::Point(3, 3), cv::Scalar(0), cv::FILLED);
      else cv::drawMarker(out, p, cv::Scalar(128), cv::MARKER_TILTED_CROSS, 5, 1);
    }
    if (last_np_ > 0) {
      const cv::Point a(static_cast<int>(last_aim_px_.x()), static_cast<int>(last_aim_px_.y()));
      cv::drawMarker(out, a, cv::Scalar(255), cv::MARKER_CROSS, 25, 3);
    }
  } catch (const cv::Exception&) {
    return false;
  }
  return true;
}

}  // namespace vision

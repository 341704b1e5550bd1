#include "tracking.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace vision {

void TrackedFrame::allocate(int max_features, int width, int height) {
  const auto n = static_cast<std::size_t>(max_features);
  feats.assign(n, Feature{});
  prev.assign(n, -1);
  track.assign(n, 0);
  inv_depth.assign(n, 0.f);
  inv_depth_var.assign(n, 0.f);
  gray.create(height, width, CV_8U);
}

bool FrameTracker::init(const VisionParams& p, Mode mode) {
  p_ = p;
  mode_ = mode;
  const int nf = p.detector.max_features;
  if (!extractor_.init(p) || !matcher_.init(nf, p.matcher)) return false;
  frames_.resize(static_cast<std::size_t>(p.tracker.history + 1));
  for (TrackedFrame& f : frames_) f.allocate(nf, p.camera.width, p.camera.height);
  incoming_.allocate(nf, p.camera.width, p.camera.height);
  matches_.assign(static_cast<std::size_t>(nf), Match{});
  pred_.assign(static_cast<std::size_t>(nf), Feature{});
  windows_.assign(static_cast<std::size_t>(nf), PoseWindow{});
  measured_.assign(static_cast<std::size_t>(nf), 0);
  reset();
  return true;
}

void FrameTracker::reset() {
  head_ = -1;
  kept_ = 0;
  for (TrackedFrame& f : frames_) f.used = false;
  incoming_.used = false;
}

bool FrameTracker::extract(const FrameIn& in, TrackedFrame& f) {
  f.n = 0;
  f.time_us = in.time_us;
  f.pose = in.pose;
  f.pose_valid = in.pose_valid;
  f.used = true;
  if (in.gray == nullptr || in.gray->empty() || in.gray->type() != CV_8UC1 || in.gray->cols != p_.camera.width ||
      in.gray->rows != p_.camera.height)
    return false;
  in.gray->copyTo(f.gray);  // same size and type: reuses the frame's buffer
  f.n = extractor_.extract(*in.gray, f.feats.data(), static_cast<int>(f.feats.size()));
  return true;
}

int FrameTracker::match_pair(const TrackedFrame& a, const TrackedFrame& b, Match* out, int capacity) {
  return matcher_.match(a.feats.data(), a.n, b.feats.data(), b.n, 0.f, out, capacity);
}

const TrackedFrame& FrameTracker::frame_back(int back) const {
  const int nf = static_cast<int>(frames_.size());
  return frames_[static_cast<std::size_t>((head_ - back + nf) % nf)];
}

bool FrameTracker::track(const FrameIn& in) {
  TrackedFrame& cur = incoming_;
  if (!extract(in, cur)) {
    cur.used = false;
    return false;
  }
  // The newest kept frame stays only if it moved keyframe_spacing_m from the key frame before
  // it; otherwise this frame takes its place and is matched to that key frame directly. A
  // track then runs through key frames only, so how many survive depends on camera travel,
  // not on how many frames the processing rate put in between.
  const bool has_head = head_ >= 0 && frames_[static_cast<std::size_t>(head_)].used;
  const bool replace_head = has_head && kept_ >= 2 && !is_keyframe(frames_[static_cast<std::size_t>(head_)], frame_back(1));
  const TrackedFrame& prev = replace_head ? frame_back(1) : frames_[static_cast<std::size_t>(head_ < 0 ? 0 : head_)];
  for (int j = 0; j < cur.n; ++j) { cur.prev[j] = -1; cur.track[j] = 0; cur.inv_depth[j] = 0.f; cur.inv_depth_var[j] = 0.f; }
  if (has_head && prev.used) {
    const Feature* predicted = predict_tracks(prev, in.pose, in.pose_valid);
    const int nm = matcher_.match(predicted, prev.n, cur.feats.data(), cur.n, p_.matcher.track_radius_px,
                                  windows_valid_ ? windows_.data() : nullptr, matches_.data(),
                                  static_cast<int>(matches_.size()));
    for (int k = 0; k < nm; ++k) {
      cur.prev[matches_[k].b] = matches_[k].a;
      cur.track[matches_[k].b] = prev.track[matches_[k].a] + 1;
    }
    if (motion_valid_) update_depths(prev, cur, nm);
  }
  if (replace_head) {
    std::swap(frames_[static_cast<std::size_t>(head_)], cur);
    return true;
  }
  const int nf = static_cast<int>(frames_.size());
  head_ = (head_ + 1) % nf;
  std::swap(frames_[static_cast<std::size_t>(head_)], cur);
  kept_ = std::min(kept_ + 1, nf);
  return true;
}

bool FrameTracker::is_keyframe(const TrackedFrame& f, const TrackedFrame& kept) const {
  if (!(p_.tracker.keyframe_spacing_m > 0) || !f.pose_valid || !kept.used || !kept.pose_valid) return true;
  return scale_from_pose(kept.pose, f.pose, p_.camera) >= p_.tracker.keyframe_spacing_m;
}

int FrameTracker::select_reference() const {
  // Of the kept frames with enough continuous tracks and a usable baseline, the one whose
  // baseline is nearest tracker.preferred_baseline_m (0: the oldest). The choice then depends
  // on camera travel, not on how many frames the processing rate kept: an old reference that
  // still has min_tracked tracks keeps only the features that never left the view (landing:
  // few on the top; ingress: none in the room behind the opening).
  const TrackedFrame& cur = newest();
  const double preferred_m = p_.tracker.preferred_baseline_m;
  int best = -1;
  double best_miss_m = 0;
  for (int k = kept_ - 1; k >= 1; --k) {  // bounded: the history, oldest first
    const TrackedFrame& ref = frame_back(k);
    if (!ref.used || !ref.pose_valid) continue;
    int tracked = 0;
    for (int j = 0; j < cur.n; ++j) tracked += cur.track[j] >= k ? 1 : 0;
    if (tracked < p_.tracker.min_tracked) continue;
    if (!baseline_usable(ref.pose, cur.pose)) continue;
    if (!(preferred_m > 0)) return k;
    const double miss_m = std::fabs(scale_from_pose(ref.pose, cur.pose, p_.camera) - preferred_m);
    if (best < 0 || miss_m < best_miss_m) {
      best = k;
      best_miss_m = miss_m;
    }
  }
  return best;
}

int FrameTracker::retry_reference(int back) const {
  const VehiclePose& cur = newest().pose;
  for (int k = back - 1; k >= 1; --k) {  // bounded: the history, oldest first
    const TrackedFrame& ref = frame_back(k);
    if (!ref.used || !ref.pose_valid) continue;
    if (scale_from_pose(ref.pose, cur, p_.camera) > p_.ingress.retry_baseline_m) continue;
    // Tracks reaching `back` frames reach k < back too: min_tracked holds.
    if (baseline_usable(ref.pose, cur)) return k;
  }
  return -1;
}

int FrameTracker::follow_tracks(int back, Match* out, int capacity) const {
  const TrackedFrame& cur = newest();
  int nm = 0;
  for (int j = 0; j < cur.n && nm < capacity; ++j) {
    if (cur.track[j] < back) continue;
    int idx = j;
    for (int k = 0; k < back && idx >= 0; ++k) idx = frame_back(k).prev[idx];
    if (idx < 0) continue;
    out[nm++] = Match{idx, j, 0};
  }
  return nm;
}

// Where the previous frame's features should be in this one, from the pose source's motion
// between the two exposures: the floor-plane homography for the down camera (the floor is at
// z = 0 in the world, so its distance is known), the rotation alone for the forward camera
// (the wall's distance is what vision measures). The tracking radius then only has to cover
// the prediction error (platform parallax, pose noise), not the vehicle's tilt and travel,
// which between two frames at 10 Hz move the image further than the radius.
//
// The pose window of a feature is narrower: where the motion puts it at the inverse depth its
// track measured, as far around as the pose's and the features' noise and that depth's
// uncertainty let it be. A new feature gets its window at the depth of the nearest tracked
// feature within matcher.depth_neighbour_px (the same surface, most likely), else at the
// floor's (from the pose's height). Every window carries its epipolar line: a feature not
// found inside it is searched along that line only (matcher.hpp). Landing only: the forward
// camera's new features have no depth to put a window at.
const Feature* FrameTracker::predict_tracks(const TrackedFrame& prev, const VehiclePose& cur, bool cur_valid) {
  windows_valid_ = false;
  motion_valid_ = false;
  if (!p_.matcher.predict_motion || !prev.pose_valid || !cur_valid) return prev.feats.data();
  Eigen::Matrix3d R;
  Eigen::Vector3d T;
  relative_motion(prev.pose, cur, p_.camera, R, T);  // X2 = R X1 + T
  motion_R_ = R;
  motion_T_ = T;
  motion_valid_ = R.allFinite() && T.allFinite();
  floor_n_.setZero();
  Eigen::Matrix3d H = R;
  if (mode_ == Mode::kLanding) {
    const Eigen::Matrix3d Rwc1 = prev.pose.q_wb.toRotationMatrix() * mount_rotation(p_.camera);
    const double h_m = camera_centre_w(prev.pose, p_.camera).z();
    if (h_m > 0.05) {
      const Eigen::Vector3d n1 = -(Rwc1.transpose() * Eigen::Vector3d::UnitZ()) / h_m;  // n1 . X1 = 1 on the floor
      H = R + T * n1.transpose();
      floor_n_ = n1;
    }
  }
  // Landing only: the forward camera's new features have no depth to put a window at (the
  // wall's distance is what ingress measures), so ingress tracks by the gate alone.
  windows_valid_ = p_.matcher.pose_window && motion_valid_ && mode_ == Mode::kLanding;
  n_measured_ = 0;
  for (int i = 0; windows_valid_ && i < prev.n; ++i)
    if (prev.inv_depth_var[static_cast<std::size_t>(i)] > 0) measured_[static_cast<std::size_t>(n_measured_++)] = i;
  // The floor's inverse depth w = n1 . a is known to the pose's height noise: dw = w^2 dh.
  const double sp = p_.matcher.pose_sigma_m;
  for (int i = 0; i < prev.n; ++i) {
    Feature& f = pred_[static_cast<std::size_t>(i)];
    f = prev.feats[static_cast<std::size_t>(i)];
    const Point2 a = undistort_normalise(p_.camera, f.x, f.y);
    if (windows_valid_) {
      PoseWindow& win = windows_[static_cast<std::size_t>(i)];
      win = PoseWindow{};
      const double var_w = prev.inv_depth_var[static_cast<std::size_t>(i)];
      const double w_floor = floor_n_.dot(Eigen::Vector3d(a.x, a.y, 1.0));
      const int near = var_w > 0 ? -1 : nearest_measured(prev, i);
      if (var_w > 0) {
        win = pose_window(a, prev.inv_depth[static_cast<std::size_t>(i)], var_w);
      } else if (near >= 0) {
        // The surface the nearest tracked feature measured (a new feature on a top).
        win = pose_window(a, prev.inv_depth[static_cast<std::size_t>(near)], prev.inv_depth_var[static_cast<std::size_t>(near)]);
      } else if (w_floor > 0) {
        win = pose_window(a, w_floor, (sp * w_floor * w_floor) * (sp * w_floor * w_floor));
      }
    }
    const Eigen::Vector3d b = H * Eigen::Vector3d(a.x, a.y, 1.0);
    if (!(b.z() > 1e-6)) continue;  // not in front of the camera: keep the old position
    const Point2 q = project_normalised(p_.camera, b.x() / b.z(), b.y() / b.z());
    if (!std::isfinite(q.x) || !std::isfinite(q.y) || std::fabs(q.x) > 1e5 || std::fabs(q.y) > 1e5) continue;
    f.x = static_cast<float>(q.x);
    f.y = static_cast<float>(q.y);
  }
  return pred_.data();
}

int FrameTracker::nearest_measured(const TrackedFrame& prev, int i) const {
  const float r2 = p_.matcher.depth_neighbour_px * p_.matcher.depth_neighbour_px;
  const Feature& f = prev.feats[static_cast<std::size_t>(i)];
  int best = -1;
  float best_d2 = r2;
  for (int k = 0; k < n_measured_; ++k) {  // bounded: the frame's features
    const Feature& g = prev.feats[static_cast<std::size_t>(measured_[static_cast<std::size_t>(k)])];
    const float dx = g.x - f.x, dy = g.y - f.y, d2 = dx * dx + dy * dy;
    if (d2 <= best_d2) {
      best_d2 = d2;
      best = measured_[static_cast<std::size_t>(k)];
    }
  }
  return best;
}

double FrameTracker::prediction_var_norm(double w) const {
  // Per image axis, in normalised units: an attitude error moves the image by about the
  // angle, a position error by the error times the inverse depth; both exposures carry
  // their own, and both features their own position noise.
  const double f_px = std::max(p_.camera.fx, p_.camera.fy);
  const double sf = p_.matcher.feature_sigma_px / f_px;
  const double sa = p_.matcher.pose_sigma_rad;
  const double sp = p_.matcher.pose_sigma_m * w;
  return 2.0 * (sf * sf + sa * sa + sp * sp);
}

PoseWindow FrameTracker::pose_window(const Point2& a, double w, double var_w) const {
  const Eigen::Vector3d u = motion_R_ * Eigen::Vector3d(a.x, a.y, 1.0);
  const Eigen::Vector3d pt = u + motion_T_ * w;  // the point in the current camera, times w
  if (!(pt.z() > 1e-6) || !(w > 0)) return PoseWindow{};
  const double qx = pt.x() / pt.z(), qy = pt.y() / pt.z();
  // How far the image point moves per unit of inverse depth (along the epipolar line).
  const double dqx = (motion_T_.x() - qx * motion_T_.z()) / pt.z();
  const double dqy = (motion_T_.y() - qy * motion_T_.z()) / pt.z();
  const double var_q = prediction_var_norm(w) + (dqx * dqx + dqy * dqy) * var_w;
  const Point2 c = project_normalised(p_.camera, qx, qy);
  const double r_px = p_.matcher.window_sigmas * std::max(p_.camera.fx, p_.camera.fy) * std::sqrt(var_q);
  if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(r_px) || std::fabs(c.x) > 1e5 || std::fabs(c.y) > 1e5)
    return PoseWindow{};
  PoseWindow win{static_cast<float>(c.x), static_cast<float>(c.y), static_cast<float>(r_px)};
  // Another depth moves the point along the epipolar line, the way dq/dw points.
  const double bx = dqx * p_.camera.fx, by = dqy * p_.camera.fy, bn = std::hypot(bx, by);
  if (bn > 1e-9 && std::isfinite(bn)) {
    win.band_dx = static_cast<float>(bx / bn);
    win.band_dy = static_cast<float>(by / bn);
  }
  return win;
}

// A match a -> b under the motion X2 = R X1 + T fixes the inverse depth w of a: b is the
// projection of R a + T w, so (R a + T w) x b = 0, two equations linear in w (least squares).
// Its variance is the image noise over the parallax one unit of w makes. A track's previous
// value is fused with it (both moved into the new camera) unless the two disagree beyond
// window_sigmas, when the match starts the depth afresh (the feature is not the surface its
// track was on, e.g. a blob across the top's edge).
void FrameTracker::update_depths(const TrackedFrame& prev, TrackedFrame& cur, int n_matches) const {
  const Eigen::Vector3d& T = motion_T_;
  const double k2 = p_.matcher.window_sigmas * p_.matcher.window_sigmas;
  for (int k = 0; k < n_matches; ++k) {
    const auto ia = static_cast<std::size_t>(matches_[static_cast<std::size_t>(k)].a);
    const auto jb = static_cast<std::size_t>(matches_[static_cast<std::size_t>(k)].b);
    const Point2 a = undistort_normalise(p_.camera, prev.feats[ia].x, prev.feats[ia].y);
    const Point2 b = undistort_normalise(p_.camera, cur.feats[jb].x, cur.feats[jb].y);
    const Eigen::Vector3d u = motion_R_ * Eigen::Vector3d(a.x, a.y, 1.0);
    const double cx = T.x() - b.x * T.z(), cy = T.y() - b.y * T.z();
    const double dx = b.x * u.z() - u.x(), dy = b.y * u.z() - u.y();
    const double cc = cx * cx + cy * cy;
    if (!(cc > 1e-12)) continue;  // no parallax (no travel): nothing measured
    double w = (cx * dx + cy * dy) / cc;
    const double pz = u.z() + T.z() * w;
    double var = prediction_var_norm(std::max(w, 0.0)) * pz * pz / cc;
    const double var_prior = prev.inv_depth_var[ia];
    const double w_prior = prev.inv_depth[ia];
    if (var_prior > 0 && (w - w_prior) * (w - w_prior) <= k2 * (var + var_prior)) {
      const double v = 1.0 / (1.0 / var + 1.0 / var_prior);
      w = v * (w / var + w_prior / var_prior);
      var = v;
    }
    // Into the current camera: Z2 = (u_z + T_z w) / w.
    const double z2w = u.z() + T.z() * w;
    if (!(w > 0) || !(z2w > 1e-6) || !std::isfinite(w) || !std::isfinite(var)) continue;
    const double w2 = w / z2w;
    const double g = u.z() / (z2w * z2w);  // dw2 / dw
    const double var2 = var * g * g;
    if (!(var2 > 0) || !std::isfinite(var2) || var2 > 1e6) continue;
    cur.inv_depth[jb] = static_cast<float>(w2);
    cur.inv_depth_var[jb] = static_cast<float>(var2);
  }
}

bool FrameTracker::baseline_usable(const VehiclePose& ref, const VehiclePose& cur) const {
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

}  // namespace vision

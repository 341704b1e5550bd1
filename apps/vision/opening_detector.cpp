#include "opening_detector.hpp"

#include <algorithm>
#include <cmath>


namespace vision {

bool opening_behind_plane(const Point2* x1, const Point2* x2, const std::uint8_t* mask, int n, const Eigen::Matrix3d& R,
                          const Eigen::Vector3d& T, const CamPlane& wall, double depth_tol_frac, double min_behind_frac,
                          int* behind_out, int* front_out) {
  int behind = 0, front = 0;
  for (int i = 0; i < n; ++i) {  // bounded: the pairs
    if (!mask[i]) continue;
    // z2 b - z1 R a = T, least squares in (z2, z1).
    const Eigen::Vector3d b(x2[i].x, x2[i].y, 1.0), ra = R * Eigen::Vector3d(x1[i].x, x1[i].y, 1.0);
    const double bb = b.dot(b), aa = ra.dot(ra), ab = b.dot(ra), bt = b.dot(T), at = ra.dot(T);
    const double det = bb * aa - ab * ab;  // ~ (sin of the parallax angle)^2: zero without parallax
    if (!(det > 1e-12 * bb * aa)) continue;
    const double z2 = (aa * bt - ab * at) / det;
    Eigen::Vector3d Xw;
    if (!(z2 > 0) || !ray_plane(wall, b.x(), b.y(), Xw) || !(Xw.z() > 0)) continue;
    if (z2 > Xw.z() * (1.0 + depth_tol_frac)) ++behind;
    else if (z2 < Xw.z() * (1.0 - depth_tol_frac)) ++front;
  }
  if (behind_out) *behind_out = behind;
  if (front_out) *front_out = front;
  return behind > 0 && behind >= min_behind_frac * (behind + front);
}

double camera_roll_rad(const VehiclePose& pose, const CameraModel& cam) {
  // A direction's image at the principal point is its (x, y) in the camera frame.
  const Eigen::Vector3d up = world_to_cam(pose, cam, pose.p_w + Eigen::Vector3d::UnitZ()) - world_to_cam(pose, cam, pose.p_w);
  if (!(std::hypot(up.x(), up.y()) > 1e-6)) return 0.0;
  return std::atan2(up.x(), -up.y());
}

bool OpeningDetector::init(int width, int height, const IngressParams& p, int max_points) {
  // Any image size: the histogram grid is capped at kMaxCuts - 1 cells a side (detect_upright
  // widens the cells of a large image beyond cell_px).
  if (width < 32 || height < 32 || p.min_opening_outliers < 1 || p.cell_px < 4 || !(p.min_edge_step_dn > 0) ||
      max_points < 1)
    return false;
  p_ = p;
  width_ = width;
  height_ = height;
  up_.create(height, width, CV_8UC1);  // start-up: the upright copy is never reallocated
  upx_.assign(static_cast<std::size_t>(max_points), Point2{});
  return true;
}

void OpeningDetector::to_upright(double x, double y, double& u, double& v) const {
  // Upright = image turned by -roll about the principal point: world up becomes image up.
  const double dx = x - roll_cx_, dy = y - roll_cy_;
  u = roll_cx_ + roll_c_ * dx + roll_s_ * dy;
  v = roll_cy_ - roll_s_ * dx + roll_c_ * dy;
}

void OpeningDetector::to_image(double u, double v, double& x, double& y) const {
  if (!turned_) { x = u; y = v; return; }
  const double du = u - roll_cx_, dv = v - roll_cy_;
  x = roll_cx_ + roll_c_ * du - roll_s_ * dv;
  y = roll_cy_ + roll_s_ * du + roll_c_ * dv;
}

bool OpeningDetector::in_box(const OpeningBox& b, const Point2& px) const {
  double u = px.x, v = px.y;
  if (turned_) to_upright(px.x, px.y, u, v);
  return u >= b.left_px && u <= b.right_px && v >= b.top_px && v <= b.bottom_px;
}

bool OpeningDetector::turn_upright(const cv::Mat& gray, const Point2* px, int n) {
  turned_ = false;
  if (!(std::fabs(roll_rad_) > kMinRollRad) || !std::isfinite(roll_rad_) || n > static_cast<int>(upx_.size()) ||
      up_.rows != gray.rows || up_.cols != gray.cols)
    return false;
  roll_c_ = std::cos(roll_rad_);
  roll_s_ = std::sin(roll_rad_);
  turned_ = true;
  const int w = gray.cols, h = gray.rows;
  for (int v = 0; v < h; ++v) {  // bounded: the image, bilinear, border pixels repeated
    std::uint8_t* dst = up_.ptr<std::uint8_t>(v);
    double x, y;
    to_image(0.0, v, x, y);
    for (int u = 0; u < w; ++u, x += roll_c_, y += roll_s_) {
      const double xc = std::clamp(x, 0.0, w - 1.001), yc = std::clamp(y, 0.0, h - 1.001);
      const int x0 = static_cast<int>(xc), y0 = static_cast<int>(yc);
      const double fx = xc - x0, fy = yc - y0;
      const std::uint8_t* r0 = gray.ptr<std::uint8_t>(y0);
      const std::uint8_t* r1 = gray.ptr<std::uint8_t>(y0 + 1);
      const double a = r0[x0] + fx * (r0[x0 + 1] - r0[x0]), b = r1[x0] + fx * (r1[x0 + 1] - r1[x0]);
      dst[u] = static_cast<std::uint8_t>(std::lround(a + fy * (b - a)));
    }
  }
  for (int k = 0; k < n; ++k) to_upright(px[k].x, px[k].y, upx_[static_cast<std::size_t>(k)].x, upx_[static_cast<std::size_t>(k)].y);
  return true;
}

bool OpeningDetector::detect(const cv::Mat& gray_in, const Point2* px_in, const std::uint8_t* inlier, int n, OpeningBox& out) {
  out = OpeningBox{};
  turned_ = false;
  if (gray_in.empty() || gray_in.type() != CV_8UC1 || px_in == nullptr || inlier == nullptr || gray_in.cols != width_ ||
      gray_in.rows != height_ || n < 0)
    return false;
  // Rolled camera: detect on the upright image. The wall's motion then maps upright pixels to
  // image pixels first (h_cr_ composed for this call only).
  const Eigen::Matrix3d h_cr_in = h_cr_;
  const bool up = turn_upright(gray_in, px_in, n);
  const cv::Mat& gray = up ? up_ : gray_in;
  const Point2* px = up ? upx_.data() : px_in;
  if (up) {
    Eigen::Matrix3d to_img;
    to_img << roll_c_, -roll_s_, roll_cx_ - roll_c_ * roll_cx_ + roll_s_ * roll_cy_, roll_s_, roll_c_,
        roll_cy_ - roll_s_ * roll_cx_ - roll_c_ * roll_cy_, 0, 0, 1;
    h_cr_ = h_cr_in * to_img;
  }
  const bool found = detect_upright(gray, px, inlier, n, out);
  h_cr_ = h_cr_in;
  if (up) {
    out.roll_rad = roll_rad_;
    out.roll_cx_px = roll_cx_;
    out.roll_cy_px = roll_cy_;
  }
  return found;
}

bool OpeningDetector::detect_upright(const cv::Mat& gray, const Point2* px, const std::uint8_t* inlier, int n, OpeningBox& out) {
  const int w = gray.cols, h = gray.rows;
  // 1. Geometry first: a grid histogram of wall inliers and off-wall outliers. The opening is
  //    the rectangle of cells with (almost) no wall inliers that holds the most outliers;
  //    image lines are not needed to find it, only to place its edges (step 3).
  const int gx = std::min(kMaxCuts - 1, std::max(2, w / p_.cell_px)), gy = std::min(kMaxCuts - 1, std::max(2, h / p_.cell_px));
  const double cw = static_cast<double>(w) / gx, ch = static_cast<double>(h) / gy;
  for (int j = 0; j <= gy; ++j)
    for (int i = 0; i <= gx; ++i) { cin_[j][i] = 0; cout_[j][i] = 0; }
  for (int k = 0; k < n; ++k) {
    if (!(px[k].x >= 0 && px[k].x < w && px[k].y >= 0 && px[k].y < h)) continue;
    const int i = std::min(gx - 1, static_cast<int>(px[k].x / cw)), j = std::min(gy - 1, static_cast<int>(px[k].y / ch));
    (inlier[k] ? cin_ : cout_)[j + 1][i + 1] += 1;
  }
  for (int j = 1; j <= gy; ++j)
    for (int i = 1; i <= gx; ++i) {
      cin_[j][i] += cin_[j - 1][i] + cin_[j][i - 1] - cin_[j - 1][i - 1];
      cout_[j][i] += cout_[j - 1][i] + cout_[j][i - 1] - cout_[j - 1][i - 1];
    }
  auto rect = [](int (*s)[kMaxCuts], int i0, int j0, int i1, int j1) {
    return s[j1][i1] - s[j0][i1] - s[j1][i0] + s[j0][i0];
  };
  int best_out = -1, best_area = 0, bi0 = 0, bi1 = 0, bj0 = 0, bj1 = 0;
  const int min_ci = std::max(1, static_cast<int>(std::ceil(p_.min_opening_frac * gx)));
  const int min_cj = std::max(1, static_cast<int>(std::ceil(p_.min_opening_frac * gy)));
  for (int i0 = 0; i0 < gx; ++i0)
    for (int i1 = i0 + min_ci; i1 <= gx; ++i1) {
      if (rect(cin_, i0, 0, i1, gy) == 0 && p_.require_closed_box) continue;  // no wall in these columns
      for (int j0 = 0; j0 < gy; ++j0)
        for (int j1 = j0 + min_cj; j1 <= gy; ++j1) {
          if (rect(cin_, i0, j0, i1, j1) > p_.max_inliers_in_opening) break;  // grows with j1
          // Wall on all four sides: the strips just outside each side hold wall inliers and the
          // box does not touch the view's border (the region past a wall's edge is off-plane
          // too, but it is not an opening; a box cut by the border cannot be measured).
          // The strips reach kSideReachCells out: a sparsely textured wall (few features)
          // still bounds the block, and the border's feature-free margin is not mistaken for
          // an open side.
          // One side may lack wall features (a featureless stretch of wall between the
          // opening and the view's edge); its edge must then be a measured depth step (step 3).
          if (p_.require_closed_box) {
            if (i0 == 0 || j0 == 0 || i1 >= gx || j1 >= gy) continue;
            const int open = (rect(cin_, i0, std::max(0, j0 - kSideReachCells), i1, j0) == 0 ? 1 : 0) +
                             (rect(cin_, i0, j1, i1, std::min(gy, j1 + kSideReachCells)) == 0 ? 1 : 0) +
                             (rect(cin_, std::max(0, i0 - kSideReachCells), j0, i0, j1) == 0 ? 1 : 0) +
                             (rect(cin_, i1, j0, std::min(gx, i1 + kSideReachCells), j1) == 0 ? 1 : 0);
            if (open > kMaxOpenSides) continue;
          }
          const int o = rect(cout_, i0, j0, i1, j1);
          const int area = (i1 - i0) * (j1 - j0);
          if (o > best_out || (o == best_out && area > best_area)) {
            best_out = o; best_area = area; bi0 = i0; bi1 = i1; bj0 = j0; bj1 = j1;
          }
        }
    }
  if (best_out < p_.min_opening_outliers) return false;
  // 2. Gaps: each edge lies between the outermost outlier inside the box and the nearest wall
  //    inlier beside it (in the band the outliers span), never at a cell boundary.
  const double X0 = bi0 * cw, X1 = bi1 * cw, Y0 = bj0 * ch, Y1 = bj1 * ch;
  double ox0 = X1, ox1 = X0, oy0 = Y1, oy1 = Y0;
  for (int k = 0; k < n; ++k) {
    if (inlier[k] || px[k].x < X0 || px[k].x >= X1 || px[k].y < Y0 || px[k].y >= Y1) continue;
    // A lone outlier (a bad match on a featureless part of the wall the box spans) does not
    // mark the opening: its 3x3 cell neighbourhood must hold another outlier.
    const int ci = std::min(gx - 1, static_cast<int>(px[k].x / cw)), cj = std::min(gy - 1, static_cast<int>(px[k].y / ch));
    if (rect(cout_, std::max(0, ci - 1), std::max(0, cj - 1), std::min(gx, ci + 2), std::min(gy, cj + 2)) < 2) continue;
    ox0 = std::min(ox0, px[k].x); ox1 = std::max(ox1, px[k].x);
    oy0 = std::min(oy0, px[k].y); oy1 = std::max(oy1, px[k].y);
  }
  if (!(ox1 > ox0 && oy1 > oy0)) return false;
  double lin = -1.0, rin = static_cast<double>(w), tin = -1.0, bin = static_cast<double>(h);
  bool wall_l = false, wall_r = false, wall_t = false, wall_b = false;
  for (int k = 0; k < n; ++k) {
    if (!inlier[k]) continue;
    const Point2 q = px[k];
    // Only inliers outside the block bound it: the few tolerated inside are features on
    // horizontal/vertical edges behind the opening that slide along themselves (aperture).
    if (q.x >= X0 && q.x < X1 && q.y >= Y0 && q.y < Y1) continue;
    if (q.y >= oy0 && q.y <= oy1) {
      if (q.x <= ox0 && q.x >= lin) { lin = q.x; wall_l = true; }
      if (q.x >= ox1 && q.x <= rin) { rin = q.x; wall_r = true; }
    }
    if (q.x >= ox0 && q.x <= ox1) {
      if (q.y <= oy0 && q.y >= tin) { tin = q.y; wall_t = true; }
      if (q.y >= oy1 && q.y <= bin) { bin = q.y; wall_b = true; }
    }
  }
  // Wall beside the outliers on every side but at most one, or this is the view's (or the
  // wall's) end.
  const int open_sides = (wall_l ? 0 : 1) + (wall_r ? 0 : 1) + (wall_t ? 0 : 1) + (wall_b ? 0 : 1);
  if (p_.require_closed_box && open_sides > kMaxOpenSides) return false;
  if (!wall_l) lin = std::max(0.0, X0 - cw);  // unbounded side: search next to the block
  if (!wall_r) rin = std::min(static_cast<double>(w - 1), X1 + cw);
  if (!wall_t) tin = std::max(0.0, Y0 - ch);
  if (!wall_b) bin = std::min(static_cast<double>(h - 1), Y1 + ch);
  // 3. Snap each edge to the strongest straight intensity step in its gap: the wall's edge is
  //    one line along the whole side, wall texture is not (gradients summed in short chunks
  //    along the side, so a step whose sign changes along the edge still counts, random
  //    texture mostly cancels).
  const double mx = 0.25 * (oy1 - oy0), my = 0.25 * (ox1 - ox0);  // stay off the corners
  bool dl = false, dr = false, dt = false, db = false;  // edge placed at a depth step
  // A side with wall features beside it is placed in the band between the last row (column) the
  // wall's motion explains and the first it does not, whichever way the wall moves; failing
  // that, at the depth step unless the wall's motion runs along it. A side without wall
  // features needs the depth step.
  const double cx = 0.5 * (ox0 + ox1), cy = 0.5 * (oy0 + oy1);
  const bool along_v = motion_along_side(true, cx, cy), along_h = motion_along_side(false, cy, cx);
  out.left_is_line = snap_edge(gray, true, true, !(wall_l && along_v), wall_l, lin, ox0, oy0 + mx, oy1 - mx, out.left_px, dl);
  out.right_is_line = snap_edge(gray, true, false, !(wall_r && along_v), wall_r, ox1, rin, oy0 + mx, oy1 - mx, out.right_px, dr);
  out.top_is_line = snap_edge(gray, false, true, !(wall_t && along_h), wall_t, tin, oy0, ox0 + my, ox1 - my, out.top_px, dt);
  out.bottom_is_line = snap_edge(gray, false, false, !(wall_b && along_h), wall_b, oy1, bin, ox0 + my, ox1 - my, out.bottom_px, db);
  // A side without wall features is measured only where the wall's motion ends (depth step):
  // an intensity step in a wide featureless gap may be texture.
  out.left_is_line = out.left_is_line && (wall_l || dl);
  out.right_is_line = out.right_is_line && (wall_r || dr);
  out.top_is_line = out.top_is_line && (wall_t || dt);
  out.bottom_is_line = out.bottom_is_line && (wall_b || db);
  if (p_.require_closed_box && open_sides > 0 &&
      !((wall_l || out.left_is_line) && (wall_r || out.right_is_line) && (wall_t || out.top_is_line) &&
        (wall_b || out.bottom_is_line)))
    return false;
  if (bi0 == 0) out.left_is_line = false;
  if (bi1 >= gx) out.right_is_line = false;
  if (bj0 == 0) out.top_is_line = false;
  if (bj1 >= gy) out.bottom_is_line = false;
  out.outliers = best_out;
  out.inliers = rect(cin_, bi0, bj0, bi1, bj1);
  out.n_vertical_lines = (out.left_is_line ? 1 : 0) + (out.right_is_line ? 1 : 0);
  out.n_horizontal_lines = (out.top_is_line ? 1 : 0) + (out.bottom_is_line ? 1 : 0);
  return out.right_px > out.left_px && out.bottom_px > out.top_px;
}

bool OpeningDetector::snap_edge(const cv::Mat& g, bool vertical, bool wall_at_a, bool use_depth_step, bool wall_beside, double a, double b,
                                double s0, double s1, double& pos, bool& at_depth_step) const {
  pos = 0.5 * (a + b);
  at_depth_step = false;
  const int len = vertical ? g.cols : g.rows, span = vertical ? g.rows : g.cols;
  const int lo = std::max(3, static_cast<int>(std::floor(a)) - 2), hi = std::min(len - 4, static_cast<int>(std::ceil(b)) + 2);
  const int t0 = std::max(0, static_cast<int>(s0)), t1 = std::min(span - 1, static_cast<int>(s1));
  if (hi < lo || t1 - t0 < 4 || hi - lo >= kMaxProfile) return b - a <= kNarrowGapPx;
  auto at = [&](int along, int across) -> int {
    return vertical ? g.at<std::uint8_t>(along, across) : g.at<std::uint8_t>(across, along);
  };
  for (int c = lo; c <= hi; ++c) {
    double total = 0, chunk = 0;
    int in_chunk = 0;
    for (int t = t0; t <= t1; ++t) {  // bounded: one image side
      chunk += at(t, c + 1) + at(t, c + 2) - at(t, c - 1) - at(t, c - 2);
      if (++in_chunk == kChunkPx || t == t1) { total += std::fabs(chunk); chunk = 0; in_chunk = 0; }
    }
    profile_[c - lo] = total / (2.0 * (t1 - t0 + 1));  // mean step, DN
  }
  // With wall features beside the side: the band where the wall's motion stops explaining the
  // rows (wall_band). The split of the residual (depth_step) lands on the first textured room
  // row, inside the edge when the room next to it is uniform (a crate's face, a blank strip).
  // Without them: where the wall's motion stops explaining the image is the edge (a depth
  // step); the intensity snap then only looks within a few pixels of it.
  int step_at = -1;
  int c0 = 0, c1 = hi - lo;
  // A side without wall features beside it (the opening's bottom near the image's border,
  // above the border's feature-free margin) takes the band too, when its wall end holds a run
  // of textured rows the wall's motion explains: that run is the wall, measured. The depth step
  // alone splits the gap where the residual's mean changes most, which behind a near surface of
  // middling residual (a crate's face, a table under a window) is the far room above it, so
  // the edge would be read on the near surface's top, inside the opening.
  int wall_rows = 0;
  const bool found_band = wall_band(g, vertical, wall_at_a, lo, hi, t0, t1, c0, c1, wall_rows);
  const bool band = found_band && (wall_beside || wall_rows >= kMinOpenSideWallRows);
  const bool band_on_open_side = band && !wall_beside;
  // Across the wall's motion both apply. The depth step is kept when the intensity step it
  // snaps to lies in the band and is about as strong as the band's strongest (the same edge).
  // Past the band it is the room's (a crate's top under a vertical baseline); much weaker,
  // the split fell on the room's first textured row past a uniform strip behind the edge:
  // then the band's step is the edge. (The band's step on every such side, depth step or not,
  // reads openings wider: docs/tuning.md, vision.)
  if (use_depth_step && depth_step(g, vertical, wall_at_a, lo, hi, t0, t1, step_at)) {
    int best = std::max(0, step_at - kDepthSnapPx - lo);
    for (int c = best; c <= std::min(hi - lo, step_at + kDepthSnapPx - lo); ++c) best = profile_[c] > profile_[best] ? c : best;
    double band_peak = 0;
    for (int c = c0; band && c <= c1; ++c) band_peak = std::max(band_peak, profile_[c]);
    const bool in_band = best >= c0 - kDepthSnapPx && best <= c1 + 1 + kDepthSnapPx;
    if (!band || (in_band && profile_[best] >= kFirstStepFrac * band_peak)) {
      pos = lo + best;
      at_depth_step = true;
      return true;
    }
  }
  // Without a band: the opening's edge is the first strong step met coming from the wall side:
  // steps further into the gap are the room behind the opening (a crate's edge, a far wall's
  // corner), which can be stronger than the wall's edge. In the band: its strongest step. The
  // band ends at the room's first textured row, so what lies beyond is out; what it may hold
  // besides the edge is wall texture the wall's motion could not confirm (a uniform blob's
  // rim), weaker than the edge.
  if (!band) {
    c0 = 0;
    c1 = hi - lo;
  }
  const int m = c1 - c0;
  int peak = c0;
  for (int c = c0 + 1; c <= c1; ++c) peak = profile_[c] > profile_[peak] ? c : peak;
  const double strong = std::max(p_.min_edge_step_dn, (band ? 1.0 : kFirstStepFrac) * profile_[peak]);
  int best = peak;
  for (int k = 0; k <= m; ++k) {  // bounded: the band
    const int c = wall_at_a ? c0 + k : c1 - k;
    const bool local_max =
        (c == 0 || profile_[c] >= profile_[c - 1]) && (c == hi - lo || profile_[c] >= profile_[c + 1]);
    if (local_max && profile_[c] >= strong) { best = c; break; }
  }
  double sub = 0;
  if (best > 0 && best < hi - lo) {  // parabola through the peak and its neighbours
    const double l = profile_[best - 1], m = profile_[best], r = profile_[best + 1];
    const double d = l - 2 * m + r;
    if (d < 0) sub = std::clamp(0.5 * (l - r) / d, -0.5, 0.5);
  }
  if (profile_[best] < p_.min_edge_step_dn) return b - a <= kNarrowGapPx;
  pos = lo + best + sub + 0.5;  // the step is between c and c+1
  at_depth_step = band_on_open_side;  // measured where the wall's motion stops explaining the rows
  return true;
}

bool OpeningDetector::motion_along_side(bool vertical, double across, double along) const {
  if (ref_ == nullptr) return false;
  // Wall motion at the side's middle (current -> reference pixels).
  const double x = vertical ? across : along, y = vertical ? along : across;
  const Eigen::Vector3d q = h_cr_ * Eigen::Vector3d(x, y, 1.0);
  if (!(q.z() > 1e-9)) return false;
  const double dx = q.x() / q.z() - x, dy = q.y() / q.z() - y;
  const double d_along = vertical ? std::fabs(dy) : std::fabs(dx), d_across = vertical ? std::fabs(dx) : std::fabs(dy);
  return d_along > kAlongMotionRatio * d_across;
}

bool OpeningDetector::depth_step(const cv::Mat& g, bool vertical, bool wall_at_a, int lo, int hi, int t0, int t1,
                                 int& at) const {
  if (!row_residuals(g, vertical, lo, hi, t0, t1)) return false;
  const int m = hi - lo;
  // Split maximising (mean residual on the far side) - (mean on the wall side).
  double pre[kMaxProfile + 1];
  pre[0] = 0;
  for (int c = 0; c <= m; ++c) pre[c + 1] = pre[c] + residual_[c];
  double best = 0;
  int best_s = -1;
  for (int s = 2; s <= m - 1; ++s) {  // wall side [0, s) or [s, m]
    const double ma = pre[s] / s, mb = (pre[m + 1] - pre[s]) / (m + 1 - s);
    const double d = wall_at_a ? mb - ma : ma - mb;
    if (d > best) { best = d; best_s = s; }
  }
  if (best_s < 0 || best < p_.min_edge_step_dn) return false;
  at = lo + best_s;
  return true;
}

bool OpeningDetector::row_residuals(const cv::Mat& g, bool vertical, int lo, int hi, int t0, int t1) const {
  if (ref_ == nullptr || ref_->size() != g.size() || ref_->type() != CV_8UC1 || hi - lo < 4) return false;
  const int m = hi - lo;
  // The row's own texture along the wall's motion: the current image against itself shifted by
  // half the wall's motion at the side's middle (the room's parallax against the wall is of
  // that order), either way. The shift is not capped: a capped shift places more edges outside
  // the opening (docs/tuning.md, vision).
  const double mid_t = 0.5 * (t0 + t1), mid_c = 0.5 * (lo + hi);
  const double xm = vertical ? mid_c : mid_t, ym = vertical ? mid_t : mid_c;
  const Eigen::Vector3d qm = h_cr_ * Eigen::Vector3d(xm, ym, 1.0);
  const int sx = qm.z() > 1e-9 ? static_cast<int>(std::lround(0.5 * (qm.x() / qm.z() - xm))) : 0;
  const int sy = qm.z() > 1e-9 ? static_cast<int>(std::lround(0.5 * (qm.y() / qm.z() - ym))) : 0;
  for (int c = 0; c <= m; ++c) {
    double sum = 0, still_p = 0, still_m = 0;
    int n_p = 0, n_m = 0;
    int cnt = 0;
    for (int t = t0; t <= t1; ++t) {  // bounded: one image side
      const int x = vertical ? lo + c : t, y = vertical ? t : lo + c;
      const Eigen::Vector3d q = h_cr_ * Eigen::Vector3d(x, y, 1.0);
      if (!(q.z() > 1e-9)) continue;
      const double u = q.x() / q.z(), v = q.y() / q.z();
      if (!(u >= 0 && v >= 0 && u < g.cols - 1 && v < g.rows - 1)) continue;
      const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
      const double fu = u - u0, fv = v - v0;
      const double r = (1 - fv) * ((1 - fu) * ref_->at<std::uint8_t>(v0, u0) + fu * ref_->at<std::uint8_t>(v0, u0 + 1)) +
                       fv * ((1 - fu) * ref_->at<std::uint8_t>(v0 + 1, u0) + fu * ref_->at<std::uint8_t>(v0 + 1, u0 + 1));
      sum += std::fabs(r - g.at<std::uint8_t>(y, x));
      const int xp = x + sx, yp = y + sy, xn = x - sx, yn = y - sy;
      if (xp >= 0 && yp >= 0 && xp < g.cols && yp < g.rows) {
        still_p += std::fabs(static_cast<double>(g.at<std::uint8_t>(yp, xp)) - g.at<std::uint8_t>(y, x));
        ++n_p;
      }
      if (xn >= 0 && yn >= 0 && xn < g.cols && yn < g.rows) {
        still_m += std::fabs(static_cast<double>(g.at<std::uint8_t>(yn, xn)) - g.at<std::uint8_t>(y, x));
        ++n_m;
      }
      ++cnt;
    }
    residual_[c] = cnt > 0 ? sum / cnt : 0.0;
    seen_[c] = 2 * cnt >= t1 - t0 + 1;  // most of the row: a row cut by the border is not a measurement
    // Both ways, the smaller: a uniform row next to a textured one (the room's strip beside the
    // wall's edge) has no texture of its own, whichever side the shift reaches into. Near the
    // image's border only one way fits.
    const double mean_p = n_p > 0 ? still_p / n_p : 0.0, mean_m = n_m > 0 ? still_m / n_m : 0.0;
    still_[c] = (n_p > 0 && n_m > 0) ? std::fmin(mean_p, mean_m) : (n_p > 0 ? mean_p : mean_m);
  }
  return true;
}

bool OpeningDetector::wall_band(const cv::Mat& g, bool vertical, bool wall_at_a, int lo, int hi, int t0, int t1, int& c0,
                                int& c1, int& wall_rows) const {
  wall_rows = 0;
  if (!row_residuals(g, vertical, lo, hi, t0, t1)) return false;
  const int m = hi - lo;
  // Unwarped, the wall's texture moves by the wall's motion: a textured wall row differs from
  // the reference, and the wall's motion explains the difference. The room behind moves less
  // (farther), so the wall's motion leaves most of its difference. Rows without texture along
  // the motion are neither (a uniform strip, a line along the motion).
  auto is_wall = [&](int c) {
    return still_[c] >= p_.min_edge_step_dn && residual_[c] <= kWallExplainedFrac * still_[c];
  };
  auto is_room = [&](int c) {
    return residual_[c] >= p_.min_edge_step_dn && residual_[c] >= kRoomUnexplainedFrac * still_[c];
  };
  int last_wall = wall_at_a ? 0 : m;
  bool wall_run = true;
  for (int k = 0; k < m; ++k) {  // bounded: the gap
    const int c = wall_at_a ? k : m - k, next = wall_at_a ? c + 1 : c - 1;
    // Two rows in a row: one row's residual can be a warp error on a strong wall line.
    if (is_room(c) && is_room(next)) {
      // The step between the last wall row and the room row (a step at c lies between c and c+1).
      c0 = wall_at_a ? last_wall : c;
      c1 = wall_at_a ? c - 1 : last_wall - 1;
      return c1 >= c0;
    }
    // Only the run of wall rows that starts at the gap's wall end counts: past a row the
    // wall's motion does not explain, a row it does explain may be the room's print repeating
    // at the parallax (seen on the paper texture).
    // Rows at the wall end that the reference does not see (warped past its border: the
    // image's edge) are no evidence either way: the run may start after them.
    if (!seen_[c] && wall_run && wall_rows == 0) continue;
    if (is_wall(c) && wall_run) {
      last_wall = c;
      ++wall_rows;
    } else {
      wall_run = false;
    }
  }
  return false;
}

}  // namespace vision

#include "ingress.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vision {

bool OpeningDetector::init(int width, int height, const IngressParams& p) {
  if (width < 32 || height < 32 || p.max_lines < 1 || p.max_lines > kMaxCuts / 2 - 2 || p.min_opening_outliers < 1)
    return false;
  p_ = p;
  edges_.create(height, width, CV_8U);
  vlines_.reserve(2048);
  hlines_.reserve(2048);
  scratch_.reserve(2048);
  return true;
}

namespace {

// Inserts v into the sorted cut list unless a cut lies within merge_px; returns new count.
int insert_cut(double* cuts, bool* is_line, int n, int cap, double v, bool line, double merge_px) {
  for (int i = 0; i < n; ++i) {
    if (std::fabs(cuts[i] - v) < merge_px) return n;
  }
  if (n >= cap) return n;
  int k = n;
  while (k > 0 && cuts[k - 1] > v) { cuts[k] = cuts[k - 1]; is_line[k] = is_line[k - 1]; --k; }
  cuts[k] = v;
  is_line[k] = line;
  return n + 1;
}

}  // namespace

int OpeningDetector::collect_cuts(int w, int h) {
  nx_ = ny_ = 0;
  nx_ = insert_cut(xs_, xs_line_, nx_, kMaxCuts, 0.0, false, 0.5);
  nx_ = insert_cut(xs_, xs_line_, nx_, kMaxCuts, static_cast<double>(w), false, 0.5);
  ny_ = insert_cut(ys_, ys_line_, ny_, kMaxCuts, 0.0, false, 0.5);
  ny_ = insert_cut(ys_, ys_line_, ny_, kMaxCuts, static_cast<double>(h), false, 0.5);
  int nv = 0, nh = 0;
  // Standard Hough lines (strongest first) restricted to the two orientations; each line
  // becomes a cut where it crosses the image's middle row / column.
  const std::size_t nlv = std::min<std::size_t>(vlines_.size(), 512);
  for (std::size_t i = 0; i < nlv && nv < p_.max_lines; ++i) {
    const double rho = vlines_[i][0], th = vlines_[i][1];
    const double c = std::cos(th), sn = std::sin(th);
    if (std::fabs(c) < 1e-6) continue;
    const double x = (rho - 0.5 * h * sn) / c;
    if (x <= 1.0 || x >= w - 1.0) continue;
    const int before = nx_;
    nx_ = insert_cut(xs_, xs_line_, nx_, kMaxCuts, x, true, 6.0);
    nv += nx_ > before ? 1 : 0;
  }
  const std::size_t nlh = std::min<std::size_t>(hlines_.size(), 512);
  for (std::size_t i = 0; i < nlh && nh < p_.max_lines; ++i) {
    const double rho = hlines_[i][0], th = hlines_[i][1];
    const double c = std::cos(th), sn = std::sin(th);
    if (std::fabs(sn) < 1e-6) continue;
    const double y = (rho - 0.5 * w * c) / sn;
    if (y <= 1.0 || y >= h - 1.0) continue;
    const int before = ny_;
    ny_ = insert_cut(ys_, ys_line_, ny_, kMaxCuts, y, true, 6.0);
    nh += ny_ > before ? 1 : 0;
  }
  return nv + nh;
}

bool OpeningDetector::detect(const cv::Mat& gray, const Point2* px, const std::uint8_t* inlier, int n, OpeningBox& out) {
  out = OpeningBox{};
  if (gray.empty() || gray.type() != CV_8UC1 || px == nullptr || inlier == nullptr || gray.size() != edges_.size())
    return false;
  const int w = gray.cols, h = gray.rows;
  try {
    cv::Canny(gray, edges_, p_.canny_low, p_.canny_high);
    const double tol = p_.line_angle_tol_rad;
    const int vv = static_cast<int>(p_.min_line_length_frac * h), hv = static_cast<int>(p_.min_line_length_frac * w);
    vlines_.clear();
    hlines_.clear();
    cv::HoughLines(edges_, vlines_, 1.0, CV_PI / 180.0, vv, 0, 0, 0.0, tol);
    scratch_.clear();
    cv::HoughLines(edges_, scratch_, 1.0, CV_PI / 180.0, vv, 0, 0, CV_PI - tol, CV_PI);
    for (std::size_t i = 0; i < scratch_.size() && vlines_.size() < 1024; ++i) vlines_.push_back(scratch_[i]);
    cv::HoughLines(edges_, hlines_, 1.0, CV_PI / 180.0, hv, 0, 0, CV_PI / 2 - tol, CV_PI / 2 + tol);
  } catch (const cv::Exception&) {
    return false;
  }
  collect_cuts(w, h);
  for (int i = 0; i < nx_; ++i) out.n_vertical_lines += xs_line_[i] ? 1 : 0;
  for (int i = 0; i < ny_; ++i) out.n_horizontal_lines += ys_line_[i] ? 1 : 0;
  const int cx = nx_ - 1, cy = ny_ - 1;  // cells
  for (int j = 0; j <= cy; ++j)
    for (int i = 0; i <= cx; ++i) { cin_[j][i] = 0; cout_[j][i] = 0; }
  for (int k = 0; k < n; ++k) {
    const int i = static_cast<int>(std::upper_bound(xs_, xs_ + nx_, px[k].x) - xs_) - 1;
    const int j = static_cast<int>(std::upper_bound(ys_, ys_ + ny_, px[k].y) - ys_) - 1;
    if (i < 0 || i >= cx || j < 0 || j >= cy) continue;
    (inlier[k] ? cin_ : cout_)[j + 1][i + 1] += 1;
  }
  for (int j = 1; j <= cy; ++j)
    for (int i = 1; i <= cx; ++i) {
      cin_[j][i] += cin_[j - 1][i] + cin_[j][i - 1] - cin_[j - 1][i - 1];
      cout_[j][i] += cout_[j - 1][i] + cout_[j][i - 1] - cout_[j - 1][i - 1];
    }
  auto rect = [](int (*s)[kMaxCuts], int i0, int j0, int i1, int j1) {
    return s[j1][i1] - s[j0][i1] - s[j1][i0] + s[j0][i0];
  };
  int best_out = -1;
  double best_area = 0;
  int bi0 = 0, bi1 = 0, bj0 = 0, bj1 = 0;
  const double min_w = p_.min_opening_frac * w, min_h = p_.min_opening_frac * h;
  for (int i0 = 0; i0 < cx; ++i0)
    for (int i1 = i0 + 1; i1 <= cx; ++i1) {
      if (xs_[i1] - xs_[i0] < min_w) continue;
      for (int j0 = 0; j0 < cy; ++j0)
        for (int j1 = j0 + 1; j1 <= cy; ++j1) {
          if (ys_[j1] - ys_[j0] < min_h) continue;
          // A closed box: all four sides are image lines, not the border of the view (the
          // region beyond a wall's edge is off-plane too, but it is not an opening).
          if (p_.require_closed_box && !(xs_line_[i0] && xs_line_[i1] && ys_line_[j0] && ys_line_[j1])) continue;
          if (rect(cin_, i0, j0, i1, j1) > p_.max_inliers_in_opening) break;  // grows with j1
          // Wall on all four sides: the cells just outside each side hold wall inliers. The
          // region past a wall's edge (above it, beside it) is off-plane but not an opening.
          if (p_.require_closed_box &&
              (i0 == 0 || j0 == 0 || i1 >= cx || j1 >= cy || rect(cin_, i0, j0 - 1, i1, j0) == 0 ||
               rect(cin_, i0, j1, i1, j1 + 1) == 0 || rect(cin_, i0 - 1, j0, i0, j1) == 0 ||
               rect(cin_, i1, j0, i1 + 1, j1) == 0))
            continue;
          const int o = rect(cout_, i0, j0, i1, j1);
          const double area = (xs_[i1] - xs_[i0]) * (ys_[j1] - ys_[j0]);
          if (o > best_out || (o == best_out && area > best_area)) {
            best_out = o; best_area = area; bi0 = i0; bi1 = i1; bj0 = j0; bj1 = j1;
          }
        }
    }
  if (best_out < p_.min_opening_outliers) return false;
  out.left_px = xs_[bi0]; out.right_px = xs_[bi1]; out.top_px = ys_[bj0]; out.bottom_px = ys_[bj1];
  out.left_is_line = xs_line_[bi0]; out.right_is_line = xs_line_[bi1];
  out.top_is_line = ys_line_[bj0]; out.bottom_is_line = ys_line_[bj1];
  out.outliers = best_out;
  out.inliers = rect(cin_, bi0, bj0, bi1, bj1);
  return true;
}

}  // namespace vision

// Opening detection for ingress (paper section 3.3): Hough lines (standard transform,
// strongest first) restricted to near-vertical and near-horizontal directions partition a 2D histogram of wall inliers and off-wall
// outliers; the block with the most outliers (at least a threshold) and no inliers is the
// opening. Because the block is bounded by image lines, not by the outliers' bounding box,
// featureless parts of the opening do not shrink it; isolated outliers on the wall surface
// cannot form a block without inliers.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "homography.hpp"
#include "vision_params.hpp"

namespace vision {

struct OpeningBox {
  double left_px = 0, right_px = 0, top_px = 0, bottom_px = 0;
  bool left_is_line = false, right_is_line = false, top_is_line = false, bottom_is_line = false;
  int outliers = 0, inliers = 0;
  int n_vertical_lines = 0, n_horizontal_lines = 0;
};

class OpeningDetector {
 public:
  static constexpr int kMaxCuts = 64;
  bool init(int width, int height, const IngressParams& p);
  // px: current-frame pixel positions; inlier[i] != 0 for features on the wall.
  // True when an opening block is found.
  bool detect(const cv::Mat& gray, const Point2* px, const std::uint8_t* inlier, int n, OpeningBox& out);

 private:
  int collect_cuts(int w, int h);
  IngressParams p_;
  cv::Mat edges_;
  std::vector<cv::Vec2f> vlines_, hlines_, scratch_;  // (rho, theta), strongest first
  double xs_[kMaxCuts], ys_[kMaxCuts];
  bool xs_line_[kMaxCuts], ys_line_[kMaxCuts];
  int nx_ = 0, ny_ = 0;
  int cin_[kMaxCuts][kMaxCuts], cout_[kMaxCuts][kMaxCuts];  // prefix sums (ny+1) x (nx+1)
};

}  // namespace vision

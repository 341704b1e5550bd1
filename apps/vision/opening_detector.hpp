// Opening detection for ingress (paper section 3.3), geometry first: a 2-D grid histogram of
// wall inliers and off-wall outliers; the rectangle of cells with no wall inliers that holds
// the most outliers (at least a threshold), with wall inliers on all four sides, is the
// opening. Empty (featureless) cells inside the opening do not stop the block, so it does not
// shrink to the outliers; isolated outliers on the wall surface cannot form a block without
// inliers. Each edge is then placed in the gap between the outermost outliers and the nearest
// wall inliers, snapped to the strongest straight intensity step along that side (the wall's
// edge), not to the image's strongest lines (on a textured wall those are texture).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "camera_geometry.hpp"
#include "homography.hpp"
#include "vision_params.hpp"

namespace vision {

// Everything seen through an opening is behind the wall. Triangulates the pairs with mask[i]
// (normalised coordinates x1 in the reference camera, x2 in the current one) under the known
// metric motion X2 = R X1 + T, and compares each depth with the wall plane's along the same
// ray of camera 2; depths within depth_tol_frac of the wall's are undecided. True when at
// least min_behind_frac of the decided points are behind the wall (and one is).
bool opening_behind_plane(const Point2* x1, const Point2* x2, const std::uint8_t* mask, int n, const Eigen::Matrix3d& R,
                          const Eigen::Vector3d& T, const CamPlane& wall, double depth_tol_frac, double min_behind_frac,
                          int* behind_out = nullptr, int* front_out = nullptr);

// The camera's roll about its optical axis against the vertical, rad: the angle of world up's
// image at the principal point, clockwise (towards +x) from the image's up. 0 when the camera
// looks straight up or down. OpeningDetector::set_roll takes it.
double camera_roll_rad(const VehiclePose& pose, const CameraModel& cam);

struct OpeningBox {
  double left_px = 0, right_px = 0, top_px = 0, bottom_px = 0;
  bool left_is_line = false, right_is_line = false, top_is_line = false, bottom_is_line = false;
  int outliers = 0, inliers = 0;
  int n_vertical_lines = 0, n_horizontal_lines = 0;  // sides snapped to an intensity step
  // The box's pixels are the image turned upright by this roll about (roll_cx_px, roll_cy_px)
  // (0: image pixels). See OpeningDetector::set_roll.
  double roll_rad = 0, roll_cx_px = 0, roll_cy_px = 0;
};

class OpeningDetector {
 public:
  static constexpr int kMaxCuts = 64;
  // max_points: most features detect() is given (its derotated copies are taken here).
  bool init(int width, int height, const IngressParams& p, int max_points = 2048);
  // px: current-frame pixel positions; inlier[i] != 0 for features on the wall.
  // True when an opening block is found.
  bool detect(const cv::Mat& gray, const Point2* px, const std::uint8_t* inlier, int n, OpeningBox& out);
  // Optional, per detect(): the reference image and the wall's homography current -> reference
  // (pixels). With it each edge is placed where the wall's motion stops explaining the image
  // (the depth step), before the intensity snap. Null ref: intensity steps only.
  void set_wall_motion(const cv::Mat* ref_gray, const Eigen::Matrix3d& cur_to_ref_px) {
    ref_ = ref_gray;
    h_cr_ = cur_to_ref_px;
  }
  // Optional, per detect(): the camera's roll about its axis against the vertical, rad (the
  // image of world up, clockwise from the image's up), about the principal point (cx, cy).
  // A quadrotor rolls 10-17 degrees when it starts or stops a sideways leg: the opening's
  // sides are then slanted in the image, each row meets them at another column, and the
  // edge profiles (summed along the side) smear outwards (a wide reading, +20..+70 mm on a
  // 60 cm opening at 1.5 m). Beyond kMinRollRad the image and the features are turned
  // upright first; the box is then in upright pixels (to_image maps back).
  void set_roll(double roll_rad, double cx, double cy) {
    roll_rad_ = roll_rad;
    roll_cx_ = cx;
    roll_cy_ = cy;
  }
  static constexpr double kMinRollRad = 0.0087;  // 0.5 deg: a 200 px side slants < 2 px
  // Upright (box) pixel -> image pixel of the last detect(); identity when it was not turned.
  void to_image(double u, double v, double& x, double& y) const;
  // Image pixel inside the last detect()'s box (upright pixels).
  bool in_box(const OpeningBox& b, const Point2& px) const;
  bool upright_used() const { return turned_; }
 private:
  static constexpr int kSideReachCells = 4;  // wall inliers this many cells out close a side
  static constexpr int kMaxOpenSides = 1;    // sides without wall features (edge from the depth step)
  static constexpr int kMaxProfile = 2048;  // widest gap searched for an edge, px (a 1280 px image's opening)
  static constexpr int kChunkPx = 8;       // gradient summed signed over this many px along a side
  static constexpr double kNarrowGapPx = 6.0;
  static constexpr int kDepthSnapPx = 3;  // intensity snap window around the depth step
  static constexpr double kFirstStepFrac = 0.8;  // first step from the wall this strong vs the gap's peak
  // Strongest straight step between a and b (across), summed over s0..s1 (along the side);
  // pos gets its sub-pixel position (or the gap's middle). True when the edge is measured.
  // wall_at_a: the wall (inlier) side of the gap is at a.
  // at_depth_step: the edge was placed at the wall-motion depth step (not intensity alone).
  // use_depth_step: try the wall-motion depth step (else intensity steps only).
  // wall_beside: wall features lie beside the side: look for the wall band first (wall_band).
  // Without them the band is taken when its wall run has kMinOpenSideWallRows rows, and the
  // side then counts as measured (at_depth_step): the wall's motion placed it.
  bool snap_edge(const cv::Mat& g, bool vertical, bool wall_at_a, bool use_depth_step, bool wall_beside, double a, double b, double s0,
                 double s1, double& pos, bool& at_depth_step) const;
  // The wall's image motion runs along this side (a horizontal edge under a sideways sweep):
  // the room behind it then slides along the edge too, its residual shows only where it has
  // texture across the edge (a crate top, a line of print), and the "depth step" lands there.
  bool motion_along_side(bool vertical, double across, double along) const;
  static constexpr double kAlongMotionRatio = 2.0;
  // A side with wall features beside it: the part of the gap [lo, hi] where the edge can be. Rows (columns) next to the wall whose own texture the wall's motion
  // explains are wall; the first row from the wall side whose texture it does not explain is the
  // room. The edge lies between the last such wall row and that room row; steps past the room
  // row (a crate's top, a line of print behind the opening) are not the edge. Residuals are
  // per row, averaged over t0..t1. c0/c1: the band, offsets from lo; false: no room row found.
  // wall_rows: the rows of the wall run that starts at the gap's wall end.
  bool wall_band(const cv::Mat& g, bool vertical, bool wall_at_a, int lo, int hi, int t0, int t1, int& c0, int& c1,
                 int& wall_rows) const;
  static constexpr int kMinOpenSideWallRows = 6;  // wall rows a side without wall features needs for its band
  static constexpr double kWallExplainedFrac = 0.25;  // wall row: residual under the wall's motion <= this x its texture
  static constexpr double kRoomUnexplainedFrac = 0.4;  // room row: residual under the wall's motion >= this x its texture
  // Per row (column) of the gap lo..hi, over t0..t1: mean |current - reference| with the
  // reference warped by the wall's motion (residual_), and the row's own texture along that
  // motion, |current - current shifted by half the motion| (still_). False without a reference.
  bool row_residuals(const cv::Mat& g, bool vertical, int lo, int hi, int t0, int t1) const;
  // Column (or row) of the gap where the wall-motion residual jumps; false when no clear jump.
  bool depth_step(const cv::Mat& g, bool vertical, bool wall_at_a, int lo, int hi, int t0, int t1, int& at) const;
  bool detect_upright(const cv::Mat& gray, const Point2* px, const std::uint8_t* inlier, int n, OpeningBox& out);
  // The image turned upright into up_ and the features into upx_ (kMinRollRad < |roll|).
  bool turn_upright(const cv::Mat& gray, const Point2* px, int n);
  void to_upright(double x, double y, double& u, double& v) const;
  IngressParams p_;
  double roll_rad_ = 0, roll_cx_ = 0, roll_cy_ = 0, roll_c_ = 1, roll_s_ = 0;
  bool turned_ = false;
  cv::Mat up_;
  std::vector<Point2> upx_;
  const cv::Mat* ref_ = nullptr;
  Eigen::Matrix3d h_cr_ = Eigen::Matrix3d::Identity();
  int width_ = 0, height_ = 0;
  int cin_[kMaxCuts][kMaxCuts], cout_[kMaxCuts][kMaxCuts];  // prefix sums (gy+1) x (gx+1)
  mutable double profile_[kMaxProfile], residual_[kMaxProfile + 1], still_[kMaxProfile + 1];
  mutable bool seen_[kMaxProfile + 1];  // the row's pixels warp into the reference (residual_ is measured)
};

}  // namespace vision

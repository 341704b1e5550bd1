// The two-view problem's common part (paper section 3.2): the correspondences of one pair of
// frames, the dominant plane (floor or wall) and the second plane fitted on them by RANSAC,
// their sub-pixel refinement, and the decomposition that agrees with the pose source. The
// landing and ingress solvers build on it; the diagnostic image draws it.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "camera_geometry.hpp"
#include "homography.hpp"
#include "matcher.hpp"
#include "plane_motion.hpp"
#include "tracking.hpp"
#include "vision_params.hpp"
#include "vision_result.hpp"

namespace vision {

// Correspondences of the pair being solved, index i the same in every array, and what the
// solve found about them. Taken at start-up; rewritten by every solve.
struct Correspondences {
  int n = 0;                         // pairs in use
  std::vector<Point2> x1, x2;        // normalised coordinates, reference / current frame
  std::vector<Point2> px1, px2;      // pixels, reference / current frame
  std::vector<std::uint8_t> in1;     // on plane 1: the floor (landing) or the wall (ingress)
  std::vector<std::uint8_t> in2;     // on plane 2: the platform top, or inside the opening
  Eigen::Matrix3d h1 = Eigen::Matrix3d::Identity();  // plane 1 homography, normalised, ref -> cur
  Eigen::Matrix3d h2 = Eigen::Matrix3d::Identity();  // plane 2 homography (landing)
  bool h2_valid = false;
  // The last solve as the diagnostic image shows it: pairs to draw (0: the solve stopped
  // before its planes were known) and the aim point in the current frame (u, v, 1).
  int n_drawn = 0;
  Eigen::Vector3d aim_px = Eigen::Vector3d::Zero();

  void allocate(int max_pairs);
  // Fills the pairs from matches (a: indices in ref's features, b: in cur's). Returns n.
  int build(const TrackedFrame& ref, const TrackedFrame& cur, const Match* matches, int nm, const CameraModel& cam);
};

class PlaneFitter {
 public:
  bool init(const VisionParams& p);
  // Plane 1: the dominant plane over all pairs (c.h1, c.in1; c.in2 cleared). False with
  // r.reason when RANSAC fails or the support is below the landing limits.
  bool fit_first_plane(Correspondences& c, VisionResult& r);
  // Plane 2 among the pairs off plane 1 (c.h2, c.in2). False with r.reason = kNoPlatform.
  bool fit_second_plane(Correspondences& c, VisionResult& r);
  // Re-aligns the current-frame end of each pair on the plane (mask) under its homography Hn.
  void refine_plane(const cv::Mat& ref_gray, const cv::Mat& cur_gray, const Eigen::Matrix3d& Hn,
                    const std::uint8_t* mask, Correspondences& c) const;
  // The decomposition of H (pairs with mask) that agrees with the pose source's motion
  // between the two frames; Hn is H normalised. False with r.reason when there is none.
  bool choose_motion(const TrackedFrame& ref, const TrackedFrame& cur, const Eigen::Matrix3d& H,
                     const std::uint8_t* mask, const Correspondences& c, PlaneMotion& out, Eigen::Matrix3d& Hn,
                     VisionResult& r) const;

 private:
  VisionParams p_;
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  HomographyRansac ransac_;
  std::vector<Point2> sub1_, sub2_;   // pairs off plane 1
  std::vector<std::int32_t> sub_idx_;
  std::vector<std::uint8_t> sub_in_;
};

}  // namespace vision

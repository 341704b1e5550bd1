// Ingress solve (paper section 3.3): from a pair seen by the forward camera, the wall (the
// nearer of the two strongest planes), the opening in it (opening_detector.hpp), a check that
// what is seen through it lies behind the wall, and the opening's centre and edges on the wall
// in the world. No bus inside; buffers taken in init().
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "camera_geometry.hpp"
#include "opening_detector.hpp"
#include "plane_fit.hpp"
#include "tracking.hpp"
#include "vision_params.hpp"
#include "vision_result.hpp"

namespace vision {

class IngressSolver {
 public:
  bool init(const VisionParams& p);
  // c holds the pair's correspondences with plane 1 fitted; gray is the current frame.
  // Fills r's waypoint (the opening's centre), edges, size and quality; false with r.reason.
  bool solve(const TrackedFrame& ref, const TrackedFrame& cur, const cv::Mat& gray, PlaneFitter& fit,
             Correspondences& c, VisionResult& r);

 private:
  // Makes plane 1 (c.h1, c.in1) the nearer of the two strongest planes (the wall).
  void choose_wall_plane(const TrackedFrame& ref, const TrackedFrame& cur, PlaneFitter& fit, Correspondences& c,
                         VisionResult& r) const;
  // Mean depth (m, along camera 2's axis) of a plane's features under the pose-consistent
  // decomposition; -1 if none.
  double plane_depth_m(const TrackedFrame& ref, const TrackedFrame& cur, const PlaneFitter& fit,
                       const Eigen::Matrix3d& H, const std::uint8_t* mask, const Correspondences& c,
                       double baseline_m) const;
  static constexpr double kNearerPlaneFrac = 0.9;  // second plane must be this much nearer to be the wall
  // Everything seen through an opening is behind the wall. Triangulates the opening features
  // (c.in2) with the pose's relative motion and compares each depth with the wall plane's
  // along the same ray. False when most of them are not behind it: the "wall" is then a plane
  // behind the real wall (a richly textured room seen through a large opening in a sparsely
  // textured wall) and the "opening" is whatever stands in front of it.
  bool opening_behind_wall(const TrackedFrame& ref, const TrackedFrame& cur, const CamPlane& wall_c,
                           const Correspondences& c) const;
  static constexpr double kDepthOrderFrac = 0.05;  // depths within 5 % of the wall's are undecided
  static constexpr double kMinBehindFrac = 0.6;    // of the decided opening features

  VisionParams p_;
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  OpeningDetector opening_;
};

}  // namespace vision

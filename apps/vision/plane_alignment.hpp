// Two planes under one camera motion: the joint alignment of the floor's and the platform's
// homographies, and the search for a plane parallel to a known one (the platform top above the
// floor, or the floor below a dominant top). Conventions: plane_motion.hpp.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "homography.hpp"
#include "plane_motion.hpp"

namespace vision {

// Two planes seen under one camera motion: H_k = R + tau m_k^T with |tau| = 1.
struct TwoPlaneMotion {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d tau = Eigen::Vector3d::UnitX();  // unit translation direction (camera 2 frame)
  Eigen::Vector3d m1 = Eigen::Vector3d::Zero();    // N1 |T| / d1
  Eigen::Vector3d m2 = Eigen::Vector3d::Zero();    // N2 |T| / d2
  double rms_before = 0, rms_after = 0;            // normalised-coordinate residuals
  int iterations = 0;
};

// Joint maximum-likelihood alignment of the two homographies: one R and one translation
// direction, two plane vectors, Levenberg-Marquardt on the transfer errors of both inlier
// sets (this enforces the common epipole the epipolar-constraint alignment relies on).
// Inputs are normalised coordinates. Bounded iterations, no heap. parallel: the second plane
// is constrained parallel to the first (a rooftop above the floor), one parameter instead of 3.
bool align_two_planes(const Point2* x1, const Point2* x2, const std::uint8_t* in_a, const std::uint8_t* in_b, int n,
                      const PlaneMotion& init_a, const Eigen::Matrix3d& Hn_b, bool parallel, TwoPlaneMotion& out);

// One-parameter search for a plane parallel to plane 1 under the known motion: x2 ~ (R + tau
// alpha m1^T) x1, alpha = d1/d2. Every candidate point proposes alpha (exhaustive, bounded by
// n^2); the alpha with most support within thr wins and is re-fit on its inliers. Points with
// skip[i] != 0 are ignored. Returns the inlier count, writes mask.
int fit_parallel_plane(const Point2* x1, const Point2* x2, const std::uint8_t* skip, int n, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& tau, const Eigen::Vector3d& m1, double thr, double& alpha,
                       std::uint8_t* mask);
// Same search over alpha in (alpha_min, alpha_max]: alpha < 1 finds a plane farther than plane
// 1 (the floor, when the platform top was the dominant plane of the view).
int fit_parallel_plane(const Point2* x1, const Point2* x2, const std::uint8_t* skip, int n, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& tau, const Eigen::Vector3d& m1, double thr, double alpha_min,
                       double alpha_max, double& alpha, std::uint8_t* mask);

}  // namespace vision

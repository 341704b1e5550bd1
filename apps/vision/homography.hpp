// RANSAC homography with preallocated buffers and a seeded RNG, followed by least-squares
// refinement (normalised DLT, then Gauss-Newton on the transfer error) over the inliers.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vision_params.hpp"

namespace vision {

struct Point2 {
  double x = 0, y = 0;
};

enum class HomographyStatus : std::uint8_t { kOk = 0, kTooFewPoints, kNoConsensus, kDegenerate };
const char* to_string(HomographyStatus s);

class HomographyRansac {
 public:
  bool init(int max_points, const RansacParams& p);
  // Estimates x2 ~ H x1 on n correspondences. threshold in the points' units. inlier[i] is set
  // to 1 for inliers. The RNG is re-seeded on every call so results are reproducible.
  HomographyStatus estimate(const Point2* x1, const Point2* x2, int n, double threshold, Eigen::Matrix3d& H,
                            std::uint8_t* inlier, int& n_inliers);
  int iterations_last() const { return iters_last_; }

 private:
  std::uint32_t next();
  int count_inliers(const Eigen::Matrix3d& Hn, int n, double thr2, std::uint8_t* mask) const;
  bool refine(int n, const std::uint8_t* mask, Eigen::Matrix3d& Hn) const;

  RansacParams p_;
  int max_ = 0;
  std::uint32_t rng_ = 1;
  int iters_last_ = 0;
  std::vector<Point2> n1_, n2_;      // Hartley-normalised copies
  std::vector<std::uint8_t> mask_;   // scratch
};

// Minimal 4-point solve (x2 ~ H x1). False if the sample is degenerate.
bool homography_from_4(const Point2* a, const Point2* b, Eigen::Matrix3d& H);
// Normalised DLT over the points with mask[i] != 0 (mask may be null: all points).
bool homography_dlt(const Point2* x1, const Point2* x2, int n, const std::uint8_t* mask, Eigen::Matrix3d& H);
// Transfer x -> H x (dehomogenised). False if the point maps to infinity.
bool apply_h(const Eigen::Matrix3d& H, const Point2& x, Point2& out);

}  // namespace vision

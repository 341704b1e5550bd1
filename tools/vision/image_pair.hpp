// Dominant-plane homography between two real images (vision_tool homography, tests).
//
// Not flight code: any image size is accepted. Images larger than max_side_px are reduced
// (area averaging) before detection and the homography is scaled back to full resolution,
// so multi-megapixel photographs work and the detector's fixed buffers stay small. After
// the first RANSAC fit the features are matched again under the homography's prediction
// (a small spatial gate instead of the whole image): wide-baseline pairs, where the upright
// descriptor finds few unambiguous matches, gain inliers spread over the plane, and a
// second fit on them is kept only if it has more support.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "homography.hpp"
#include "vision_params.hpp"

namespace vision {

struct PairOptions {
  double threshold_px = 1.5;       // RANSAC threshold at full resolution
  DetectorKind detector = DetectorKind::kCenSurE;
  int max_features = 1000;
  int max_side_px = 1280;          // larger images are reduced to this longest side
  bool guided = true;              // second matching pass under the first homography
  float guide_radius_px = 8.0f;    // gate of the guided pass, at the reduced resolution
  int min_inliers = 15;            // fewer: no homography (chance consensus), status no_consensus
};

struct PairResult {
  HomographyStatus status = HomographyStatus::kTooFewPoints;
  std::string error;               // non-empty: images unusable (unreadable, too small...)
  std::string detector_name;
  int features_a = 0, features_b = 0, matches = 0, inliers = 0;
  int guided_matches = 0, guided_inliers = 0;  // second pass (0 if not run or not kept)
  bool guided_used = false;
  double scale = 1.0;              // reduced / full resolution
  double inlier_rms_px = 0;        // full resolution
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();  // b ~ H a, full-resolution pixels
  std::vector<Point2> in_a, in_b;  // inlier positions, full resolution
};

// a, b: 8-bit grey images of one plane (any sizes >= 64 x 64 after reduction).
PairResult plane_homography(const cv::Mat& a, const cv::Mat& b, const PairOptions& o);

}  // namespace vision

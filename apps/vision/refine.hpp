// Sub-pixel correspondence refinement: once a plane's homography is known, each of its
// inlier correspondences is re-aligned by a Lucas-Kanade fit of an 11x11 patch of the first
// image, warped by the homography's local affine map, on the second image (translation
// only, gain and offset removed by patch normalisation). Blob detector positions move with
// scale and perspective; this puts both ends of a match on the same surface point, which is
// what the homography and the plane depth need. Fixed-size buffers, no heap.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "homography.hpp"

namespace vision {

// H_px: pixel-coordinate homography (x2 ~ H x1). Refines p2 in place. False (p2 untouched)
// when the patch leaves the image, is textureless or the fit does not converge.
bool refine_correspondence(const cv::Mat& img1, const cv::Mat& img2, const Eigen::Matrix3d& H_px, const Point2& p1,
                           Point2& p2);

}  // namespace vision

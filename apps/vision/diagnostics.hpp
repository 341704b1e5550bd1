// Diagnostic images of the last solve: its features by plane and its aim point drawn over the
// current frame, for the ground (VISION.DIAG, paper figure 5) and for evaluation tools.
// Both draw into a caller's preallocated image; no heap beyond OpenCV's drawing.
#pragma once

#include <opencv2/core.hpp>

#include "plane_fit.hpp"

namespace vision {

// Colour: plane 1 green, plane 2 red, other pairs blue, the aim point a yellow cross. bgr must
// be gray's size, CV_8UC3. False for a mismatched image or a drawing error.
bool draw_solve_bgr(const Correspondences& c, const cv::Mat& gray, cv::Mat& bgr);
// Grey (the downlink): plane 1 white circles, plane 2 black squares, other pairs small grey
// crosses, the aim point a large white cross. out must be gray's size, CV_8UC1.
bool draw_solve_gray(const Correspondences& c, const cv::Mat& gray, cv::Mat& out);

}  // namespace vision

#include "diagnostics.hpp"

#include <opencv2/imgproc.hpp>

namespace vision {

bool draw_solve_bgr(const Correspondences& c, const cv::Mat& gray, cv::Mat& bgr) {
  if (gray.empty() || bgr.empty() || bgr.type() != CV_8UC3 || bgr.size() != gray.size()) return false;
  try {
    cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
    for (int i = 0; i < c.n_drawn; ++i) {
      const cv::Scalar col = c.in1[i] ? cv::Scalar(0, 200, 0) : (c.in2[i] ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 80, 0));
      cv::circle(bgr, cv::Point(static_cast<int>(c.px2[i].x), static_cast<int>(c.px2[i].y)), 3, col, 1);
    }
    if (c.n_drawn > 0) {
      const cv::Point a(static_cast<int>(c.aim_px.x()), static_cast<int>(c.aim_px.y()));
      cv::drawMarker(bgr, a, cv::Scalar(0, 255, 255), cv::MARKER_CROSS, 21, 2);
    }
  } catch (const cv::Exception&) {
    return false;
  }
  return true;
}

bool draw_solve_gray(const Correspondences& c, const cv::Mat& gray, cv::Mat& out) {
  if (gray.empty() || out.empty() || out.type() != CV_8UC1 || out.size() != gray.size()) return false;
  try {
    gray.copyTo(out);
    for (int i = 0; i < c.n_drawn; ++i) {
      const cv::Point p(static_cast<int>(c.px2[i].x), static_cast<int>(c.px2[i].y));
      if (c.in1[i]) cv::circle(out, p, 3, cv::Scalar(255), 1);
      else if (c.in2[i]) cv::rectangle(out, p - cv::Point(3, 3), p + cv::Point(3, 3), cv::Scalar(0), cv::FILLED);
      else cv::drawMarker(out, p, cv::Scalar(128), cv::MARKER_TILTED_CROSS, 5, 1);
    }
    if (c.n_drawn > 0) {
      const cv::Point a(static_cast<int>(c.aim_px.x()), static_cast<int>(c.aim_px.y()));
      cv::drawMarker(out, a, cv::Scalar(255), cv::MARKER_CROSS, 25, 3);
    }
  } catch (const cv::Exception&) {
    return false;
  }
  return true;
}

}  // namespace vision

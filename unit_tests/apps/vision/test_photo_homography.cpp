// Real photographs from opencv-doc, warped by known homographies with noise, blur and a
// brightness change: the estimated homography must transfer the image corners to within
// 0.5 px of where the true homography puts them.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "features.hpp"
#include "homography.hpp"
#include "matcher.hpp"

namespace {

const char* kDataDir = "/usr/share/doc/opencv-doc/examples/data/";

cv::Mat load_640x480(const std::string& name) {
  cv::Mat img = cv::imread(std::string(kDataDir) + name, cv::IMREAD_GRAYSCALE);
  if (img.empty()) return img;
  cv::Mat out;
  cv::resize(img, out, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
  return out;
}

// Degrades a warped copy the way a real camera would: blur, gain/offset, sensor noise.
cv::Mat warp_degrade(const cv::Mat& src, const cv::Matx33d& H, double gain, double offset, double noise_sigma,
                     unsigned seed) {
  cv::Mat warped, blurred, out;
  cv::warpPerspective(src, warped, H, src.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  cv::GaussianBlur(warped, blurred, cv::Size(3, 3), 0.8);
  cv::Mat f;
  blurred.convertTo(f, CV_32F, gain, offset);
  cv::Mat noise(f.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_sigma);
  f += noise;
  f.convertTo(out, CV_8U);
  return out;
}

struct PairResult {
  int matches = 0;
  int inliers = 0;
  double max_corner_err_px = 1e9;
};

PairResult run_pair(const cv::Mat& a, const cv::Mat& b, const cv::Matx33d& Htrue) {
  vision::VisionParams p;
  vision::FeatureExtractor fx;
  PairResult r;
  if (!fx.init(p)) return r;
  std::vector<vision::Feature> fa(1000), fb(1000);
  const int na = fx.extract(a, fa.data(), 1000);
  const int nb = fx.extract(b, fb.data(), 1000);
  vision::Matcher m;
  if (!m.init(1000, p.matcher)) return r;
  std::vector<vision::Match> mt(1000);
  r.matches = m.match(fa.data(), na, fb.data(), nb, 0.f, mt.data(), 1000);
  std::vector<vision::Point2> x1(r.matches), x2(r.matches);
  for (int i = 0; i < r.matches; ++i) {
    x1[i] = {fa[mt[i].a].x, fa[mt[i].a].y};
    x2[i] = {fb[mt[i].b].x, fb[mt[i].b].y};
  }
  vision::HomographyRansac rs;
  if (!rs.init(1000, p.ransac)) return r;
  std::vector<std::uint8_t> in(1000);
  Eigen::Matrix3d H;
  if (rs.estimate(x1.data(), x2.data(), r.matches, p.ransac.threshold_px, H, in.data(), r.inliers) !=
      vision::HomographyStatus::kOk)
    return r;
  r.max_corner_err_px = 0;
  const double cs[4][2] = {{0, 0}, {639, 0}, {639, 479}, {0, 479}};
  for (const auto& c : cs) {
    const cv::Vec3d t = Htrue * cv::Vec3d(c[0], c[1], 1.0);
    vision::Point2 e;
    if (!vision::apply_h(H, {c[0], c[1]}, e)) return r;
    r.max_corner_err_px = std::max(r.max_corner_err_px, std::hypot(e.x - t[0] / t[2], e.y - t[1] / t[2]));
  }
  return r;
}

cv::Matx33d test_homography(int k) {
  // Perspective views of the kind a camera 1-2 m above a plane sees between two frames.
  const double ang = 0.08 * (k % 3 - 1);
  const double c = std::cos(ang), s = std::sin(ang);
  const double sc = 1.0 + 0.06 * ((k % 2) ? 1 : -1);
  cv::Matx33d R(c * sc, -s * sc, 0, s * sc, c * sc, 0, 0, 0, 1);
  cv::Matx33d P(1, 0, 0, 0, 1, 0, 2.0e-4 * (k % 2 ? 1 : -1), 1.5e-4, 1);
  cv::Matx33d T0(1, 0, -320, 0, 1, -240, 0, 0, 1), T1(1, 0, 320 + 12.0 * k, 0, 1, 240 - 9.0 * k, 0, 0, 1);
  return T1 * P * R * T0;
}

}  // namespace

TEST_GROUP(VisionPhotoHomography){};

TEST(VisionPhotoHomography, WarpedPhotographsTransferCornersBelowHalfPixel) {
  const char* names[] = {"graf1.png", "box_in_scene.png", "aero1.jpg", "baboon.jpg", "building.jpg"};
  int k = 0;
  for (const char* name : names) {
    const cv::Mat a = load_640x480(name);
    CHECK_TEXT(!a.empty(), name);
    const cv::Matx33d H = test_homography(k);
    const cv::Mat b = warp_degrade(a, H, 0.8, 25.0, 2.0, 100u + k);
    const PairResult r = run_pair(a, b, H);
    std::string msg = std::string(name) + " matches=" + std::to_string(r.matches) + " inliers=" +
                      std::to_string(r.inliers) + " err=" + std::to_string(r.max_corner_err_px);
    CHECK_TEXT(r.inliers >= 40, msg.c_str());
    CHECK_TEXT(r.max_corner_err_px < 0.5, msg.c_str());
    ++k;
  }
}

TEST(VisionPhotoHomography, UnrelatedPhotographsGiveNoGoodHomography) {
  const cv::Mat a = load_640x480("graf1.png");
  const cv::Mat b = load_640x480("baboon.jpg");
  const PairResult r = run_pair(a, b, cv::Matx33d::eye());
  // Chance matches between unrelated images must not form a large consensus.
  CHECK(r.inliers < 15);
}

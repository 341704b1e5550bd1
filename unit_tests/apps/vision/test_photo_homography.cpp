// Real photographs from opencv-doc, warped by known homographies with noise, blur and a
// brightness change: the estimated homography must transfer the image corners to within
// 0.5 px of where the true homography puts them.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "features.hpp"
#include "homography.hpp"
#include "image_pair.hpp"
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

// Real image pairs of one plane (not synthetic warps): plane_homography, as vision_tool uses it.
namespace {

double max_corner_err(const Eigen::Matrix3d& H, const cv::Matx33d& G, int w, int h, double scale_b_over_a = 1.0) {
  double worst = 0;
  const double cs[4][2] = {{0, 0}, {w - 1.0, 0}, {w - 1.0, h - 1.0}, {0, h - 1.0}};
  for (const auto& c : cs) {
    const cv::Vec3d t = G * cv::Vec3d(c[0], c[1], 1.0);
    vision::Point2 e;
    if (!vision::apply_h(H, {c[0], c[1]}, e)) return 1e9;
    worst = std::max(worst, std::hypot(e.x / scale_b_over_a - t[0] / t[2], e.y / scale_b_over_a - t[1] / t[2]));
  }
  return worst;
}

cv::Matx33d graffiti_truth() {
  cv::Matx33d G = cv::Matx33d::eye();
  cv::FileStorage fs(std::string(kDataDir) + "H1to3p.xml", cv::FileStorage::READ);
  if (fs.isOpened()) fs["H13"] >> G;
  return G;
}

}  // namespace

TEST_GROUP(VisionRealPair){};

TEST(VisionRealPair, GraffitiOneToThreeMatchesPublishedHomography) {
  // graf1 -> graf3: a painted wall seen about 40 degrees apart; H1to3p.xml is the published
  // ground truth (itself good to about a pixel). The guided second pass is what brings the
  // far corners in: one pass alone left them over 10 px off with 30 inliers.
  const cv::Mat a = cv::imread(std::string(kDataDir) + "graf1.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat b = cv::imread(std::string(kDataDir) + "graf3.png", cv::IMREAD_GRAYSCALE);
  CHECK(!a.empty() && !b.empty());
  const cv::Matx33d G = graffiti_truth();
  CHECK(std::fabs(G(0, 0) - 1.0) > 0.1);  // the file was read
  vision::PairOptions o;
  const vision::PairResult guided = vision::plane_homography(a, b, o);
  o.guided = false;
  const vision::PairResult single = vision::plane_homography(a, b, o);
  CHECK_EQUAL(static_cast<int>(vision::HomographyStatus::kOk), static_cast<int>(guided.status));
  CHECK(guided.guided_used);
  CHECK(guided.inliers >= 60);
  CHECK(guided.inliers > 2 * single.inliers);
  const double err = max_corner_err(guided.H, G, a.cols, a.rows);
  CHECK_TEXT(err < 3.0, std::to_string(err).c_str());
  CHECK(err < max_corner_err(single.H, G, a.cols, a.rows));
}

TEST(VisionRealPair, LargePhotographsAreReducedAndTheHomographyScaledBack) {
  // A 3200 x 2560 copy of graf3 (what a phone camera gives): the result must be the same
  // plane mapping expressed in the large image's pixels.
  const cv::Mat a = cv::imread(std::string(kDataDir) + "graf1.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat b0 = cv::imread(std::string(kDataDir) + "graf3.png", cv::IMREAD_GRAYSCALE);
  CHECK(!a.empty() && !b0.empty());
  cv::Mat b;
  cv::resize(b0, b, cv::Size(), 4.0, 4.0, cv::INTER_CUBIC);
  vision::PairOptions o;
  o.max_side_px = 800;
  const vision::PairResult r = vision::plane_homography(a, b, o);
  CHECK_EQUAL(static_cast<int>(vision::HomographyStatus::kOk), static_cast<int>(r.status));
  DOUBLES_EQUAL(0.25, r.scale, 1e-9);
  const double err = max_corner_err(r.H, graffiti_truth(), a.cols, a.rows, 4.0);
  CHECK_TEXT(err < 3.0, std::to_string(err).c_str());
}

TEST(VisionRealPair, RotatedAerialPairIsRefusedNotGuessed) {
  // aero1 -> aero3 is rotated further than the upright descriptor tolerates: the answer
  // must be "no homography", never a wild one from a chance consensus of a few matches.
  const cv::Mat a = cv::imread(std::string(kDataDir) + "aero1.jpg", cv::IMREAD_GRAYSCALE);
  const cv::Mat b = cv::imread(std::string(kDataDir) + "aero3.jpg", cv::IMREAD_GRAYSCALE);
  CHECK(!a.empty() && !b.empty());
  const vision::PairResult r = vision::plane_homography(a, b, vision::PairOptions{});
  CHECK(r.status != vision::HomographyStatus::kOk);
}

TEST(VisionRealPair, UnusableImagesGiveAnErrorNotACrash) {
  const cv::Mat tiny(20, 20, CV_8UC1, cv::Scalar(128));
  const cv::Mat colour(480, 640, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(90));
  vision::PairResult r = vision::plane_homography(tiny, tiny, vision::PairOptions{});
  CHECK(!r.error.empty());
  r = vision::plane_homography(colour, colour, vision::PairOptions{});
  CHECK(!r.error.empty());
  r = vision::plane_homography(cv::Mat(), flat, vision::PairOptions{});
  CHECK(!r.error.empty());
  r = vision::plane_homography(flat, flat, vision::PairOptions{});  // no texture: no features
  CHECK(r.error.empty());
  CHECK(r.status != vision::HomographyStatus::kOk);
}

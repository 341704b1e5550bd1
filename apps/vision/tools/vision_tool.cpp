// vision_tool homography A.png B.png [--threshold PX] [--detector censure|orb|fast]
// Prints the dominant-plane homography (B ~ H A, pixels) and its inliers as JSON.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "features.hpp"
#include "homography.hpp"
#include "matcher.hpp"

namespace {

int run_homography(const std::string& a_path, const std::string& b_path, double thr, const std::string& det,
                   int max_features, bool list_inliers) {
  cv::Mat a = cv::imread(a_path, cv::IMREAD_GRAYSCALE), b = cv::imread(b_path, cv::IMREAD_GRAYSCALE);
  if (a.empty() || b.empty()) {
    std::fprintf(stderr, "vision_tool: cannot read %s\n", a.empty() ? a_path.c_str() : b_path.c_str());
    return 2;
  }
  vision::VisionParams p;
  p.detector.max_features = max_features;
  p.detector.kind = det == "orb" ? vision::DetectorKind::kOrb : det == "fast" ? vision::DetectorKind::kFast
                                                                             : vision::DetectorKind::kCenSurE;
  p.camera.width = std::max(a.cols, b.cols);
  p.camera.height = std::max(a.rows, b.rows);
  vision::FeatureExtractor fx;
  vision::Matcher m;
  vision::HomographyRansac rs;
  if (!fx.init(p) || !m.init(max_features, p.matcher) || !rs.init(max_features, p.ransac)) {
    std::fprintf(stderr, "vision_tool: init failed (image too small or bad parameters)\n");
    return 2;
  }
  std::vector<vision::Feature> fa(max_features), fb(max_features);
  const int na = fx.extract(a, fa.data(), max_features);
  const int nb = fx.extract(b, fb.data(), max_features);
  std::vector<vision::Match> mt(max_features);
  const int nm = m.match(fa.data(), na, fb.data(), nb, 0.f, mt.data(), max_features);
  std::vector<vision::Point2> x1(nm), x2(nm);
  for (int i = 0; i < nm; ++i) {
    x1[i] = {fa[mt[i].a].x, fa[mt[i].a].y};
    x2[i] = {fb[mt[i].b].x, fb[mt[i].b].y};
  }
  std::vector<std::uint8_t> in(static_cast<std::size_t>(std::max(nm, 1)));
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  int ni = 0;
  const vision::HomographyStatus st = rs.estimate(x1.data(), x2.data(), nm, thr, H, in.data(), ni);
  double rms = 0;
  for (int i = 0; i < nm; ++i) {
    if (!in[i]) continue;
    vision::Point2 q;
    if (vision::apply_h(H, x1[i], q)) rms += (q.x - x2[i].x) * (q.x - x2[i].x) + (q.y - x2[i].y) * (q.y - x2[i].y);
  }
  rms = ni > 0 ? std::sqrt(rms / ni) : 0;
  std::printf("{\"status\": \"%s\", \"detector\": \"%s\", \"features\": [%d, %d], \"matches\": %d, \"inliers\": %d, "
              "\"inlier_rms_px\": %.4f, \"threshold_px\": %.3f,\n \"H\": [[%.9g, %.9g, %.9g], [%.9g, %.9g, %.9g], "
              "[%.9g, %.9g, %.9g]]",
              vision::to_string(st), fx.name(), na, nb, nm, ni, rms, thr, H(0, 0), H(0, 1), H(0, 2), H(1, 0), H(1, 1),
              H(1, 2), H(2, 0), H(2, 1), H(2, 2));
  if (list_inliers) {
    std::printf(",\n \"inlier_points\": [");
    bool first = true;
    for (int i = 0; i < nm; ++i) {
      if (!in[i]) continue;
      std::printf("%s[%.3f, %.3f, %.3f, %.3f]", first ? "" : ", ", x1[i].x, x1[i].y, x2[i].x, x2[i].y);
      first = false;
    }
    std::printf("]");
  }
  std::printf("}\n");
  return st == vision::HomographyStatus::kOk ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vision tool"};
  app.require_subcommand(1);
  auto* hom = app.add_subcommand("homography", "dominant-plane homography between two images of one plane");
  std::string a, b, det = "censure";
  double thr = 1.5;
  int max_features = 1000;
  bool no_points = false;
  hom->add_option("A", a, "first image")->required();
  hom->add_option("B", b, "second image")->required();
  hom->add_option("--threshold", thr, "RANSAC reprojection threshold, px")->check(CLI::Range(0.1, 50.0));
  hom->add_option("--detector", det, "censure | orb | fast")->check(CLI::IsMember({"censure", "orb", "fast"}));
  hom->add_option("--max-features", max_features, "features per image")->check(CLI::Range(16, 10000));
  hom->add_flag("--no-points", no_points, "omit the inlier list");
  CLI11_PARSE(app, argc, argv);
  if (hom->parsed()) return run_homography(a, b, thr, det, max_features, !no_points);
  return 2;
}

// vision_tool homography A.png B.png [--threshold PX] [--detector censure|orb|fast] [--max-side PX]
//                                    [--no-guided] [--no-points]
// Prints the dominant-plane homography (B ~ H A, full-resolution pixels) and its inliers as
// JSON. Exit 0: homography found; 1: none; 2: unreadable or unusable images.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "image_pair.hpp"

namespace {

int run_homography(const std::string& a_path, const std::string& b_path, const vision::PairOptions& o,
                   bool list_inliers) {
  cv::Mat a, b;
  try {
    a = cv::imread(a_path, cv::IMREAD_GRAYSCALE);
    b = cv::imread(b_path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "vision_tool: cannot decode: %s\n", e.what());
    return 2;
  }
  if (a.empty() || b.empty()) {
    std::fprintf(stderr, "vision_tool: cannot read %s\n", a.empty() ? a_path.c_str() : b_path.c_str());
    return 2;
  }
  const vision::PairResult r = vision::plane_homography(a, b, o);
  if (!r.error.empty()) {
    std::fprintf(stderr, "vision_tool: %s\n", r.error.c_str());
    return 2;
  }
  const Eigen::Matrix3d& H = r.H;
  std::printf("{\"status\": \"%s\", \"detector\": \"%s\", \"size_a\": [%d, %d], \"size_b\": [%d, %d], "
              "\"scale\": %.4f, \"features\": [%d, %d], \"matches\": %d, \"guided_matches\": %d, "
              "\"guided_used\": %s, \"inliers\": %d, \"inlier_rms_px\": %.4f, \"threshold_px\": %.3f,\n"
              " \"H\": [[%.9g, %.9g, %.9g], [%.9g, %.9g, %.9g], [%.9g, %.9g, %.9g]]",
              vision::to_string(r.status), r.detector_name.c_str(), a.cols, a.rows, b.cols, b.rows, r.scale, r.features_a,
              r.features_b, r.matches, r.guided_matches, r.guided_used ? "true" : "false", r.inliers, r.inlier_rms_px,
              o.threshold_px, H(0, 0), H(0, 1), H(0, 2), H(1, 0), H(1, 1), H(1, 2), H(2, 0), H(2, 1), H(2, 2));
  if (list_inliers) {
    std::printf(",\n \"inlier_points\": [");
    for (std::size_t i = 0; i < r.in_a.size(); ++i) {
      std::printf("%s[%.3f, %.3f, %.3f, %.3f]", i ? ", " : "", r.in_a[i].x, r.in_a[i].y, r.in_b[i].x, r.in_b[i].y);
    }
    std::printf("]");
  }
  std::printf("}\n");
  return r.status == vision::HomographyStatus::kOk ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vision tool"};
  app.require_subcommand(1);
  auto* hom = app.add_subcommand("homography", "dominant-plane homography between two images of one plane");
  std::string a, b, det = "censure";
  vision::PairOptions o;
  bool no_points = false, no_guided = false;
  hom->add_option("A", a, "first image")->required();
  hom->add_option("B", b, "second image")->required();
  hom->add_option("--threshold", o.threshold_px, "RANSAC reprojection threshold, px (full resolution)")
      ->check(CLI::Range(0.1, 50.0));
  hom->add_option("--detector", det, "censure | orb | fast")->check(CLI::IsMember({"censure", "orb", "fast"}));
  hom->add_option("--max-features", o.max_features, "features per image")->check(CLI::Range(16, 10000));
  hom->add_option("--max-side", o.max_side_px, "larger images are reduced to this longest side, px")
      ->check(CLI::Range(64, 8192));
  hom->add_option("--min-inliers", o.min_inliers, "fewer inliers: no homography (exit 1)")->check(CLI::Range(4, 10000));
  hom->add_flag("--no-guided", no_guided, "skip the second, homography-guided matching pass");
  hom->add_flag("--no-points", no_points, "omit the inlier list");
  CLI11_PARSE(app, argc, argv);
  o.guided = !no_guided;
  o.detector = det == "orb" ? vision::DetectorKind::kOrb
                            : det == "fast" ? vision::DetectorKind::kFast : vision::DetectorKind::kCenSurE;
  if (hom->parsed()) return run_homography(a, b, o, !no_points);
  return 2;
}

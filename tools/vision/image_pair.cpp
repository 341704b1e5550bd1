#include "image_pair.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "features.hpp"
#include "matcher.hpp"

namespace vision {
namespace {

// Reduces img so its longest side is at most max_side; returns the scale applied (<= 1).
double reduce(const cv::Mat& img, int max_side, cv::Mat& out) {
  const int side = std::max(img.cols, img.rows);
  if (side <= max_side) {
    out = img;
    return 1.0;
  }
  const double s = static_cast<double>(max_side) / side;
  cv::resize(img, out, cv::Size(), s, s, cv::INTER_AREA);
  return s;
}

struct Fit {
  HomographyStatus status = HomographyStatus::kTooFewPoints;
  int matches = 0, inliers = 0;
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  std::vector<Point2> x1, x2;
  std::vector<std::uint8_t> in;
};

void fit_matches(const std::vector<Feature>& fa, const std::vector<Feature>& fb, const std::vector<Match>& mt, int nm,
                 HomographyRansac& rs, double thr, Fit& f) {
  f.matches = nm;
  f.x1.resize(static_cast<std::size_t>(nm));
  f.x2.resize(static_cast<std::size_t>(nm));
  f.in.assign(static_cast<std::size_t>(std::max(nm, 1)), 0);
  for (int i = 0; i < nm; ++i) {
    f.x1[i] = {fa[mt[i].a].x, fa[mt[i].a].y};
    f.x2[i] = {fb[mt[i].b].x, fb[mt[i].b].y};
  }
  f.status = rs.estimate(f.x1.data(), f.x2.data(), nm, thr, f.H, f.in.data(), f.inliers);
}

}  // namespace

PairResult plane_homography(const cv::Mat& a_full, const cv::Mat& b_full, const PairOptions& o) {
  PairResult r;
  if (a_full.empty() || b_full.empty() || a_full.type() != CV_8UC1 || b_full.type() != CV_8UC1) {
    r.error = "images must be non-empty 8-bit grey";
    return r;
  }
  if (o.max_side_px < 64 || o.max_features < 16 || !(o.threshold_px > 0) || o.min_inliers < 4) {
    r.error = "bad options";
    return r;
  }
  cv::Mat a, b;
  double sa = 1, sb = 1;
  try {
    sa = reduce(a_full, o.max_side_px, a);
    sb = reduce(b_full, o.max_side_px, b);
  } catch (const cv::Exception& e) {
    r.error = std::string("resize failed: ") + e.what();
    return r;
  }
  r.scale = std::min(sa, sb);
  VisionParams p;
  p.detector.max_features = o.max_features;
  p.detector.kind = o.detector;
  p.descriptor = o.detector == DetectorKind::kOrb ? DescriptorKind::kOrb : DescriptorKind::kRingBinary;
  p.camera.width = std::max(a.cols, b.cols);
  p.camera.height = std::max(a.rows, b.rows);
  FeatureExtractor fx;
  Matcher m;
  HomographyRansac rs;
  if (!fx.init(p) || !m.init(o.max_features, p.matcher) || !rs.init(o.max_features, p.ransac)) {
    r.error = "init failed (image smaller than 64 x 64 or bad parameters)";
    return r;
  }
  r.detector_name = fx.name();
  std::vector<Feature> fa(static_cast<std::size_t>(o.max_features)), fb(fa.size());
  r.features_a = fx.extract(a, fa.data(), o.max_features);
  r.features_b = fx.extract(b, fb.data(), o.max_features);
  std::vector<Match> mt(static_cast<std::size_t>(o.max_features));
  // Threshold in the reduced images' pixels (the finer of the two scales).
  const double thr = o.threshold_px * std::max(sa, sb);
  Fit first;
  fit_matches(fa, fb, mt, m.match(fa.data(), r.features_a, fb.data(), r.features_b, 0.f, mt.data(), o.max_features), rs,
              thr, first);
  Fit* best = &first;
  Fit guided;
  if (o.guided && first.status == HomographyStatus::kOk) {
    // Features of a moved to where the first homography predicts them in b; then the
    // tracking matcher's gate keeps only candidates near the prediction.
    std::vector<Feature> pa(fa.begin(), fa.begin() + r.features_a);
    std::vector<int> back(static_cast<std::size_t>(r.features_a));  // pa index -> fa index
    int np = 0;
    for (int i = 0; i < r.features_a; ++i) {
      Point2 q;
      if (!apply_h(first.H, {fa[i].x, fa[i].y}, q)) continue;
      pa[np] = fa[i];
      pa[np].x = static_cast<float>(q.x);
      pa[np].y = static_cast<float>(q.y);
      back[static_cast<std::size_t>(np)] = i;
      ++np;
    }
    const int ng = m.match(pa.data(), np, fb.data(), r.features_b, o.guide_radius_px, mt.data(), o.max_features);
    for (int k = 0; k < ng; ++k) mt[k].a = back[static_cast<std::size_t>(mt[k].a)];
    fit_matches(fa, fb, mt, ng, rs, thr, guided);
    r.guided_matches = guided.matches;
    r.guided_inliers = guided.status == HomographyStatus::kOk ? guided.inliers : 0;
    if (guided.status == HomographyStatus::kOk && guided.inliers > first.inliers) best = &guided;
  }
  r.guided_used = best == &guided;
  r.status = best->status;
  // A handful of inliers is what chance matches between unrelated views also give.
  if (r.status == HomographyStatus::kOk && best->inliers < o.min_inliers) r.status = HomographyStatus::kNoConsensus;
  r.matches = first.matches;
  r.inliers = best->inliers;
  // Back to full resolution: x_small = S x_full, so H_full = Sb^-1 H Sa.
  const Eigen::Matrix3d Sa = Eigen::Vector3d(sa, sa, 1.0).asDiagonal();
  const Eigen::Matrix3d Sb_inv = Eigen::Vector3d(1.0 / sb, 1.0 / sb, 1.0).asDiagonal();
  r.H = Sb_inv * best->H * Sa;
  if (std::fabs(r.H(2, 2)) > 1e-12) r.H /= r.H(2, 2);
  double ss = 0;
  for (std::size_t i = 0; i < best->x1.size(); ++i) {
    if (!best->in[i]) continue;
    const Point2 pa{best->x1[i].x / sa, best->x1[i].y / sa}, pb{best->x2[i].x / sb, best->x2[i].y / sb};
    r.in_a.push_back(pa);
    r.in_b.push_back(pb);
    Point2 q;
    if (apply_h(r.H, pa, q)) ss += (q.x - pb.x) * (q.x - pb.x) + (q.y - pb.y) * (q.y - pb.y);
  }
  r.inlier_rms_px = r.in_a.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(r.in_a.size()));
  return r;
}

}  // namespace vision

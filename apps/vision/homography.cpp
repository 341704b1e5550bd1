#include "homography.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace vision {

const char* to_string(HomographyStatus s) {
  switch (s) {
    case HomographyStatus::kOk: return "ok";
    case HomographyStatus::kTooFewPoints: return "too_few_points";
    case HomographyStatus::kNoConsensus: return "no_consensus";
    case HomographyStatus::kDegenerate: return "degenerate";
  }
  return "unknown";
}

bool apply_h(const Eigen::Matrix3d& H, const Point2& x, Point2& out) {
  const double w = H(2, 0) * x.x + H(2, 1) * x.y + H(2, 2);
  if (std::fabs(w) < 1e-12) return false;
  out.x = (H(0, 0) * x.x + H(0, 1) * x.y + H(0, 2)) / w;
  out.y = (H(1, 0) * x.x + H(1, 1) * x.y + H(1, 2)) / w;
  return true;
}

namespace {

double cross3(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// Hartley normalisation: centroid to origin, mean distance sqrt(2).
void normaliser(const Point2* p, int n, const std::uint8_t* mask, double& cx, double& cy, double& s) {
  cx = cy = 0;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (mask && !mask[i]) continue;
    cx += p[i].x; cy += p[i].y; ++m;
  }
  if (m == 0) { s = 1; return; }
  cx /= m; cy /= m;
  double d = 0;
  for (int i = 0; i < n; ++i) {
    if (mask && !mask[i]) continue;
    d += std::hypot(p[i].x - cx, p[i].y - cy);
  }
  d /= m;
  s = d > 1e-12 ? std::sqrt(2.0) / d : 1.0;
}

}  // namespace

bool homography_from_4(const Point2* a, const Point2* b, Eigen::Matrix3d& H) {
  // Any three collinear points make the 4-point system singular.
  const double scale = 1e-6 * (std::fabs(cross3(a[0], a[1], a[2])) + std::fabs(cross3(a[0], a[1], a[3])) +
                               std::fabs(cross3(a[0], a[2], a[3])) + std::fabs(cross3(a[1], a[2], a[3])) + 1e-30);
  for (const Point2* p : {a, b}) {
    if (std::fabs(cross3(p[0], p[1], p[2])) < scale || std::fabs(cross3(p[0], p[1], p[3])) < scale ||
        std::fabs(cross3(p[0], p[2], p[3])) < scale || std::fabs(cross3(p[1], p[2], p[3])) < scale)
      return false;
  }
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> r;
  for (int i = 0; i < 4; ++i) {
    const double x = a[i].x, y = a[i].y, u = b[i].x, v = b[i].y;
    A.row(2 * i) << x, y, 1, 0, 0, 0, -x * u, -y * u;
    A.row(2 * i + 1) << 0, 0, 0, x, y, 1, -x * v, -y * v;
    r(2 * i) = u;
    r(2 * i + 1) = v;
  }
  Eigen::PartialPivLU<Eigen::Matrix<double, 8, 8>> lu(A);
  if (std::fabs(lu.determinant()) < 1e-14) return false;
  const Eigen::Matrix<double, 8, 1> h = lu.solve(r);
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return H.allFinite();
}

bool homography_dlt(const Point2* x1, const Point2* x2, int n, const std::uint8_t* mask, Eigen::Matrix3d& H) {
  double c1x, c1y, s1, c2x, c2y, s2;
  normaliser(x1, n, mask, c1x, c1y, s1);
  normaliser(x2, n, mask, c2x, c2y, s2);
  Eigen::Matrix<double, 9, 9> AtA = Eigen::Matrix<double, 9, 9>::Zero();
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (mask && !mask[i]) continue;
    const double x = (x1[i].x - c1x) * s1, y = (x1[i].y - c1y) * s1;
    const double u = (x2[i].x - c2x) * s2, v = (x2[i].y - c2y) * s2;
    Eigen::Matrix<double, 9, 1> r1, r2;
    r1 << x, y, 1, 0, 0, 0, -u * x, -u * y, -u;
    r2 << 0, 0, 0, x, y, 1, -v * x, -v * y, -v;
    AtA.noalias() += r1 * r1.transpose() + r2 * r2.transpose();
    ++m;
  }
  if (m < 4) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> es(AtA);
  if (es.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, 9, 1> h = es.eigenvectors().col(0);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  Eigen::Matrix3d T1, T2inv;
  T1 << s1, 0, -s1 * c1x, 0, s1, -s1 * c1y, 0, 0, 1;
  T2inv << 1 / s2, 0, c2x, 0, 1 / s2, c2y, 0, 0, 1;
  H = T2inv * Hn * T1;
  if (std::fabs(H(2, 2)) > 1e-12) H /= H(2, 2);
  return H.allFinite();
}

bool HomographyRansac::init(int max_points, const RansacParams& p) {
  if (max_points < 4 || p.max_iterations < 1 || p.confidence <= 0 || p.confidence >= 1 || p.threshold_px <= 0)
    return false;
  p_ = p;
  max_ = max_points;
  n1_.assign(static_cast<std::size_t>(max_points), Point2{});
  n2_.assign(static_cast<std::size_t>(max_points), Point2{});
  mask_.assign(static_cast<std::size_t>(max_points), 0);
  return true;
}

std::uint32_t HomographyRansac::next() {
  // xorshift32: tiny, deterministic, good enough for sample selection.
  rng_ ^= rng_ << 13;
  rng_ ^= rng_ >> 17;
  rng_ ^= rng_ << 5;
  return rng_;
}

int HomographyRansac::count_inliers(const Eigen::Matrix3d& H, int n, double thr2, std::uint8_t* mask) const {
  int c = 0;
  for (int i = 0; i < n; ++i) {
    Point2 q;
    bool in = false;
    if (apply_h(H, n1_[i], q)) {
      const double dx = q.x - n2_[i].x, dy = q.y - n2_[i].y;
      in = dx * dx + dy * dy < thr2;
    }
    if (mask) mask[i] = in ? 1 : 0;
    c += in ? 1 : 0;
  }
  return c;
}

bool HomographyRansac::refine(int n, const std::uint8_t* mask, Eigen::Matrix3d& H) const {
  // Gauss-Newton on the one-way transfer error, h33 fixed to 1 (normalised coordinates keep
  // it away from zero). Bounded iterations; the DLT result stands if a step does not help.
  if (std::fabs(H(2, 2)) < 1e-9) return false;
  H /= H(2, 2);
  auto cost = [&](const Eigen::Matrix3d& M) {
    double c = 0;
    for (int i = 0; i < n; ++i) {
      if (!mask[i]) continue;
      Point2 q;
      if (!apply_h(M, n1_[i], q)) return 1e300;
      c += (q.x - n2_[i].x) * (q.x - n2_[i].x) + (q.y - n2_[i].y) * (q.y - n2_[i].y);
    }
    return c;
  };
  double c0 = cost(H);
  for (int it = 0; it < 5; ++it) {
    Eigen::Matrix<double, 8, 8> JtJ = Eigen::Matrix<double, 8, 8>::Zero();
    Eigen::Matrix<double, 8, 1> Jtr = Eigen::Matrix<double, 8, 1>::Zero();
    for (int i = 0; i < n; ++i) {
      if (!mask[i]) continue;
      const double x = n1_[i].x, y = n1_[i].y;
      const double w = H(2, 0) * x + H(2, 1) * y + 1.0;
      const double u = (H(0, 0) * x + H(0, 1) * y + H(0, 2)) / w;
      const double v = (H(1, 0) * x + H(1, 1) * y + H(1, 2)) / w;
      Eigen::Matrix<double, 8, 1> ju, jv;
      ju << x / w, y / w, 1 / w, 0, 0, 0, -u * x / w, -u * y / w;
      jv << 0, 0, 0, x / w, y / w, 1 / w, -v * x / w, -v * y / w;
      JtJ.noalias() += ju * ju.transpose() + jv * jv.transpose();
      Jtr.noalias() += ju * (u - n2_[i].x) + jv * (v - n2_[i].y);
    }
    const Eigen::Matrix<double, 8, 1> d = JtJ.ldlt().solve(-Jtr);
    if (!d.allFinite()) break;
    Eigen::Matrix3d Hn = H;
    Hn(0, 0) += d(0); Hn(0, 1) += d(1); Hn(0, 2) += d(2);
    Hn(1, 0) += d(3); Hn(1, 1) += d(4); Hn(1, 2) += d(5);
    Hn(2, 0) += d(6); Hn(2, 1) += d(7);
    const double c1 = cost(Hn);
    if (!(c1 < c0)) break;
    const bool converged = c0 - c1 < 1e-10 * (c0 + 1e-30);
    H = Hn;
    c0 = c1;
    if (converged) break;
  }
  return true;
}

HomographyStatus HomographyRansac::estimate(const Point2* x1, const Point2* x2, int n, double threshold,
                                            Eigen::Matrix3d& H, std::uint8_t* inlier, int& n_inliers) {
  n_inliers = 0;
  iters_last_ = 0;
  if (x1 == nullptr || x2 == nullptr || inlier == nullptr || n < 4) return HomographyStatus::kTooFewPoints;
  n = std::min(n, max_);
  // One normalisation for the whole set: minimal solves and errors run in normalised units.
  double c1x, c1y, s1, c2x, c2y, s2;
  normaliser(x1, n, nullptr, c1x, c1y, s1);
  normaliser(x2, n, nullptr, c2x, c2y, s2);
  for (int i = 0; i < n; ++i) {
    n1_[i] = Point2{(x1[i].x - c1x) * s1, (x1[i].y - c1y) * s1};
    n2_[i] = Point2{(x2[i].x - c2x) * s2, (x2[i].y - c2y) * s2};
  }
  const double thr = threshold * s2;
  const double thr2 = thr * thr;
  rng_ = p_.seed == 0 ? 0x12345u : p_.seed;
  int best = 0;
  Eigen::Matrix3d Hbest = Eigen::Matrix3d::Identity();
  int needed = p_.max_iterations;
  const std::uint32_t un = static_cast<std::uint32_t>(n);
  for (int it = 0; it < needed && it < p_.max_iterations; ++it) {
    ++iters_last_;
    int idx[4];
    for (int k = 0; k < 4; ++k) {
      bool dup = true;
      for (int guard = 0; guard < 16 && dup; ++guard) {
        idx[k] = static_cast<int>(next() % un);
        dup = false;
        for (int q = 0; q < k; ++q) dup = dup || idx[q] == idx[k];
      }
      if (dup) idx[k] = (idx[k - 1] + 1) % n;
    }
    const Point2 a[4] = {n1_[idx[0]], n1_[idx[1]], n1_[idx[2]], n1_[idx[3]]};
    const Point2 b[4] = {n2_[idx[0]], n2_[idx[1]], n2_[idx[2]], n2_[idx[3]]};
    Eigen::Matrix3d Hs;
    if (!homography_from_4(a, b, Hs)) continue;
    const int c = count_inliers(Hs, n, thr2, nullptr);
    if (c > best) {
      best = c;
      Hbest = Hs;
      const double w = static_cast<double>(c) / n;
      const double denom = std::log(std::max(1e-12, 1.0 - w * w * w * w));
      if (denom < 0) needed = static_cast<int>(std::min<double>(p_.max_iterations, std::ceil(std::log(1.0 - p_.confidence) / denom)));
    }
  }
  if (best < 4) return HomographyStatus::kNoConsensus;
  int c = count_inliers(Hbest, n, thr2, mask_.data());
  for (int r = 0; r < p_.refine_rounds; ++r) {
    Eigen::Matrix3d Hr;
    if (!homography_dlt(n1_.data(), n2_.data(), n, mask_.data(), Hr)) break;
    refine(n, mask_.data(), Hr);
    const int c2 = count_inliers(Hr, n, thr2, nullptr);
    if (c2 < c) break;
    Hbest = Hr;
    c = count_inliers(Hbest, n, thr2, mask_.data());
  }
  if (c < 4) return HomographyStatus::kNoConsensus;
  Eigen::Matrix3d T1, T2inv;
  T1 << s1, 0, -s1 * c1x, 0, s1, -s1 * c1y, 0, 0, 1;
  T2inv << 1 / s2, 0, c2x, 0, 1 / s2, c2y, 0, 0, 1;
  H = T2inv * Hbest * T1;
  if (!H.allFinite() || std::fabs(H.determinant()) < 1e-15 * std::pow(H.norm(), 3)) return HomographyStatus::kDegenerate;
  if (std::fabs(H(2, 2)) > 1e-12) H /= H(2, 2);
  for (int i = 0; i < n; ++i) inlier[i] = mask_[i];
  n_inliers = c;
  return HomographyStatus::kOk;
}

}  // namespace vision

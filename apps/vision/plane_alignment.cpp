#include "plane_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace vision {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w(2), w(1), w(2), 0, -w(0), -w(1), w(0), 0;
  return S;
}

Eigen::Matrix3d expmap(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

// Two unit vectors orthogonal to t (tangent basis of the sphere at t).
void tangent_basis(const Eigen::Vector3d& t, Eigen::Vector3d& b1, Eigen::Vector3d& b2) {
  const Eigen::Vector3d a = std::fabs(t(0)) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  b1 = t.cross(a).normalized();
  b2 = t.cross(b1).normalized();
}

struct AlignState {
  Eigen::Matrix3d R;
  Eigen::Vector3d tau, m1, m2;
  bool parallel = false;  // m2 = alpha m1: the platform top is parallel to the floor
  double alpha = 1;
};

AlignState perturb(const AlignState& s, const Eigen::Matrix<double, 11, 1>& d) {
  AlignState o;
  o.R = expmap(d.segment<3>(0)) * s.R;
  Eigen::Vector3d b1, b2;
  tangent_basis(s.tau, b1, b2);
  o.tau = (s.tau + d(3) * b1 + d(4) * b2).normalized();
  o.m1 = s.m1 + d.segment<3>(5);
  o.parallel = s.parallel;
  o.alpha = s.alpha;
  if (s.parallel) {
    o.alpha = s.alpha + d(8);
    o.m2 = o.alpha * o.m1;
  } else {
    o.m2 = s.m2 + d.segment<3>(8);
  }
  return o;
}

bool residual(const Eigen::Matrix3d& H, const Point2& a, const Point2& b, double& rx, double& ry) {
  const Eigen::Vector3d p = H * homogeneous(a);
  if (std::fabs(p(2)) < 1e-12) return false;
  rx = p(0) / p(2) - b.x;
  ry = p(1) / p(2) - b.y;
  return true;
}

double total_cost(const AlignState& s, const Point2* x1, const Point2* x2, const std::uint8_t* in_a,
                  const std::uint8_t* in_b, int n, int* count) {
  const Eigen::Matrix3d Ha = s.R + s.tau * s.m1.transpose();
  const Eigen::Matrix3d Hb = s.R + s.tau * s.m2.transpose();
  double c = 0;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const bool a = in_a[i] != 0, b = in_b[i] != 0;
    if (!a && !b) continue;
    double rx, ry;
    if (!residual(a ? Ha : Hb, x1[i], x2[i], rx, ry)) return 1e300;
    c += rx * rx + ry * ry;
    ++m;
  }
  if (count) *count = m;
  return c;
}

}  // namespace

bool align_two_planes(const Point2* x1, const Point2* x2, const std::uint8_t* in_a, const std::uint8_t* in_b, int n,
                      const PlaneMotion& init_a, const Eigen::Matrix3d& Hn_b, bool parallel, TwoPlaneMotion& out) {
  const double tn = init_a.t_over_d.norm();
  if (tn < 1e-9 || n < 8) return false;
  AlignState s;
  s.R = init_a.R;
  s.tau = init_a.t_over_d / tn;
  s.m1 = init_a.n * tn;
  s.m2 = (Hn_b - s.R).transpose() * s.tau;  // least-squares plane vector for the shared motion
  s.parallel = parallel;
  if (parallel) {
    s.alpha = s.m2.dot(s.m1) / s.m1.squaredNorm();  // ratio of inverse depths
    s.m2 = s.alpha * s.m1;
  }
  int m = 0;
  double cost = total_cost(s, x1, x2, in_a, in_b, n, &m);
  if (m < 8 || !(cost < 1e299)) return false;
  out.rms_before = std::sqrt(cost / m);
  double lambda = 1e-3;
  constexpr double kStep = 1e-7;
  int it = 0;
  for (; it < 15; ++it) {
    // Numeric Jacobian: 11 perturbed homography pairs, then one pass over the points.
    Eigen::Matrix3d Ha[12], Hb[12];
    for (int j = 0; j <= 11; ++j) {
      Eigen::Matrix<double, 11, 1> d = Eigen::Matrix<double, 11, 1>::Zero();
      if (j < 11) d(j) = kStep;
      const AlignState p = j < 11 ? perturb(s, d) : s;
      Ha[j] = p.R + p.tau * p.m1.transpose();
      Hb[j] = p.R + p.tau * p.m2.transpose();
    }
    Eigen::Matrix<double, 11, 11> JtJ = Eigen::Matrix<double, 11, 11>::Zero();
    Eigen::Matrix<double, 11, 1> Jtr = Eigen::Matrix<double, 11, 1>::Zero();
    for (int i = 0; i < n; ++i) {
      const bool a = in_a[i] != 0, b = in_b[i] != 0;
      if (!a && !b) continue;
      const Eigen::Matrix3d* H = a ? Ha : Hb;
      double r0x, r0y;
      if (!residual(H[11], x1[i], x2[i], r0x, r0y)) return false;
      Eigen::Matrix<double, 11, 1> jx, jy;
      for (int j = 0; j < 11; ++j) {
        double rx, ry;
        if (!residual(H[j], x1[i], x2[i], rx, ry)) return false;
        jx(j) = (rx - r0x) / kStep;
        jy(j) = (ry - r0y) / kStep;
      }
      JtJ.noalias() += jx * jx.transpose() + jy * jy.transpose();
      Jtr.noalias() += jx * r0x + jy * r0y;
    }
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      Eigen::Matrix<double, 11, 11> A = JtJ;
      A.diagonal() *= (1.0 + lambda);
      A.diagonal().array() += 1e-12;  // unused parameters (parallel mode) stay at zero
      const Eigen::Matrix<double, 11, 1> d = A.ldlt().solve(-Jtr);
      if (!d.allFinite()) return false;
      const AlignState cand = perturb(s, d);
      const double c = total_cost(cand, x1, x2, in_a, in_b, n, nullptr);
      if (c < cost) {
        const bool done = (cost - c) < 1e-12 * cost;
        s = cand;
        cost = c;
        lambda = std::max(1e-7, lambda * 0.3);
        improved = true;
        if (done) it = 100;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  out.R = s.R;
  out.tau = s.tau;
  out.m1 = s.m1;
  out.m2 = s.m2;
  out.rms_after = std::sqrt(cost / m);
  out.iterations = std::min(it, 15);
  return out.R.allFinite() && out.m1.allFinite() && out.m2.allFinite();
}

namespace {
// Per-point least-squares alpha; false when the point carries no depth information.
bool alpha_of(const Eigen::Matrix3d& R, const Eigen::Vector3d& tau, const Eigen::Vector3d& m1, const Point2& a,
              const Point2& b, double& alpha) {
  const Eigen::Vector3d x(a.x, a.y, 1.0);
  const Eigen::Vector3d p = R * x, q = tau * m1.dot(x);
  const double ax = b.x * q.z() - q.x(), bx = p.x() - b.x * p.z();
  const double ay = b.y * q.z() - q.y(), by = p.y() - b.y * p.z();
  const double den = ax * ax + ay * ay;
  if (den < 1e-14) return false;
  alpha = (ax * bx + ay * by) / den;
  return std::isfinite(alpha);
}
bool fits(const Eigen::Matrix3d& R, const Eigen::Vector3d& tau, const Eigen::Vector3d& m1, double alpha, const Point2& a,
          const Point2& b, double thr2) {
  const Eigen::Vector3d x(a.x, a.y, 1.0);
  const Eigen::Vector3d h = R * x + tau * (alpha * m1.dot(x));
  if (h.z() < 1e-9) return false;
  const double dx = h.x() / h.z() - b.x, dy = h.y() / h.z() - b.y;
  return dx * dx + dy * dy < thr2;
}
}  // namespace

int fit_parallel_plane(const Point2* x1, const Point2* x2, const std::uint8_t* skip, int n, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& tau, const Eigen::Vector3d& m1, double thr, double& alpha,
                       std::uint8_t* mask) {
  // alpha > 1: closer than plane 1 (a platform above the floor); bounded to sane depths.
  return fit_parallel_plane(x1, x2, skip, n, R, tau, m1, thr, 1.0, 20.0, alpha, mask);
}

int fit_parallel_plane(const Point2* x1, const Point2* x2, const std::uint8_t* skip, int n, const Eigen::Matrix3d& R,
                       const Eigen::Vector3d& tau, const Eigen::Vector3d& m1, double thr, double alpha_min,
                       double alpha_max, double& alpha, std::uint8_t* mask) {
  const double thr2 = thr * thr;
  int best = 0;
  double best_alpha = 1;
  for (int i = 0; i < n; ++i) {
    if (skip[i]) continue;
    double a = 0;
    if (!alpha_of(R, tau, m1, x1[i], x2[i], a) || a <= alpha_min || a > alpha_max) continue;
    int c = 0;
    for (int j = 0; j < n; ++j) c += (!skip[j] && fits(R, tau, m1, a, x1[j], x2[j], thr2)) ? 1 : 0;
    if (c > best) { best = c; best_alpha = a; }
  }
  if (best == 0) return 0;
  // Re-fit alpha on the inliers (mean of per-point estimates), then final inlier set.
  double sum = 0;
  int m = 0;
  for (int j = 0; j < n; ++j) {
    double a = 0;
    if (!skip[j] && fits(R, tau, m1, best_alpha, x1[j], x2[j], thr2) && alpha_of(R, tau, m1, x1[j], x2[j], a)) {
      sum += a;
      ++m;
    }
  }
  alpha = m > 0 ? sum / m : best_alpha;
  int c = 0;
  for (int j = 0; j < n; ++j) {
    mask[j] = (!skip[j] && fits(R, tau, m1, alpha, x1[j], x2[j], thr2)) ? 1 : 0;
    c += mask[j];
  }
  return c;
}
}  // namespace vision

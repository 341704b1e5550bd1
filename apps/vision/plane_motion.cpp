#include "plane_motion.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace vision {

double rotation_angle(const Eigen::Matrix3d& R) {
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  return std::acos(c);
}

bool normalise_homography(const Eigen::Matrix3d& H, const Point2* x1, const Point2* x2, const std::uint8_t* mask,
                          int n, Eigen::Matrix3d& Hn) {
  if (!H.allFinite()) return false;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H);
  const double s2 = svd.singularValues()(1);
  if (!(s2 > 1e-12)) return false;
  Hn = H / s2;
  int pos = 0, neg = 0;
  for (int i = 0; i < n; ++i) {
    if (mask && !mask[i]) continue;
    const double v = homogeneous(x2[i]).dot(Hn * homogeneous(x1[i]));
    if (v > 0) ++pos; else ++neg;
  }
  if (pos + neg == 0) return false;
  if (neg > pos) Hn = -Hn;
  return true;
}

int decompose_homography(const Eigen::Matrix3d& H, const Point2* x1, const std::uint8_t* mask, int n, PlaneMotion out[4]) {
  const Eigen::Matrix3d M = H.transpose() * H;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
  if (es.info() != Eigen::Success) return 0;
  const double e3 = es.eigenvalues()(0), e1 = es.eigenvalues()(2);
  // sigma1 == sigma3: H is a rotation, the camera did not translate; no plane is observable.
  if (e1 - e3 < 1e-8) return 0;
  const Eigen::Vector3d v1 = es.eigenvectors().col(2), v2 = es.eigenvectors().col(1), v3 = es.eigenvectors().col(0);
  const double a = std::sqrt(std::max(0.0, 1.0 - e3)), b = std::sqrt(std::max(0.0, e1 - 1.0));
  const double den = std::sqrt(e1 - e3);
  const Eigen::Vector3d u1 = (a * v1 + b * v3) / den, u2 = (a * v1 - b * v3) / den;
  PlaneMotion cand[4];
  const Eigen::Vector3d* us[2] = {&u1, &u2};
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d& u = *us[k];
    Eigen::Matrix3d U, W;
    U.col(0) = v2; U.col(1) = u; U.col(2) = v2.cross(u);
    const Eigen::Vector3d hv = H * v2, hu = H * u;
    W.col(0) = hv; W.col(1) = hu; W.col(2) = hv.cross(hu);
    const Eigen::Matrix3d R = W * U.transpose();
    const Eigen::Vector3d N = v2.cross(u);
    const Eigen::Vector3d T = (H - R) * N;
    cand[2 * k] = PlaneMotion{R, T, N};
    cand[2 * k + 1] = PlaneMotion{R, -T, -N};
  }
  int count = 0;
  for (auto& c : cand) {
    if (!c.R.allFinite() || std::fabs(c.R.determinant() - 1.0) > 1e-3) continue;
    int front = 0, total = 0;
    for (int i = 0; i < n; ++i) {
      if (mask && !mask[i]) continue;
      ++total;
      if (c.n.dot(homogeneous(x1[i])) > 0) ++front;
    }
    // Points of a plane in view lie in front of the camera: N^T x1 > 0 for (nearly) all.
    if (total > 0 && front * 10 >= total * 9) out[count++] = c;
  }
  return count;
}

int choose_solution(const PlaneMotion* sols, int count, const Eigen::Matrix3d& R_prior, const Eigen::Vector3d& t_prior,
                    double max_rot_err_rad, double* rot_err_rad) {
  int best = -1;
  double best_score = 1e9, best_rot = 1e9;
  const double tn = t_prior.norm();
  for (int i = 0; i < count; ++i) {
    const double rot = rotation_angle(sols[i].R * R_prior.transpose());
    double score = rot;
    if (tn > 1e-9 && sols[i].t_over_d.norm() > 1e-12) {
      const double c = std::clamp(sols[i].t_over_d.normalized().dot(t_prior / tn), -1.0, 1.0);
      score += 0.25 * std::acos(c);  // translation direction breaks near-ties in rotation
    }
    if (score < best_score) { best_score = score; best = i; best_rot = rot; }
  }
  if (rot_err_rad) *rot_err_rad = best_rot;
  if (best < 0 || best_rot > max_rot_err_rad) return -1;
  return best;
}

}  // namespace vision

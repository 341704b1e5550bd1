#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace vision {
namespace {

Eigen::Vector3d hom(const Point2& p) { return Eigen::Vector3d(p.x, p.y, 1.0); }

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

}  // namespace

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
    const double v = hom(x2[i]).dot(Hn * hom(x1[i]));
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
      if (c.n.dot(hom(x1[i])) > 0) ++front;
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

// ------------------------------------------------------------------ two-plane alignment
namespace {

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
  const Eigen::Vector3d p = H * hom(a);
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

// ------------------------------------------------------------------ metric geometry
Eigen::Matrix3d mount_rotation(const CameraModel& cam) {
  Eigen::Matrix3d R;
  R << cam.r_cb[0], cam.r_cb[1], cam.r_cb[2], cam.r_cb[3], cam.r_cb[4], cam.r_cb[5], cam.r_cb[6], cam.r_cb[7], cam.r_cb[8];
  return R;
}

Eigen::Vector3d mount_lever(const CameraModel& cam) { return Eigen::Vector3d(cam.t_cb_m[0], cam.t_cb_m[1], cam.t_cb_m[2]); }

Eigen::Vector3d camera_centre_w(const VehiclePose& v, const CameraModel& cam) {
  return v.p_w + v.q_wb.toRotationMatrix() * mount_lever(cam);
}

void relative_motion(const VehiclePose& v1, const VehiclePose& v2, const CameraModel& cam, Eigen::Matrix3d& R,
                     Eigen::Vector3d& T_m) {
  const Eigen::Matrix3d Rc = mount_rotation(cam);
  const Eigen::Matrix3d Rwc1 = v1.q_wb.toRotationMatrix() * Rc, Rwc2 = v2.q_wb.toRotationMatrix() * Rc;
  R = Rwc2.transpose() * Rwc1;
  T_m = Rwc2.transpose() * (camera_centre_w(v1, cam) - camera_centre_w(v2, cam));
}

double scale_from_pose(const VehiclePose& v1, const VehiclePose& v2, const CameraModel& cam) {
  // |t_V - R_V1 t_c + R_V2 t_c| (eq. 3): the camera centre moves with the lever arm.
  const Eigen::Vector3d tc = mount_lever(cam);
  return ((v2.p_w - v1.p_w) - v1.q_wb.toRotationMatrix() * tc + v2.q_wb.toRotationMatrix() * tc).norm();
}

CamPlane plane_in_cam2(const Eigen::Matrix3d& R, const Eigen::Vector3d& tau_unit, const Eigen::Vector3d& m, double s_m) {
  CamPlane p;
  const double mn = m.norm();
  if (mn < 1e-12) { p.d_m = 0; return p; }
  const Eigen::Vector3d N1 = m / mn;
  const double d1 = s_m / mn;
  p.n = R * N1;
  p.d_m = d1 + p.n.dot(s_m * tau_unit);
  return p;
}

bool ray_plane(const CamPlane& pl, double x, double y, Eigen::Vector3d& X_c) {
  const Eigen::Vector3d r(x, y, 1.0);
  const double den = pl.n.dot(r);
  if (den < 1e-6 || pl.d_m <= 0) return false;
  X_c = pl.d_m * r / den;
  return true;
}

Eigen::Vector3d cam_to_world(const VehiclePose& v2, const CameraModel& cam, const Eigen::Vector3d& X_c) {
  const Eigen::Matrix3d Rv = v2.q_wb.toRotationMatrix();
  return v2.p_w + Rv * mount_lever(cam) + Rv * mount_rotation(cam) * X_c;
}

Point2 undistort_normalise(const CameraModel& cam, double u, double v) {
  const double xd = (u - cam.cx) / cam.fx, yd = (v - cam.cy) / cam.fy;
  if (cam.k1 == 0.0 && cam.k2 == 0.0) return Point2{xd, yd};
  double x = xd, y = yd;
  for (int i = 0; i < 8; ++i) {
    const double r2 = x * x + y * y;
    const double f = 1.0 + cam.k1 * r2 + cam.k2 * r2 * r2;
    x = xd / f;
    y = yd / f;
  }
  return Point2{x, y};
}

Point2 project_normalised(const CameraModel& cam, double x, double y) {
  const double r2 = x * x + y * y;
  const double f = 1.0 + cam.k1 * r2 + cam.k2 * r2 * r2;
  return Point2{cam.fx * x * f + cam.cx, cam.fy * y * f + cam.cy};
}

}  // namespace vision

namespace vision {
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

namespace vision {
namespace {
// Median of v[0..n) (n > 0) by partial sort in place.
double median_inplace(double* v, int n) {
  std::nth_element(v, v + n / 2, v + n);
  return v[n / 2];
}
}  // namespace

bool platform_footprint(const Eigen::Vector2d* pts, int n, double* work, PlatformFootprint& out) {
  if (pts == nullptr || work == nullptr || n < kFootprintMinPoints) return false;
  // Median point (per axis), then the median distance from it.
  for (int i = 0; i < n; ++i) work[i] = pts[i].x();
  const double mx = median_inplace(work, n);
  for (int i = 0; i < n; ++i) work[i] = pts[i].y();
  const double my = median_inplace(work, n);
  for (int i = 0; i < n; ++i) work[i] = std::hypot(pts[i].x() - mx, pts[i].y() - my);
  // The 90th percentile, not the median distance: features crowd where the texture is
  // busiest and a median-based radius would cut the real, sparser far side of the top.
  const int k90 = static_cast<int>(0.9 * (n - 1));
  std::nth_element(work, work + k90, work + n);
  const double md = work[k90];
  const double keep_r = kFootprintTrim * md;
  // work[n..2n): 1 where the point is kept.
  double* keep = work + n;
  int used = 0;
  for (int i = 0; i < n; ++i) {
    const bool k = md <= 0.0 || std::hypot(pts[i].x() - mx, pts[i].y() - my) <= keep_r;
    keep[i] = k ? 1.0 : 0.0;
    used += k ? 1 : 0;
  }
  if (used < kFootprintMinPoints) return false;
  double best_area = std::numeric_limits<double>::infinity();
  for (int s = 0; s < kFootprintAngleSteps; ++s) {
    const double a = (M_PI / 2.0) * s / kFootprintAngleSteps;
    const double c = std::cos(a), sn = std::sin(a);
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
    for (int i = 0; i < n; ++i) {
      if (keep[i] == 0.0) continue;
      const double u = c * pts[i].x() + sn * pts[i].y(), v = -sn * pts[i].x() + c * pts[i].y();
      u0 = std::min(u0, u); u1 = std::max(u1, u);
      v0 = std::min(v0, v); v1 = std::max(v1, v);
    }
    const double area = (u1 - u0) * (v1 - v0);
    if (area < best_area) {
      best_area = area;
      const double uc = 0.5 * (u0 + u1), vc = 0.5 * (v0 + v1);
      out.centre_xy = Eigen::Vector2d(c * uc - sn * vc, sn * uc + c * vc);
      out.yaw_rad = a;
      out.length_m = u1 - u0;
      out.width_m = v1 - v0;
    }
  }
  out.used = used;
  return std::isfinite(best_area);
}

void footprint_corners(const PlatformFootprint& fp, Eigen::Vector2d out[4]) {
  const Eigen::Vector2d a(std::cos(fp.yaw_rad), std::sin(fp.yaw_rad)), b(-a.y(), a.x());
  const double hl = 0.5 * fp.length_m, hw = 0.5 * fp.width_m;
  out[0] = fp.centre_xy - hl * a - hw * b;
  out[1] = fp.centre_xy + hl * a - hw * b;
  out[2] = fp.centre_xy + hl * a + hw * b;
  out[3] = fp.centre_xy - hl * a + hw * b;
}

Eigen::Vector3d world_to_cam(const VehiclePose& v, const CameraModel& cam, const Eigen::Vector3d& X_w) {
  const Eigen::Matrix3d Rwc = v.q_wb.toRotationMatrix() * mount_rotation(cam);
  return Rwc.transpose() * (X_w - camera_centre_w(v, cam));
}
}  // namespace vision

namespace vision {
void FootprintReference::add(double a) {
  if (!std::isfinite(a) || a <= 0.0) return;
  ring_[head_] = a;
  head_ = (head_ + 1) % kRing;
  if (n_ < kRing) ++n_;
}

double FootprintReference::reference_m2() const {
  if (n_ == 0) return 0.0;
  for (int i = 0; i < n_; ++i) scratch_[i] = ring_[i];
  const int k = static_cast<int>(kPercentile * (n_ - 1) + 0.5);
  std::nth_element(scratch_, scratch_ + k, scratch_ + n_);
  return scratch_[k];
}
}  // namespace vision

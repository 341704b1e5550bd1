#include "refine.hpp"

#include <cmath>

#include <Eigen/Dense>

namespace vision {
namespace {

constexpr int kR = 5;
constexpr int kN = (2 * kR + 1) * (2 * kR + 1);

inline float bilinear(const cv::Mat& im, double x, double y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const std::uint8_t* r0 = im.ptr<std::uint8_t>(y0);
  const std::uint8_t* r1 = im.ptr<std::uint8_t>(y0 + 1);
  return (r0[x0] * (1 - fx) + r0[x0 + 1] * fx) * (1 - fy) + (r1[x0] * (1 - fx) + r1[x0 + 1] * fx) * fy;
}

inline bool inside(const cv::Mat& im, double x, double y, double margin) {
  return x >= margin && y >= margin && x < im.cols - 1 - margin && y < im.rows - 1 - margin;
}

}  // namespace

bool refine_correspondence(const cv::Mat& img1, const cv::Mat& img2, const Eigen::Matrix3d& H, const Point2& p1,
                           Point2& p2) {
  // Local affine map of H at p1 (derivative of the dehomogenised transfer).
  const double w = H(2, 0) * p1.x + H(2, 1) * p1.y + H(2, 2);
  if (std::fabs(w) < 1e-12) return false;
  const double u = (H(0, 0) * p1.x + H(0, 1) * p1.y + H(0, 2)) / w;
  const double v = (H(1, 0) * p1.x + H(1, 1) * p1.y + H(1, 2)) / w;
  Eigen::Matrix2d A;
  A << (H(0, 0) - u * H(2, 0)) / w, (H(0, 1) - u * H(2, 1)) / w, (H(1, 0) - v * H(2, 0)) / w, (H(1, 1) - v * H(2, 1)) / w;
  const double det = A.determinant();
  if (!(std::fabs(det) > 0.1 && std::fabs(det) < 10)) return false;
  const double reach = (kR + 2) * std::max(1.0, A.cwiseAbs().maxCoeff() * 1.5);
  if (!inside(img1, p1.x, p1.y, kR + 2) || !inside(img2, p2.x, p2.y, reach)) return false;
  const Eigen::Matrix2d AinvT = A.inverse().transpose();
  float T[kN], gx[kN], gy[kN], dx[kN], dy[kN];
  // The template and its central-difference gradient all sample img1 at p1 plus integer
  // offsets: one bilinear weight set and a (2R+3)^2 grid instead of five samples per pixel.
  constexpr int kG = 2 * kR + 3;
  float G[kG * kG];
  const int bx = static_cast<int>(p1.x) - kR - 1, by = static_cast<int>(p1.y) - kR - 1;
  const float fx = static_cast<float>(p1.x - static_cast<int>(p1.x));
  const float fy = static_cast<float>(p1.y - static_cast<int>(p1.y));
  for (int j = 0; j < kG; ++j) {
    const std::uint8_t* r0 = img1.ptr<std::uint8_t>(by + j);
    const std::uint8_t* r1 = img1.ptr<std::uint8_t>(by + j + 1);
    for (int i = 0; i < kG; ++i) {
      const int x = bx + i;
      G[j * kG + i] = (r0[x] * (1 - fx) + r0[x + 1] * fx) * (1 - fy) + (r1[x] * (1 - fx) + r1[x + 1] * fx) * fy;
    }
  }
  double mt = 0;
  int k = 0;
  for (int j = -kR; j <= kR; ++j)
    for (int i = -kR; i <= kR; ++i, ++k) {
      const int g = (j + kR + 1) * kG + (i + kR + 1);
      T[k] = G[g];
      mt += T[k];
      const double tx = 0.5 * (G[g + 1] - G[g - 1]);
      const double ty = 0.5 * (G[g + kG] - G[g - kG]);
      // Gradient of image 2 at the aligned point, predicted from the template (ESM-style).
      gx[k] = static_cast<float>(AinvT(0, 0) * tx + AinvT(0, 1) * ty);
      gy[k] = static_cast<float>(AinvT(1, 0) * tx + AinvT(1, 1) * ty);
      dx[k] = static_cast<float>(A(0, 0) * i + A(0, 1) * j);
      dy[k] = static_cast<float>(A(1, 0) * i + A(1, 1) * j);
    }
  mt /= kN;
  double vt = 0;
  for (int q = 0; q < kN; ++q) vt += (T[q] - mt) * (T[q] - mt);
  const double st = std::sqrt(vt / kN);
  if (st < 2.0) return false;  // textureless: LK has nothing to lock on
  Eigen::Matrix2d Hs = Eigen::Matrix2d::Zero();
  for (int q = 0; q < kN; ++q) {
    Hs(0, 0) += gx[q] * gx[q]; Hs(0, 1) += gx[q] * gy[q]; Hs(1, 1) += gy[q] * gy[q];
  }
  Hs(1, 0) = Hs(0, 1);
  Hs /= st * st;
  if (Hs.determinant() < 1e-9 * Hs.trace() * Hs.trace() + 1e-12) return false;
  const Eigen::Matrix2d Hinv = Hs.inverse();
  double cx = p2.x, cy = p2.y;
  const double x0 = p2.x, y0 = p2.y;
  float I[kN];
  for (int it = 0; it < 6; ++it) {
    if (!inside(img2, cx, cy, reach)) return false;
    double mi = 0;
    for (int q = 0; q < kN; ++q) { I[q] = bilinear(img2, cx + dx[q], cy + dy[q]); mi += I[q]; }
    mi /= kN;
    double vi = 0;
    for (int q = 0; q < kN; ++q) vi += (I[q] - mi) * (I[q] - mi);
    const double si = std::sqrt(vi / kN);
    if (si < 1.0) return false;
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    for (int q = 0; q < kN; ++q) {
      const double r = (I[q] - mi) / si - (T[q] - mt) / st;
      b(0) += gx[q] / st * r;
      b(1) += gy[q] / st * r;
    }
    const Eigen::Vector2d d = -Hinv * b;
    cx += d(0);
    cy += d(1);
    if (std::hypot(cx - x0, cy - y0) > 2.0) return false;  // ran away: keep the detection
    if (d.squaredNorm() < 1e-6) break;
  }
  p2.x = cx;
  p2.y = cy;
  return true;
}

}  // namespace vision

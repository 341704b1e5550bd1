// Private to the renderer's source files (renderer.cpp, renderer_planes.cpp): constants,
// scalar helpers and the per-frame plane coefficients both the visibility pass and the
// shading pass use.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "renderer.hpp"

namespace sim {
namespace render_detail {

constexpr float kNearM = 0.005f;  // nearest distance along the optical axis that is drawn
constexpr float kFar = 1e30f;
constexpr std::size_t kNoisePad = 65536;

// log2 to about 0.01: only picks a mip level, where that error is invisible, and it is far
// cheaper than std::log2 in the per-pixel loop.
inline float fast_log2(float x) {
  std::uint32_t i;
  std::memcpy(&i, &x, sizeof(i));
  const float e = static_cast<float>(static_cast<int>((i >> 23) & 255u) - 128);
  i = (i & 0x007FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &i, sizeof(m));
  return e + (-0.34484843f * m + 2.02466578f) * m - 0.67487759f;
}

inline Eigen::Vector3d unit(const std::array<double, 3>& v) {
  Eigen::Vector3d d(v[0], v[1], v[2]);
  return d.normalized();
}

inline float lambert(const Eigen::Vector3d& n, const Eigen::Vector3d& l, double ambient, bool two_sided) {
  double c = n.dot(l);
  if (two_sided) c = std::fabs(c);
  return static_cast<float>(ambient + (1.0 - ambient) * std::max(0.0, c));
}

}  // namespace render_detail

using render_detail::fast_log2;
using render_detail::kFar;
using render_detail::kNearM;
using render_detail::kNoisePad;

// Per-frame camera-frame coefficients of one plane. With r = (x, y, 1) the undistorted ray of
// a pixel: w = n.r, depth t = dn / w, texture coordinates U = t * (a.r) + ka, V = t * (b.r) + kb.
struct Renderer::FramePlane {
  float nx, ny, nz, dn;
  float ax, ay, az, ka;
  float bx, by, bz, kb;
  float umax, vmax;
  float lod_k;
  float gain;
  int hole_count;
  float holes[kMaxOpenings][4];
  const Texture* tex;

  // Nearest-hit test: updates t_best and (u, v) if this plane is hit closer.
  inline bool hit(float x, float y, float& t_best, float& u, float& v, float& w_out) const {
    const float w = nx * x + ny * y + nz;
    const float t = dn / w;
    if (!(t > kNearM && t < t_best)) return false;
    const float uu = t * (ax * x + ay * y + az) + ka;
    if (!(uu >= 0.0f && uu <= umax)) return false;
    const float vv = t * (bx * x + by * y + bz) + kb;
    if (!(vv >= 0.0f && vv <= vmax)) return false;
    for (int h = 0; h < hole_count; ++h) {
      if (uu > holes[h][0] && uu < holes[h][2] && vv > holes[h][1] && vv < holes[h][3]) return false;
    }
    t_best = t;
    u = uu;
    v = vv;
    w_out = w;
    return true;
  }
  // Texture coordinates where a ray already known to hit this plane meets it.
  inline void eval(float x, float y, float& t, float& u, float& v, float& w) const {
    w = 1.0f / (nx * x + ny * y + nz);  // here w carries 1 / (n.r): one division per pixel
    t = dn * w;
    u = t * (ax * x + ay * y + az) + ka;
    v = t * (bx * x + by * y + bz) + kb;
  }
  // inv_w = 1 / (n.r). Footprint area in texels: t^2 / (fx fy texel^2 |n.r|).
  inline float shade_inv(float u, float v, float t, float inv_w) const {
    const float area = t * t * lod_k * std::fabs(inv_w);
    const float lod = 0.5f * fast_log2(area);
    return gain * tex->sample(u, v, lod);
  }
  inline float shade(float u, float v, float t, float w) const {
    const float area = t * t * lod_k / std::fabs(w);
    const float lod = 0.5f * fast_log2(area);
    return gain * tex->sample(u, v, lod);
  }
};

}  // namespace sim

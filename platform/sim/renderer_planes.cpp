// The renderer's geometry: the scene's planes (floor, box faces, walls with their openings),
// their per-frame camera-frame coefficients, and which plane each tile and pixel sees.
// Shading is renderer.cpp.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "renderer_internal.hpp"

namespace sim {

using render_detail::lambert;
using render_detail::unit;

void build_scene_planes(const Scenario& sc, std::vector<ScenePlane>& planes) {
  planes.clear();
  const SceneSpec& s = sc.scene;
  const Eigen::Vector3d l = unit(s.light_dir);
  int tex = 0;
  ScenePlane f;
  const double H = s.floor_half_size_m;
  f.p0 = Eigen::Vector3d(-H, -H, 0.0);
  f.width_m = f.height_m = 2.0 * H;
  f.texture = tex++;
  f.shade = lambert(f.n, l, s.ambient, false);
  f.owner = ScenePlane::Owner::kFloor;
  planes.push_back(f);
  for (std::size_t i = 0; i < s.boxes.size(); ++i) {
    const BoxSpec& b = s.boxes[i];
    const double yaw = b.yaw_deg * M_PI / 180.0;
    const Eigen::Vector3d ex(std::cos(yaw), std::sin(yaw), 0.0), ey(-std::sin(yaw), std::cos(yaw), 0.0);
    const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d c(b.center_xy_m[0], b.center_xy_m[1], b.base_z_m);
    const double hx = 0.5 * b.size_m[0], hy = 0.5 * b.size_m[1], hz = b.size_m[2];
    const int top_tex = tex++, side_tex = tex++;
    auto add = [&](const Eigen::Vector3d& p0, const Eigen::Vector3d& eu, const Eigen::Vector3d& ev, double w,
                   double h, int t) {
      ScenePlane p;
      p.p0 = p0;
      p.eu = eu;
      p.ev = ev;
      p.n = eu.cross(ev);
      p.width_m = w;
      p.height_m = h;
      p.texture = t;
      p.shade = lambert(p.n, l, s.ambient, false);
      p.owner = ScenePlane::Owner::kBox;
      p.owner_index = static_cast<int>(i);
      planes.push_back(p);
    };
    add(c + hz * ez - hx * ex - hy * ey, ex, ey, 2 * hx, 2 * hy, top_tex);
    add(c + hx * ex - hy * ey, ey, ez, 2 * hy, hz, side_tex);
    add(c - hx * ex + hy * ey, -ey, ez, 2 * hy, hz, side_tex);
    add(c + hx * ex + hy * ey, -ex, ez, 2 * hx, hz, side_tex);
    add(c - hx * ex - hy * ey, ex, ez, 2 * hx, hz, side_tex);
    if (b.base_z_m > 0.0) add(c - hx * ex + hy * ey, ex, -ey, 2 * hx, 2 * hy, side_tex);
  }
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const WallSpec& w = s.walls[i];
    const double yaw = w.yaw_deg * M_PI / 180.0;
    const Eigen::Vector3d a(std::cos(yaw), std::sin(yaw), 0.0);
    ScenePlane p;
    p.p0 = Eigen::Vector3d(w.center_xy_m[0], w.center_xy_m[1], w.base_z_m) - 0.5 * w.width_m * a;
    p.eu = a;
    p.ev = Eigen::Vector3d::UnitZ();
    p.n = p.eu.cross(p.ev);
    p.width_m = w.width_m;
    p.height_m = w.height_m;
    p.two_sided = true;
    p.texture = tex++;
    p.shade = lambert(p.n, l, s.ambient, true);
    p.owner = ScenePlane::Owner::kWall;
    p.owner_index = static_cast<int>(i);
    p.hole_count = static_cast<int>(std::min(w.openings.size(), kMaxOpenings));
    for (int h = 0; h < p.hole_count; ++h) {
      const OpeningSpec& o = w.openings[static_cast<std::size_t>(h)];
      p.holes[h][0] = 0.5 * w.width_m + o.center_m[0] - 0.5 * o.size_m[0];
      p.holes[h][2] = 0.5 * w.width_m + o.center_m[0] + 0.5 * o.size_m[0];
      p.holes[h][1] = o.center_m[1] - w.base_z_m - 0.5 * o.size_m[1];
      p.holes[h][3] = o.center_m[1] - w.base_z_m + 0.5 * o.size_m[1];
    }
    planes.push_back(p);
  }
}

// Marks the tiles whose normalised-coordinate box overlaps the plane's projection (its corners
// clipped to the near plane), so each pixel tests only planes that can cover it.
void Renderer::mark_tiles(int slot, const ScenePlane& p, const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& C_w) {
  const Eigen::Matrix3d R_cw = R_wc.transpose();
  Eigen::Vector3d in[4];
  in[0] = R_cw * (p.p0 - C_w);
  in[1] = R_cw * (p.p0 + p.width_m * p.eu - C_w);
  in[2] = R_cw * (p.p0 + p.width_m * p.eu + p.height_m * p.ev - C_w);
  in[3] = R_cw * (p.p0 + p.height_m * p.ev - C_w);
  const double zn = kNearM;
  double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
  int count = 0;
  double poly_x[5], poly_y[5];
  auto add = [&](const Eigen::Vector3d& q) {
    const double x = q.x() / q.z(), y = q.y() / q.z();
    poly_x[count] = x;
    poly_y[count] = y;
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
    ++count;
  };
  // Sutherland-Hodgman against z >= near, one edge at a time.
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % 4];
    const bool ia = a.z() >= zn, ib = b.z() >= zn;
    if (ia) add(a);
    if (ia != ib) add(a + (b - a) * ((zn - a.z()) / (b.z() - a.z())));
  }
  if (count == 0) return;
  // Orientation of the (convex) projected polygon, for the separating-edge test below.
  double area2 = 0.0;
  for (int i = 0; i < count; ++i) {
    const int j = (i + 1) % count;
    area2 += poly_x[i] * poly_y[j] - poly_x[j] * poly_y[i];
  }
  const double orient = area2 >= 0.0 ? 1.0 : -1.0;
  const std::uint64_t bit = 1ULL << slot;
  const std::size_t n_tiles = tile_mask_.size();
  for (std::size_t t = 0; t < n_tiles; ++t) {
    const float* bx = &tile_box_[t * 4];
    if (bx[1] < xmin || bx[0] > xmax || bx[3] < ymin || bx[2] > ymax) continue;
    // Skip tiles wholly outside one polygon edge: the bounding box of a slanted face is much
    // larger than the face, and every spurious candidate costs per-pixel tests.
    bool outside = false;
    for (int i = 0; i < count && !outside && count >= 3; ++i) {
      const int j = (i + 1) % count;
      const double ex = poly_x[j] - poly_x[i], ey = poly_y[j] - poly_y[i];
      bool all_out = true;
      for (int c = 0; c < 4 && all_out; ++c) {
        const double cx = bx[c & 1] - poly_x[i], cy = bx[2 + (c >> 1)] - poly_y[i];
        all_out = orient * (ex * cy - ey * cx) < 0.0;
      }
      outside = all_out;
    }
    if (!outside) tile_mask_[t] |= bit;
  }
}

void Renderer::prepare_planes(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& C_w, float gain) {
  std::fill(tile_mask_.begin(), tile_mask_.end(), 0ULL);
  frame_plane_count_ = 0;
  const double fxfy = cam_.fx() * cam_.fy();
  for (std::size_t i = 0; i < planes_.size(); ++i) {
    const ScenePlane& p = planes_[i];
    const Eigen::Vector3d rel = C_w - p.p0;
    const double side = p.n.dot(rel);
    if (!p.two_sided && side <= 0.0) continue;  // back face
    if (std::fabs(side) < 1e-9) continue;       // camera in the plane: sees it edge-on
    const Texture& tex = textures_[static_cast<std::size_t>(p.texture)];
    const double inv_texel = 1.0 / tex.texel_m();
    const Eigen::Vector3d n_c = R_wc.transpose() * p.n;
    const Eigen::Vector3d a_c = R_wc.transpose() * p.eu * inv_texel;
    const Eigen::Vector3d b_c = R_wc.transpose() * p.ev * inv_texel;
    FramePlane& f = frame_planes_[static_cast<std::size_t>(frame_plane_count_)];
    f.nx = static_cast<float>(n_c.x());
    f.ny = static_cast<float>(n_c.y());
    f.nz = static_cast<float>(n_c.z());
    f.dn = static_cast<float>(-side);
    f.ax = static_cast<float>(a_c.x());
    f.ay = static_cast<float>(a_c.y());
    f.az = static_cast<float>(a_c.z());
    f.ka = static_cast<float>(p.eu.dot(rel) * inv_texel);
    f.bx = static_cast<float>(b_c.x());
    f.by = static_cast<float>(b_c.y());
    f.bz = static_cast<float>(b_c.z());
    f.kb = static_cast<float>(p.ev.dot(rel) * inv_texel);
    f.umax = static_cast<float>(p.width_m * inv_texel);
    f.vmax = static_cast<float>(p.height_m * inv_texel);
    f.lod_k = static_cast<float>(1.0 / (fxfy * tex.texel_m() * tex.texel_m()));
    f.gain = gain * p.shade;
    f.hole_count = p.hole_count;
    for (int h = 0; h < p.hole_count; ++h) {
      for (int k = 0; k < 4; ++k) f.holes[h][k] = static_cast<float>(p.holes[h][k] * inv_texel);
    }
    f.tex = &tex;
    mark_tiles(frame_plane_count_, p, R_wc, C_w);
    ++frame_plane_count_;
  }
}

int Renderer::tile_candidates(int tx, int ty, int* cand) const {
  const std::uint64_t mask = tile_mask_[static_cast<std::size_t>(ty * tiles_x_ + tx)];
  int n = 0;
  for (std::uint64_t m = mask; m != 0 && n < kMaxPlanes; m &= m - 1) cand[n++] = __builtin_ctzll(m);
  return n;
}

// True if plane `slot` is what every pixel of the tile sees: the tile's normalised-coordinate
// box (which includes a margin) has all four corners on the plane (the projection of a convex
// polygon is convex, so the box lies inside) and clear of its holes, and it is nearer than every
// other candidate at the four corners. 1/depth of a plane is linear in the ray (n.r / dn), so
// "nearer at the corners" means nearer over the whole box.
bool Renderer::tile_covered_by(int slot, const int* cand, int n, int tx, int ty) const {
  const FramePlane& f = frame_planes_[static_cast<std::size_t>(slot)];
  const float* b = &tile_box_[static_cast<std::size_t>((ty * tiles_x_ + tx) * 4)];
  float cu[4], cv[4];
  for (int c = 0; c < 4; ++c) {
    const float x = b[c & 1], y = b[2 + (c >> 1)];
    float t = kFar, u, v, w;
    if (!f.hit(x, y, t, u, v, w)) return false;
    cu[c] = u;
    cv[c] = v;
    const float inv_t = 1.0f / t;
    for (int k = 0; k < n; ++k) {
      if (cand[k] == slot) continue;
      const FramePlane& g = frame_planes_[static_cast<std::size_t>(cand[k])];
      const float inv_tg = (g.nx * x + g.ny * y + g.nz) / g.dn;
      // Margin: a plane sharing an edge (box top vs side) must not be called hidden.
      if (!(inv_t > inv_tg * 1.0001f + 1e-6f)) return false;
    }
  }
  // A wall's opening: the box maps onto the plane as the convex quad of the corners' (u, v),
  // so the tile is clear of a hole when all four corners lie beyond one of its sides (with
  // half a texel to spare for rounding). Otherwise the tile is resolved pixel by pixel.
  for (int h = 0; h < f.hole_count; ++h) {
    const float* r = f.holes[h];
    constexpr float m = 0.5f;
    bool left = true, right = true, below = true, above = true;
    for (int c = 0; c < 4; ++c) {
      left = left && cu[c] < r[0] - m;
      right = right && cu[c] > r[2] + m;
      below = below && cv[c] < r[1] - m;
      above = above && cv[c] > r[3] + m;
    }
    if (!(left || right || below || above)) return false;
  }
  return true;
}

// Pass 1: which plane each pixel centre sees (nearest hit among the tile's candidates).
void Renderer::visibility_tile(int tx, int ty) {
  int cand[kMaxPlanes];
  const int n = tile_candidates(tx, ty, cand);
  const int W = cam_.width_px(), H = cam_.height_px();
  const int x0 = tx * kTile, x1 = std::min(W, x0 + kTile);
  const int y0 = ty * kTile, y1 = std::min(H, y0 + kTile);
  tile_uniform_[static_cast<std::size_t>(ty * tiles_x_ + tx)] = 0;
  for (int k = 0; k < n; ++k) {
    if (!tile_covered_by(cand[k], cand, n, tx, ty)) continue;
    tile_uniform_[static_cast<std::size_t>(ty * tiles_x_ + tx)] = 1;
    for (int y = y0; y < y1; ++y) {
      std::memset(&ids_[static_cast<std::size_t>(y * W + x0)], cand[k], static_cast<std::size_t>(x1 - x0));
    }
    return;
  }
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * W + x);
      float t = kFar, u, v, w;
      int best = -1;
      for (int k = 0; k < n; ++k) {
        if (frame_planes_[static_cast<std::size_t>(cand[k])].hit(ray_x_[i], ray_y_[i], t, u, v, w)) best = cand[k];
      }
      ids_[i] = static_cast<std::int8_t>(best);
    }
  }
}

}  // namespace sim

#include "renderer.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <system_error>
#include <thread>

#include "fsw/simd_dispatch.hpp"
#include "rng.hpp"

namespace sim {
namespace {

// The per-pixel shading loop gets an AVX2 clone on x86-64 (the baseline SSE2 build has no
// 32-bit lane multiply, which the texel addressing needs); fsw/simd_dispatch.hpp decides, and
// every path gives the same frames bit for bit.
#define SIM_HOT_KERNEL FSW_SIMD_KERNEL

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

Eigen::Vector3d unit(const std::array<double, 3>& v) {
  Eigen::Vector3d d(v[0], v[1], v[2]);
  return d.normalized();
}

float lambert(const Eigen::Vector3d& n, const Eigen::Vector3d& l, double ambient, bool two_sided) {
  double c = n.dot(l);
  if (two_sided) c = std::fabs(c);
  return static_cast<float>(ambient + (1.0 - ambient) * std::max(0.0, c));
}

}  // namespace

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

// The helper thread and the row counter both threads claim from. A job is one pass over all
// tile rows; `claim` holds (job generation << 32 | next row) so a helper that wakes late for an
// old job can never take a row of the next one (its compare-exchange sees a new generation).
struct Renderer::Helper {
  std::mutex mu;
  std::condition_variable cv_start;  // a new job or stop (helper waits)
  std::condition_variable cv_done;   // the last row of the job is finished (caller waits)
  std::thread thread;
  bool stop = false;
  std::uint32_t gen = 0;  // under mu
  PassArgs args;          // under mu
  std::atomic<std::uint64_t> claim{0};
  std::atomic<int> done{0};
};

Renderer::Renderer() = default;

Renderer::~Renderer() {
  if (helper_ && helper_->thread.joinable()) {
    {
      std::lock_guard<std::mutex> lk(helper_->mu);
      helper_->stop = true;
    }
    helper_->cv_start.notify_all();
    helper_->thread.join();
  }
}

int Renderer::threads() const { return helper_ && helper_->thread.joinable() && threads_wanted_ > 1 ? 2 : 1; }

bool Renderer::start_helper() {
  if (helper_) return true;
  helper_.reset(new Helper());
  try {
    helper_->thread = std::thread(&Renderer::helper_main, this);
  } catch (const std::system_error&) {
    helper_.reset();  // no second thread: render on the caller's thread alone
    return false;
  }
  return true;
}

void Renderer::helper_main() {
  Helper& h = *helper_;
  std::uint32_t seen = 0;
  for (;;) {
    PassArgs a;
    std::uint32_t gen = 0;
    {
      std::unique_lock<std::mutex> lk(h.mu);
      h.cv_start.wait(lk, [&] { return h.stop || h.gen != seen; });
      if (h.stop) return;
      seen = gen = h.gen;
      a = h.args;
    }
    work_rows(a, gen);
  }
}

// Claims tile rows of job `gen` until none is left; each claimed row is done exactly once.
// Bounded: every failed compare-exchange means the other thread claimed a row or a newer job
// started, so there are at most 2 x rows + 1 attempts.
void Renderer::work_rows(const PassArgs& a, std::uint32_t gen) {
  Helper& h = *helper_;
  const int rows = tiles_y_;  // fixed after init()
  std::uint64_t v = h.claim.load(std::memory_order_acquire);
  for (int attempt = 0; attempt <= 2 * rows; ++attempt) {
    if (static_cast<std::uint32_t>(v >> 32) != gen) return;
    const int row = static_cast<int>(v & 0xFFFFFFFFu);
    if (row >= rows) return;
    if (!h.claim.compare_exchange_strong(v, v + 1, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
    if (a.pass == Pass::kVisibility) {
      for (int tx = 0; tx < tiles_x_; ++tx) visibility_tile(tx, row);
    } else {
      for (int tx = 0; tx < tiles_x_; ++tx) shade_tile(tx, row, a.out, a.bg, a.noise);
    }
    // Release: this row's pixels are visible to whoever sees the count.
    if (h.done.fetch_add(1, std::memory_order_acq_rel) + 1 == rows) {
      std::lock_guard<std::mutex> lk(h.mu);
      h.cv_done.notify_all();
    }
    v = h.claim.load(std::memory_order_acquire);
  }
}

// One pass over every tile row, shared with the helper when there is one. Returns when every
// row is done (the shading pass reads the neighbours' visibility across row boundaries).
void Renderer::run_pass(const PassArgs& a) {
  if (threads() < 2) {
    for (int ty = 0; ty < tiles_y_; ++ty) {
      for (int tx = 0; tx < tiles_x_; ++tx) {
        if (a.pass == Pass::kVisibility) visibility_tile(tx, ty);
        else shade_tile(tx, ty, a.out, a.bg, a.noise);
      }
    }
    return;
  }
  Helper& h = *helper_;
  std::uint32_t gen = 0;
  {
    std::lock_guard<std::mutex> lk(h.mu);
    gen = ++h.gen;
    if (gen == 0) gen = ++h.gen;  // 0 is the helper's "nothing seen yet"
    h.args = a;
    h.done.store(0, std::memory_order_relaxed);
    h.claim.store(static_cast<std::uint64_t>(gen) << 32, std::memory_order_release);
  }
  h.cv_start.notify_one();
  work_rows(a, gen);
  if (h.done.load(std::memory_order_acquire) < tiles_y_) {
    std::unique_lock<std::mutex> lk(h.mu);
    h.cv_done.wait(lk, [&] { return h.done.load(std::memory_order_acquire) >= tiles_y_; });
  }
}

bool Renderer::init(const Scenario& sc, std::string* err) {
  ready_ = false;
  const ScenarioError v = validate_scenario(sc);
  if (!v.ok) {
    if (err) *err = v.text();
    return false;
  }
  sc_ = sc;
  cam_ = CameraModel::from_spec(sc.camera);
  build_scene_planes(sc, planes_);
  if (planes_.size() > static_cast<std::size_t>(kMaxPlanes)) {
    if (err) *err = "scene.boxes/walls: more than 64 planes";
    return false;
  }
  // Texture order matches build_scene_planes: floor, then top/side per box, then walls.
  std::vector<const TextureSpec*> specs;
  specs.push_back(&sc.scene.floor);
  for (const auto& b : sc.scene.boxes) {
    specs.push_back(&b.top);
    specs.push_back(&b.side);
  }
  for (const auto& w : sc.scene.walls) specs.push_back(&w.texture);
  textures_.assign(specs.size(), Texture());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    // Each surface gets its own stream: the same kind on two surfaces still looks different.
    if (!textures_[i].build(*specs[i], stream_seed(sc.seed, 100 + i), err)) return false;
  }
  const int W = cam_.width_px(), Hh = cam_.height_px();
  // +4: a partial quad at the frame's last pixel reads up to three entries past it.
  ray_x_.assign(static_cast<std::size_t>(W * Hh) + 4, 0.0f);
  ray_y_.assign(static_cast<std::size_t>(W * Hh) + 4, 0.0f);
  for (int y = 0; y < Hh; ++y) {
    for (int x = 0; x < W; ++x) {
      const Eigen::Vector2d n = cam_.pixel_to_normalized(x, y);
      ray_x_[static_cast<std::size_t>(y * W + x)] = static_cast<float>(n.x());
      ray_y_[static_cast<std::size_t>(y * W + x)] = static_cast<float>(n.y());
    }
  }
  sub_dx_ = static_cast<float>(0.25 / cam_.fx());
  sub_dy_ = static_cast<float>(0.25 / cam_.fy());
  tiles_x_ = (W + kTile - 1) / kTile;
  tiles_y_ = (Hh + kTile - 1) / kTile;
  tile_box_.assign(static_cast<std::size_t>(tiles_x_ * tiles_y_ * 4), 0.0f);
  tile_mask_.assign(static_cast<std::size_t>(tiles_x_ * tiles_y_), 0);
  const float mx = static_cast<float>(0.75 / cam_.fx()), my = static_cast<float>(0.75 / cam_.fy());
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      float xmin = kFar, xmax = -kFar, ymin = kFar, ymax = -kFar;
      for (int y = ty * kTile; y < std::min(Hh, (ty + 1) * kTile); ++y) {
        for (int x = tx * kTile; x < std::min(W, (tx + 1) * kTile); ++x) {
          const std::size_t i = static_cast<std::size_t>(y * W + x);
          xmin = std::min(xmin, ray_x_[i]);
          xmax = std::max(xmax, ray_x_[i]);
          ymin = std::min(ymin, ray_y_[i]);
          ymax = std::max(ymax, ray_y_[i]);
        }
      }
      float* b = &tile_box_[static_cast<std::size_t>((ty * tiles_x_ + tx) * 4)];
      b[0] = xmin - mx;
      b[1] = xmax + mx;
      b[2] = ymin - my;
      b[3] = ymax + my;
    }
  }
  noise_table_.assign(static_cast<std::size_t>(W * Hh) + kNoisePad + 4, 0.0f);
  Rng rng(stream_seed(sc.seed, 0xCA3E7Au));
  for (auto& n : noise_table_) n = static_cast<float>(rng.normal() * sc.camera.noise_dn);
  frame_planes_.reset(new FramePlane[kMaxPlanes]);
  ids_.assign(static_cast<std::size_t>(W * Hh), -1);
  tile_uniform_.assign(static_cast<std::size_t>(tiles_x_ * tiles_y_), 0);
  if (threads_wanted_ > 1) (void)start_helper();  // false: one thread, same frames
  ready_ = true;
  return true;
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

// 2 x 2 supersampled value of a pixel on a boundary between surfaces (anti-aliased edges).
float Renderer::shade_edge_pixel(float rx, float ry, const int* cand, int n_cand, float bg) const {
  const float ox[4] = {-sub_dx_, sub_dx_, -sub_dx_, sub_dx_};
  const float oy[4] = {-sub_dy_, -sub_dy_, sub_dy_, sub_dy_};
  float acc = 0.0f;
  for (int s = 0; s < 4; ++s) {
    float t = kFar, u = 0, v = 0, w = 1;
    int best = -1;
    for (int k = 0; k < n_cand; ++k) {
      if (frame_planes_[static_cast<std::size_t>(cand[k])].hit(rx + ox[s], ry + oy[s], t, u, v, w)) best = cand[k];
    }
    // A sub-sample covers a quarter pixel: its footprint is a quarter of the area.
    acc += best < 0 ? bg : frame_planes_[static_cast<std::size_t>(best)].shade(u, v, t, 4.0f * w);
  }
  return 0.25f * acc;
}

inline v4f load4(const float* p) {
  v4f v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

// fast_log2 on four lanes.
inline v4f fast_log2_v(v4f x) {
  v4i i = (v4i)x;  // same-size vector cast: a bit reinterpretation
  const v4f e = __builtin_convertvector(((i >> 23) & 255) - 128, v4f);
  i = (i & 0x007FFFFF) | 0x3F800000;
  const v4f m = (v4f)i;
  return e + (-0.34484843f * m + 2.02466578f) * m - 0.67487759f;
}

// Four pixels of a run from index i (geometry, mip level, filtered texel, noise, rounding).
// Always inlined so it is compiled for whichever target shade_run's clone is built for (a
// separate function would stay at the baseline ISA).
template <class Plane>
__attribute__((always_inline)) inline v4i shade_quad(const Plane& f, const Texture& tex, const float* __restrict rxs,
                                                     const float* __restrict rys, const float* __restrict noise, long i) {
  const v4f rx = load4(rxs + i), ry = load4(rys + i);
  const v4f inv_w = 1.0f / (f.nx * rx + f.ny * ry + f.nz);
  const v4f t = f.dn * inv_w;
  const v4f u = t * (f.ax * rx + f.ay * ry + f.az) + f.ka;
  const v4f v = t * (f.bx * rx + f.by * ry + f.bz) + f.kb;
  const v4f area = t * t * f.lod_k * inv_w;
  const v4f area_abs = area < 0.0f ? -area : area;
  const v4f lod = 0.5f * fast_log2_v(area_abs);
  v4f val = f.gain * tex.sample4(u, v, lod);
  if (noise != nullptr) val += load4(noise + i);
  val = val < 0.0f ? 0.0f : val;
  val = val > 255.0f ? 255.0f : val;
  return __builtin_convertvector(val + 0.5f, v4i);
}

// Shades pixels [xa, xb) of row y, all known to see plane f away from any edge. Geometry
// (depth, texture coordinates, mip level) and the texture filtering are computed four pixels
// at a time (Texture::sample4); only the texel reads are per pixel.
SIM_HOT_KERNEL void Renderer::shade_run(const FramePlane& fp, int y, int xa, int xb, std::uint8_t* __restrict out,
                         const float* __restrict noise) const {
  const FramePlane f = fp;
  const Texture& tex = *f.tex;
  const long W = cam_.width_px();
  const float* __restrict rxs = ray_x_.data();
  const float* __restrict rys = ray_y_.data();
  // Four pixels from index i: lanes past the run are computed and not stored (the ray and
  // noise tables are padded so those reads stay inside them; sample4 keeps any value in range).
  int x = xa;
  for (; x + 4 <= xb; x += 4) {
    const long i = y * W + x;
    const v4i q = shade_quad(f, tex, rxs, rys, noise, i);
    for (int k = 0; k < 4; ++k) out[i + k] = static_cast<std::uint8_t>(q[k]);
  }
  if (xb - x >= 2) {
    // Two or three left: one partial quad is cheaper than as many scalar pixels.
    const long i = y * W + x;
    const v4i q = shade_quad(f, tex, rxs, rys, noise, i);
    for (int k = 0; k < xb - x; ++k) out[i + k] = static_cast<std::uint8_t>(q[k]);
    return;
  }
  for (; x < xb; ++x) {
    const long i = y * W + x;
    const float rx = rxs[i], ry = rys[i];
    const float inv_w = 1.0f / (f.nx * rx + f.ny * ry + f.nz);
    const float t = f.dn * inv_w;
    const float u = t * (f.ax * rx + f.ay * ry + f.az) + f.ka;
    const float v = t * (f.bx * rx + f.by * ry + f.bz) + f.kb;
    const float lod = 0.5f * fast_log2(t * t * f.lod_k * std::fabs(inv_w));
    float value = f.gain * tex.sample(u, v, lod);
    if (noise != nullptr) value += noise[i];
    value = value < 0.0f ? 0.0f : (value > 255.0f ? 255.0f : value);
    out[i] = static_cast<std::uint8_t>(value + 0.5f);
  }
}

// Pass 2: shade. A pixel whose 4-neighbours all see the same plane is shaded once at its
// centre (in runs along the row); otherwise it straddles an edge and is supersampled.
// Buffers are reached through restrict-qualified locals: the 8-bit output may otherwise alias
// everything, and the compiler would reload every field after each pixel store.
void Renderer::shade_tile(int tx, int ty, std::uint8_t* out_frame, float bg, const float* noise_frame) {
  int cand[kMaxPlanes];
  const int n = tile_candidates(tx, ty, cand);
  const int W = cam_.width_px(), H = cam_.height_px();
  const int x0 = tx * kTile, x1 = std::min(W, x0 + kTile);
  const int y0 = ty * kTile, y1 = std::min(H, y0 + kTile);
  std::uint8_t* __restrict out = out_frame;
  const float* __restrict noise = noise_frame;
  const std::int8_t* __restrict ids = ids_.data();
  const FramePlane* __restrict planes = frame_planes_.get();
  bool edge[kTile];
  // In a tile that lies wholly inside one plane only the border ring can touch an edge
  // (through a neighbouring tile); interior pixels skip the neighbour test.
  const bool uniform = tile_uniform_[static_cast<std::size_t>(ty * tiles_x_ + tx)] != 0;
  for (int y = y0; y < y1; ++y) {
    const long up = y > 0 ? -W : 0, down = y + 1 < H ? W : 0;
    const long row = static_cast<long>(y) * W;
    const bool ring_row = !uniform || y == y0 || y == y1 - 1;
    if (!ring_row && x1 - x0 >= 3) {
      // Interior row of a uniform tile: only the two border pixels can be on an edge; the
      // others (and the border pixels that are not) are one run.
      const int id = ids[row + x0];
      const int ends[2] = {x0, x1 - 1};
      bool end_edge[2];
      for (int e = 0; e < 2; ++e) {
        const long i = row + ends[e];
        const long left = ends[e] > 0 ? -1 : 0, right = ends[e] + 1 < W ? 1 : 0;
        end_edge[e] = (ids[i + left] != id) | (ids[i + right] != id) | (ids[i + up] != id) | (ids[i + down] != id);
      }
      shade_run(planes[id], y, end_edge[0] ? x0 + 1 : x0, end_edge[1] ? x1 - 1 : x1, out, noise);
      for (int e = 0; e < 2; ++e) {
        if (!end_edge[e]) continue;
        const long i = row + ends[e];
        float value = shade_edge_pixel(ray_x_[static_cast<std::size_t>(i)], ray_y_[static_cast<std::size_t>(i)], cand, n, bg);
        if (noise != nullptr) value += noise[i];
        value = value < 0.0f ? 0.0f : (value > 255.0f ? 255.0f : value);
        out[i] = static_cast<std::uint8_t>(value + 0.5f);
      }
      continue;
    }
    for (int x = x0; x < x1; ++x) {
      if (!ring_row && x != x0 && x != x1 - 1) {
        edge[x - x0] = false;
        continue;
      }
      const long i = row + x;
      const int id = ids[i];
      const long left = x > 0 ? -1 : 0, right = x + 1 < W ? 1 : 0;
      edge[x - x0] = (ids[i + left] != id) | (ids[i + right] != id) | (ids[i + up] != id) | (ids[i + down] != id);
    }
    int x = x0;
    while (x < x1) {
      const long i = row + x;
      const int id = ids[i];
      if (edge[x - x0] || id < 0) {
        float value = edge[x - x0] ? shade_edge_pixel(ray_x_[static_cast<std::size_t>(i)], ray_y_[static_cast<std::size_t>(i)], cand, n, bg) : bg;
        if (noise != nullptr) value += noise[i];
        value = value < 0.0f ? 0.0f : (value > 255.0f ? 255.0f : value);
        out[i] = static_cast<std::uint8_t>(value + 0.5f);
        ++x;
        continue;
      }
      int xe = x + 1;
      while (xe < x1 && !edge[xe - x0] && ids[row + xe] == id) ++xe;
      shade_run(planes[id], y, x, xe, out, noise);
      x = xe;
    }
  }
}

bool Renderer::render_camera(const Eigen::Matrix3d& R_wc, const Eigen::Vector3d& C_w, double exposure_us,
                             std::uint32_t frame_index, std::uint8_t* out, std::size_t capacity) {
  if (!ready_ || out == nullptr || capacity < frame_bytes()) return false;
  if (!std::isfinite(exposure_us) || exposure_us <= 0.0 || !C_w.allFinite() || !R_wc.allFinite()) return false;
  const float gain = static_cast<float>(sc_.camera.gain * exposure_us / sc_.camera.exposure_us);
  prepare_planes(R_wc, C_w, gain);
  const float bg = static_cast<float>(sc_.scene.background_dn) * gain;
  std::uint64_t h = stream_seed(sc_.seed ^ 0x5EEDu, frame_index);
  // Each frame reads the noise table from a seeded offset: fresh-looking noise per frame with
  // no per-frame random number generation.
  const float* noise = noise_enabled_ ? noise_table_.data() + (splitmix64(h) % kNoisePad) : nullptr;
  PassArgs a;
  a.pass = Pass::kVisibility;
  run_pass(a);
  a.pass = Pass::kShade;
  a.out = out;
  a.bg = bg;
  a.noise = noise;
  run_pass(a);
  return true;
}

bool Renderer::render_body(const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& p_wb, double exposure_us,
                           std::uint32_t frame_index, std::uint8_t* out, std::size_t capacity) {
  Eigen::Matrix3d R_wc;
  Eigen::Vector3d C_w;
  cam_.camera_pose(R_wb, p_wb, R_wc, C_w);
  return render_camera(R_wc, C_w, exposure_us, frame_index, out, capacity);
}

}  // namespace sim

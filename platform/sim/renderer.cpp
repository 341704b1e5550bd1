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
#include "renderer_internal.hpp"
#include "rng.hpp"

namespace sim {

// The per-pixel shading loop gets an AVX2 clone on x86-64 (the baseline SSE2 build has no
// 32-bit lane multiply, which the texel addressing needs); fsw/simd_dispatch.hpp decides, and
// every path gives the same frames bit for bit.
#define SIM_HOT_KERNEL FSW_SIMD_KERNEL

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
  // Box sides and walls are vertical (their v axis runs up): photographs on them stand upright,
  // and on a wall read as printed from its normal's side (texture.hpp ImageRows).
  std::vector<const TextureSpec*> specs;
  std::vector<Texture::ImageRows> rows;
  specs.push_back(&sc.scene.floor);
  rows.push_back(Texture::ImageRows::kAlongV);
  for (const auto& b : sc.scene.boxes) {
    specs.push_back(&b.top);
    rows.push_back(Texture::ImageRows::kAlongV);
    specs.push_back(&b.side);
    rows.push_back(Texture::ImageRows::kUpright);
  }
  for (const auto& w : sc.scene.walls) {
    specs.push_back(&w.texture);
    rows.push_back(Texture::ImageRows::kUprightFacingNormal);
  }
  textures_.assign(specs.size(), Texture());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    // Each surface gets its own stream: the same kind on two surfaces still looks different.
    if (!textures_[i].build(*specs[i], stream_seed(sc.seed, 100 + i), err, rows[i])) return false;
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

#include "matcher.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "fsw/simd_dispatch.hpp"

namespace vision {
namespace {
constexpr std::int32_t kBig = 1 << 20;
}

// The two scans spend their time in gate tests and 256-bit Hamming distances. The x86-64
// baseline has no popcount instruction (GCC calls a libgcc routine per 64-bit word), so on
// x86-64 the scans also get AVX2 and POPCNT clones; aarch64 has a native popcount. The choice
// is fsw/simd_dispatch.hpp's; every build gives the same matches.
#define VISION_MATCH_KERNEL FSW_SIMD_POPCOUNT_KERNEL

bool Matcher::init(int max_features, const MatcherParams& p) {
  if (max_features < 1 || p.max_hamming < 1 || p.max_hamming > 256 || p.ratio <= 0.f || p.ratio > 1.f) return false;
  p_ = p;
  max_ = max_features;
  const auto n = static_cast<std::size_t>(max_features);
  best_a_.assign(n, 0);
  best_a_idx_.assign(n, -1);
  second_a_.assign(n, 0);
  best_b_.assign(n, 0);
  best_b_idx_.assign(n, -1);
  wbest_a_.assign(n, 0);
  wbest_a_idx_.assign(n, -1);
  wsecond_a_.assign(n, 0);
  wbest_b_.assign(n, 0);
  wbest_b_idx_.assign(n, -1);
  window_match_a_.assign(n, 0);
  taken_b_.assign(n, 0);
  const auto cells = static_cast<std::size_t>(kMaxGridSide * kMaxGridSide);
  cell_start_.assign(cells + 1, 0);
  cell_fill_.assign(cells, 0);
  order_.assign(n, 0);
  cell_of_.assign(n, 0);
  gx_.assign(n, 0.f);
  gy_.assign(n, 0.f);
  gsign_.assign(n, 0);
  glevel_.assign(n, 0);
  gdesc_.assign(n * kDescWords, 0);
  gate_.assign(n, 0);
  return true;
}

namespace {
// Lowest distance, second lowest (a tie counts as the second), lowest index on ties.
template <typename BestT>
__attribute__((always_inline)) inline void keep_best(std::int32_t d, int j, BestT& best) {
  if (d < best.b1) {
    best.b2 = best.b1;
    best.b1 = d;
    best.bi = j;
  } else if (d == best.b1) {
    best.b2 = d;
    best.bi = std::min(best.bi, static_cast<std::int32_t>(j));
  } else if (d < best.b2) {
    best.b2 = d;
  }
}
}  // namespace

// Records distance d between a[i] and b[j] (keep_best), and the best i for j (i is visited in
// increasing order, so a strict '<' keeps the lowest i on ties).
__attribute__((always_inline)) inline void Matcher::note(std::int32_t d, int i, int j, Best& best) {
  keep_best(d, j, best);
  if (d < best_b_[j]) { best_b_[j] = d; best_b_idx_[j] = i; }
}

// The same bookkeeping for the candidates inside a pose window.
__attribute__((always_inline)) inline void Matcher::note_window(std::int32_t d, int i, int j, Best& best) {
  keep_best(d, j, best);
  if (d < wbest_b_[j]) { wbest_b_[j] = d; wbest_b_idx_[j] = i; }
}

__attribute__((always_inline)) inline void Matcher::consider(const Feature& a, int i, const Feature& b, int j, Best& best) {
  if (a.sign != b.sign) return;
  if (std::abs(static_cast<int>(a.level) - static_cast<int>(b.level)) > p_.max_scale_diff) return;
  ++comparisons_last_;
  note(hamming(a, b), i, j, best);
}

VISION_MATCH_KERNEL void Matcher::scan_all(const Feature* fa, int na, const Feature* fb, int nb) {
  for (int i = 0; i < na; ++i) {
    Best best{kBig, kBig, -1};
    for (int j = 0; j < nb; ++j) consider(fa[i], i, fb[j], j, best);
    best_a_[i] = best.b1;
    second_a_[i] = best.b2;
    best_a_idx_[i] = best.bi;
  }
}

void Matcher::build_grid(const Feature* fb, int nb, float radius_px) {
  float x0 = fb[0].x, x1 = fb[0].x, y0 = fb[0].y, y1 = fb[0].y;
  for (int j = 1; j < nb; ++j) {
    x0 = std::min(x0, fb[j].x); x1 = std::max(x1, fb[j].x);
    y0 = std::min(y0, fb[j].y); y1 = std::max(y1, fb[j].y);
  }
  // Cells at least one radius wide, and few enough to fit the fixed grid.
  const float extent = std::max(x1 - x0, y1 - y0);
  cell_px_ = std::max(radius_px, extent / static_cast<float>(kMaxGridSide - 1) + 1e-3f);
  min_x_ = x0;
  min_y_ = y0;
  gw_ = std::min(kMaxGridSide, static_cast<int>((x1 - x0) / cell_px_) + 1);
  gh_ = std::min(kMaxGridSide, static_cast<int>((y1 - y0) / cell_px_) + 1);
  const int cells = gw_ * gh_;
  std::fill(cell_start_.begin(), cell_start_.begin() + cells + 1, 0);
  for (int j = 0; j < nb; ++j) {
    const int cx = std::min(gw_ - 1, static_cast<int>((fb[j].x - x0) / cell_px_));
    const int cy = std::min(gh_ - 1, static_cast<int>((fb[j].y - y0) / cell_px_));
    cell_of_[j] = cy * gw_ + cx;
    ++cell_start_[cell_of_[j] + 1];
  }
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  for (int c = 0; c < cells; ++c) cell_fill_[c] = cell_start_[c];
  for (int j = 0; j < nb; ++j) order_[cell_fill_[cell_of_[j]]++] = j;
  for (int k = 0; k < nb; ++k) {
    const Feature& f = fb[order_[k]];
    gx_[k] = f.x;
    gy_[k] = f.y;
    gsign_[k] = f.sign;
    glevel_[k] = f.level;
    for (int w = 0; w < kDescWords; ++w) gdesc_[static_cast<std::size_t>(k) * kDescWords + w] = f.desc[w];
  }
}

VISION_MATCH_KERNEL void Matcher::scan_grid(const Feature* fa, int na, const Feature* fb, int nb, float radius_px,
                                             const PoseWindow* windows) {
  build_grid(fb, nb, radius_px);
  const float r2 = radius_px * radius_px;
  // Cell range from a slightly wider square, so float rounding at the gate's rim never
  // drops a candidate the brute-force scan would have compared.
  const float reach = radius_px * 1.001f + 1e-3f;
  const float* __restrict gx = gx_.data();
  const float* __restrict gy = gy_.data();
  const std::int8_t* __restrict gsign = gsign_.data();
  const std::uint8_t* __restrict glevel = glevel_.data();
  const std::uint64_t* __restrict gdesc = gdesc_.data();
  const std::int32_t* __restrict gidx = order_.data();
  std::uint8_t* __restrict gate = gate_.data();
  const int max_scale_diff = p_.max_scale_diff;
  long comparisons = 0;
  for (int i = 0; i < na; ++i) {
    const Feature& a = fa[i];
    Best best{kBig, kBig, -1};
    Best wbest{kBig, kBig, -1};
    // Pose window: a candidate inside it is one the gate passes that also lies within the
    // window's radius of its centre (no window: a radius no distance is within).
    const float wx = windows != nullptr ? windows[i].x : 0.f, wy = windows != nullptr ? windows[i].y : 0.f;
    const float wr = windows != nullptr && windows[i].radius_px > 0.f ? windows[i].radius_px : -1.f;
    const float wr2 = wr > 0.f ? wr * wr : -1.f;
    // Cells overlapping the gate's square; a cell is >= one radius wide, so at most 3x3. The
    // cells cx0..cx1 of one grid row are consecutive in grid order: one stretch per row.
    const int cx0 = std::max(0, static_cast<int>(std::floor((a.x - reach - min_x_) / cell_px_)));
    const int cx1 = std::min(gw_ - 1, static_cast<int>(std::floor((a.x + reach - min_x_) / cell_px_)));
    const int cy0 = std::max(0, static_cast<int>(std::floor((a.y - reach - min_y_) / cell_px_)));
    const int cy1 = std::min(gh_ - 1, static_cast<int>(std::floor((a.y + reach - min_y_) / cell_px_)));
    // A feature predicted far outside the grid (off the image) has an empty cell range: the
    // row stretch below would otherwise index cells of another row or outside the grid.
    const int rows = cx0 <= cx1 ? cy1 : cy0 - 1;
    for (int cy = cy0; cy <= rows; ++cy) {
      const int k0 = cell_start_[cy * gw_ + cx0], k_end = cell_start_[cy * gw_ + cx1 + 1];
      // Two passes over the stretch: the gate tests (radius, sign, scale jump) without
      // branches, which the compiler vectorises (most candidates fail the radius), then the
      // descriptor distance for those that pass, in the same order as before.
      for (int k = k0; k < k_end; ++k) {
        const float dx = a.x - gx[k], dy = a.y - gy[k];
        const int dl = static_cast<int>(a.level) - static_cast<int>(glevel[k]);
        gate[k - k0] = static_cast<std::uint8_t>((dx * dx + dy * dy <= r2) & (gsign[k] == a.sign) &
                                                 (dl <= max_scale_diff) & (-dl <= max_scale_diff));
      }
      for (int k = k0; k < k_end; ++k) {
        if (gate[k - k0] == 0) continue;
        ++comparisons;
        const std::uint64_t* d = gdesc + static_cast<std::size_t>(k) * kDescWords;
        const std::int32_t dist = __builtin_popcountll(a.desc[0] ^ d[0]) + __builtin_popcountll(a.desc[1] ^ d[1]) +
                                  __builtin_popcountll(a.desc[2] ^ d[2]) + __builtin_popcountll(a.desc[3] ^ d[3]);
        const float ex = gx[k] - wx, ey = gy[k] - wy;
        if (ex * ex + ey * ey <= wr2) note_window(dist, i, gidx[k], wbest);
        note(dist, i, gidx[k], best);
      }
    }
    best_a_[i] = best.b1;
    second_a_[i] = best.b2;
    best_a_idx_[i] = best.bi;
    wbest_a_[i] = wbest.b1;
    wsecond_a_[i] = wbest.b2;
    wbest_a_idx_[i] = wbest.bi;
  }
  comparisons_last_ += comparisons;
  (void)nb;
}

int Matcher::match(const Feature* fa, int na, const Feature* fb, int nb, float radius_px, Match* out, int capacity) {
  return match(fa, na, fb, nb, radius_px, nullptr, out, capacity);
}

bool Matcher::on_band(const PoseWindow& w, const Feature& b) {
  if (!(w.radius_px > 0.f) || (w.band_dx == 0.f && w.band_dy == 0.f)) return true;
  const float across = (b.x - w.x) * w.band_dy - (b.y - w.y) * w.band_dx;
  return across <= w.radius_px && across >= -w.radius_px;
}

bool Matcher::window_accepts(int i) const {
  const int j = wbest_a_idx_[i];
  if (j < 0 || wbest_a_[i] > p_.max_hamming) return false;
  if (wsecond_a_[i] < kBig && static_cast<float>(wbest_a_[i]) > static_cast<float>(p_.ratio) * static_cast<float>(wsecond_a_[i]))
    return false;
  return !p_.mutual || wbest_b_idx_[j] == i;
}

int Matcher::match(const Feature* fa, int na, const Feature* fb, int nb, float radius_px, const PoseWindow* windows,
                   Match* out, int capacity) {
  window_matches_last_ = 0;
  if (fa == nullptr || fb == nullptr || out == nullptr || na < 0 || nb < 0) return 0;
  na = std::min(na, max_);
  nb = std::min(nb, max_);
  comparisons_last_ = 0;
  for (int j = 0; j < nb; ++j) { best_b_[j] = kBig; best_b_idx_[j] = -1; wbest_b_[j] = kBig; wbest_b_idx_[j] = -1; taken_b_[j] = 0; }
  const bool gated = radius_px > 0.f && nb > 0 && std::isfinite(radius_px);
  if (gated) scan_grid(fa, na, fb, nb, radius_px, windows);
  else scan_all(fa, na, fb, nb);
  // Window matches first (they take their feature of b), then, in the same order of a, the
  // gate's matches of the features without a window match, on features of b not yet taken.
  const bool windowed = gated && windows != nullptr;
  for (int i = 0; i < na; ++i) {
    window_match_a_[i] = 0;
    if (!windowed || !window_accepts(i)) continue;
    window_match_a_[i] = 1;
    taken_b_[wbest_a_idx_[i]] = 1;
  }
  int n = 0;
  for (int i = 0; i < na && n < capacity; ++i) {
    if (window_match_a_[i] != 0) {
      out[n++] = Match{i, wbest_a_idx_[i], wbest_a_[i]};
      ++window_matches_last_;
      continue;
    }
    const int j = best_a_idx_[i];
    if (j < 0 || best_a_[i] > p_.max_hamming) continue;
    if (second_a_[i] < kBig && static_cast<float>(best_a_[i]) > static_cast<float>(p_.ratio) * static_cast<float>(second_a_[i])) continue;
    if (p_.mutual && best_b_idx_[j] != i) continue;
    if (taken_b_[j] != 0) continue;
    if (windowed && !on_band(windows[i], fb[j])) continue;
    out[n++] = Match{i, j, best_a_[i]};
  }
  return n;
}

}  // namespace vision

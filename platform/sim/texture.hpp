// Mip-mapped 8-bit textures that repeat (power-of-two sides, so wrapping is a bit mask).
// Built once at start-up (procedural from the seed, or from an image file); sampled per pixel
// with a trilinear lookup whose level follows the pixel's footprint on the surface, so that a
// pixel shows the area average of the texture under it (no aliasing shimmer as the camera moves).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace sim {

// Four-lane vectors (GCC/Clang vector extensions: SSE2 on x86-64, NEON on ARM).
typedef float v4f __attribute__((vector_size(16)));
typedef int v4i __attribute__((vector_size(16)));

class Texture {
 public:
  static constexpr int kMaxLevels = 13;

  // How an image file lies on its surface. Texel rows are laid out along the surface's v axis
  // and columns along u. kAlongV: as stored (floor, box tops). On vertical surfaces v runs up
  // (+z) while a photograph's rows run down: kUpright stores it bottom row first (box sides,
  // whose u runs to the right of a viewer outside the box). A wall's u runs to the left of a
  // viewer on its normal's side (scenario.hpp): kUprightFacingNormal also stores the columns
  // right to left, so the photograph reads as printed from there. Procedural textures have no
  // up and no handedness and are stored as made in every case.
  enum class ImageRows : std::uint8_t { kAlongV, kUpright, kUprightFacingNormal };

  // Builds the texture and its mip chain. Returns false with a message on failure (missing or
  // unreadable file, bad size). Never throws.
  bool build(const TextureSpec& spec, std::uint64_t scenario_seed, std::string* err,
             ImageRows rows = ImageRows::kAlongV);

  int width() const { return w_[0]; }
  int height() const { return h_[0]; }
  int levels() const { return levels_; }
  const std::uint8_t* level_data(int l) const { return data_.data() + offset_[l]; }
  double texel_m() const { return texel_m_; }
  double mean_dn() const;

  // Trilinear sample at texel coordinates (u, v) of level 0 (texel centres at integer + 0.5),
  // with the level-of-detail `lod` (0 = finest). Wraps in both directions. Coordinates are
  // converted once to 24.8 fixed point (1/256 texel): the floor, the wrap and the next level's
  // coordinates are then shifts and masks, which is what makes a 640 x 480 frame fit in 5 ms.
  inline float sample(float u, float v, float lod) const {
    const float max_lod = static_cast<float>(levels_ - 1);
    if (lod < 0.0f) lod = 0.0f;
    if (lod > max_lod) lod = max_lod;
    int l0 = static_cast<int>(lod);
    if (l0 >= levels_ - 1) l0 = levels_ - 1;
    // Blend the two levels only across the middle 40 % of each level interval ("brilinear"):
    // still continuous in lod (no popping), at most 0.3 level sharper or softer than exact
    // trilinear, and it halves the texel reads for most pixels.
    float f = (lod - static_cast<float>(l0) - 0.3f) * 2.5f;
    if (l0 + 1 >= levels_) f = 0.0f;
    const float s = scale_[l0] * 256.0f;
    const int xf = static_cast<int>(u * s) - 128;  // minus half a texel: texel centres
    const int yf = static_cast<int>(v * s) - 128;
    if (f <= 0.0f) return static_cast<float>(bilinear_fixed(l0, xf, yf)) * (1.0f / 65536.0f);
    // Next level: coordinates halve (about the texel-centre offset).
    const int b = bilinear_fixed(l0 + 1, ((xf + 128) >> 1) - 128, ((yf + 128) >> 1) - 128);
    if (f >= 1.0f) return static_cast<float>(b) * (1.0f / 65536.0f);
    const int a = bilinear_fixed(l0, xf, yf);
    return (static_cast<float>(a) + f * static_cast<float>(b - a)) * (1.0f / 65536.0f);
  }

  // sample() for four pixels at once, lane k exactly sample(u[k], v[k], lod[k]): the same
  // float operations in the same order and the same integer arithmetic, only the texel reads
  // stay per lane. The branches of sample() become lane selects, and the second level is read
  // only when some lane blends. (A NaN lod, which sample() never gets from the renderer, is
  // clamped to a valid level here instead of indexing out of range.)
  // Always inlined: the renderer's AVX2 clone must get it compiled for its own target.
  __attribute__((always_inline)) inline v4f sample4(v4f u, v4f v, v4f lod) const {
    const float max_lod = static_cast<float>(levels_ - 1);
    lod = lod < 0.0f ? 0.0f : lod;
    lod = lod > max_lod ? max_lod : lod;
    v4i l0 = __builtin_convertvector(lod, v4i);
    l0 = l0 >= levels_ - 1 ? levels_ - 1 : l0;
    l0 = l0 < 0 ? 0 : l0;
    v4f f = (lod - __builtin_convertvector(l0, v4f) - 0.3f) * 2.5f;
    f = (l0 + 1 >= levels_) ? 0.0f : f;
    v4f s;
    if (same_level(l0)) {
      s = v4f{} + scale_[l0[0]] * 256.0f;  // the usual case: one table read, broadcast
    } else {
      for (int k = 0; k < 4; ++k) s[k] = scale_[l0[k]] * 256.0f;
    }
    const v4i xf = __builtin_convertvector(u * s, v4i) - 128;
    const v4i yf = __builtin_convertvector(v * s, v4i) - 128;
    const v4i ai = bilinear_fixed4(l0, xf, yf);
    const v4f af = __builtin_convertvector(ai, v4f);
    const v4f a = af * (1.0f / 65536.0f);
    const v4i blend = f > 0.0f;
    if ((blend[0] | blend[1] | blend[2] | blend[3]) == 0) return a;
    const v4i l1 = (l0 + 1 >= levels_) ? l0 : l0 + 1;  // those lanes have f = 0: b unused
    const v4i bi = bilinear_fixed4(l1, ((xf + 128) >> 1) - 128, ((yf + 128) >> 1) - 128);
    const v4f bf = __builtin_convertvector(bi, v4f);
    v4f r = (af + f * __builtin_convertvector(bi - ai, v4f)) * (1.0f / 65536.0f);
    r = f >= 1.0f ? bf * (1.0f / 65536.0f) : r;
    r = f <= 0.0f ? a : r;
    return r;
  }

  __attribute__((always_inline)) static bool same_level(v4i l) { return ((l[0] ^ l[1]) | (l[0] ^ l[2]) | (l[0] ^ l[3])) == 0; }

  // bilinear_fixed() on four lanes, each at its own level.
  __attribute__((always_inline)) inline v4i bilinear_fixed4(v4i l, v4i xf, v4i yf) const {
    v4i mw, mh, w;
    v4i t00, t10, t01, t11;
    if (same_level(l)) {
      // All four lanes on one level (the usual case: the level follows the footprint, which
      // changes slowly along a row): the level's constants are read once and broadcast.
      const int L = l[0];
      mw = v4i{} + mask_w_[L];
      mh = v4i{} + mask_h_[L];
      w = v4i{} + w_[L];
      const std::uint8_t* base = data_.data() + offset_[L];
      const v4i ix = (xf >> 8) & mw, iy = (yf >> 8) & mh;
      const v4i ix1 = (ix + 1) & mw, iy1 = (iy + 1) & mh;
      const v4i r0 = iy * w, r1 = iy1 * w;
      const v4i o00 = r0 + ix, o10 = r0 + ix1, o01 = r1 + ix, o11 = r1 + ix1;
      for (int k = 0; k < 4; ++k) {
        t00[k] = base[o00[k]];
        t10[k] = base[o10[k]];
        t01[k] = base[o01[k]];
        t11[k] = base[o11[k]];
      }
    } else {
      const std::uint8_t* base[4];
      for (int k = 0; k < 4; ++k) {
        mw[k] = mask_w_[l[k]];
        mh[k] = mask_h_[l[k]];
        w[k] = w_[l[k]];
        base[k] = data_.data() + offset_[l[k]];
      }
      const v4i ix = (xf >> 8) & mw, iy = (yf >> 8) & mh;
      const v4i ix1 = (ix + 1) & mw, iy1 = (iy + 1) & mh;
      const v4i r0 = iy * w, r1 = iy1 * w;
      for (int k = 0; k < 4; ++k) {
        t00[k] = base[k][r0[k] + ix[k]];
        t10[k] = base[k][r0[k] + ix1[k]];
        t01[k] = base[k][r1[k] + ix[k]];
        t11[k] = base[k][r1[k] + ix1[k]];
      }
    }
    const v4i ax = xf & 255, ay = yf & 255;
    const v4i top = (t00 << 8) + ax * (t10 - t00);
    const v4i bot = (t01 << 8) + ax * (t11 - t01);
    return (top << 8) + ay * (bot - top);
  }

  // Bilinear at level l; xf, yf in 1/256 texel of that level. Returns value * 65536.
  inline int bilinear_fixed(int l, int xf, int yf) const {
    const int ix = (xf >> 8) & mask_w_[l];  // arithmetic shift = floor, mask = wrap
    const int iy = (yf >> 8) & mask_h_[l];
    const int ax = xf & 255, ay = yf & 255;
    const int ix1 = (ix + 1) & mask_w_[l];
    const int iy1 = (iy + 1) & mask_h_[l];
    const std::uint8_t* base = data_.data() + offset_[l];
    const int w = w_[l];
    const std::uint8_t* r0 = base + iy * w;
    const std::uint8_t* r1 = base + iy1 * w;
    const int top = (r0[ix] << 8) + ax * (r0[ix1] - r0[ix]);
    const int bot = (r1[ix] << 8) + ax * (r1[ix1] - r1[ix]);
    return (top << 8) + ay * (bot - top);
  }

  // Bilinear in floating point (reference for tests).
  inline float bilinear(int l, float u, float v) const {
    const float s = scale_[l];
    const float x = u * s - 0.5f;
    const float y = v * s - 0.5f;
    int xi = static_cast<int>(x);
    xi -= (x < static_cast<float>(xi)) ? 1 : 0;
    int yi = static_cast<int>(y);
    yi -= (y < static_cast<float>(yi)) ? 1 : 0;
    const float ax = x - static_cast<float>(xi), ay = y - static_cast<float>(yi);
    const int ix = xi & mask_w_[l];
    const int iy = yi & mask_h_[l];
    const int ix1 = (ix + 1) & mask_w_[l];
    const int iy1 = (iy + 1) & mask_h_[l];
    const std::uint8_t* base = data_.data() + offset_[l];
    const int w = w_[l];
    const std::uint8_t* r0 = base + iy * w;
    const std::uint8_t* r1 = base + iy1 * w;
    const float t00 = r0[ix], t10 = r0[ix1], t01 = r1[ix], t11 = r1[ix1];
    const float top = t00 + ax * (t10 - t00);
    const float bot = t01 + ax * (t11 - t01);
    return top + ay * (bot - top);
  }

 private:
  bool fill_level0(const TextureSpec& spec, std::uint64_t seed, ImageRows rows, std::vector<float>& img, std::string* err);
  void build_mips(const std::vector<float>& img0);

  std::vector<std::uint8_t> data_;
  std::size_t offset_[kMaxLevels] = {};
  int w_[kMaxLevels] = {};
  int h_[kMaxLevels] = {};
  int mask_w_[kMaxLevels] = {};
  int mask_h_[kMaxLevels] = {};
  float scale_[kMaxLevels] = {};
  int levels_ = 0;
  double texel_m_ = 0.0025;
};

}  // namespace sim

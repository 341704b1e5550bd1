#include "features.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "fsw/simd_dispatch.hpp"

namespace vision {
namespace {

inline std::int32_t box_sum(const std::int32_t* const* rows, int x0, int y0, int x1, int y1) {
  // Inclusive pixel box [x0,x1]x[y0,y1] on an integral image with a leading zero row/col.
  return rows[y1 + 1][x1 + 1] - rows[y0][x1 + 1] - rows[y1 + 1][x0] + rows[y0][x0];
}

// Round half away from zero for non-negative values, as std::lround, without the libm call
// (exact: a float plus 0.5 is exact in double).
inline int round_nonneg(float v) { return static_cast<int>(static_cast<double>(v) + 0.5); }

inline int box_sum_mat(const cv::Mat& ii, int x0, int y0, int x1, int y1) {
  const std::int32_t* r0 = ii.ptr<std::int32_t>(y0);
  const std::int32_t* r1 = ii.ptr<std::int32_t>(y1 + 1);
  return r1[x1 + 1] - r0[x1 + 1] - r1[x0] + r0[x0];
}

// The two per-pixel kernels of the detector (about half its time) are dispatched as
// fsw/simd_dispatch.hpp decides (AVX2 clones on x86-64, the NEON baseline on aarch64); every
// path gives identical results.
#define VISION_HOT_KERNEL FSW_SIMD_KERNEL

// Centre-surround response of one row at scale n from four integral-image rows.
VISION_HOT_KERNEL void response_row(const std::int32_t* __restrict i0, const std::int32_t* __restrict i1,
                                    const std::int32_t* __restrict o0, const std::int32_t* __restrict o1,
                                    float* __restrict r, int x0, int x1, int n, float wi, float wo) {
  for (int x = x0; x < x1; ++x) {
    const int inner = i1[x + n + 1] - i0[x + n + 1] - i1[x - n] + i0[x - n];
    const int outer = o1[x + 2 * n + 1] - o0[x + 2 * n + 1] - o1[x - 2 * n] + o0[x - 2 * n];
    r[x] = wi * static_cast<float>(inner) - wo * static_cast<float>(outer);
  }
}

// Candidate screen of one row (see collect_extrema): r, ra, rb are this scale's rows y, y-1,
// y+1; ux/un and lx/ln the upper and lower scale's row y (or -/+ infinity rows).
VISION_HOT_KERNEL void screen_row(const float* __restrict r, const float* __restrict ra, const float* __restrict rb,
                                  const float* __restrict ux, const float* __restrict un, const float* __restrict lx,
                                  const float* __restrict ln, std::uint8_t* __restrict m, int x0, int x1, float thr) {
  for (int x = x0; x < x1; ++x) {
    const float v = r[x];
    const float hi = std::max(std::max(r[x - 1], r[x + 1]), std::max(ra[x], rb[x]));
    const float lo = std::min(std::min(r[x - 1], r[x + 1]), std::min(ra[x], rb[x]));
    const int pmax = (v >= thr) & (v >= hi) & (v > ux[x]) & (v > lx[x]);
    const int nmin = (v <= -thr) & (v <= lo) & (v < un[x]) & (v < ln[x]);
    m[x] = static_cast<std::uint8_t>(pmax | nmin);
  }
}

}  // namespace

// ---------------------------------------------------------------- CenSurE detector
bool CenSurEDetector::init(int max_w, int max_h, const DetectorParams& p) {
  if (max_w < 64 || max_h < 64 || p.num_scales < 2 || p.num_scales > kMaxScales) return false;
  if (p.max_features < 8 || p.bucket_cols < 1 || p.bucket_rows < 1) return false;
  p_ = p;
  max_w_ = max_w;
  max_h_ = max_h;
  const int outer = 2 * p.num_scales + 1;  // outer half-size + sub-pixel neighbourhood
  border_ = std::max({p.border_px, outer + 1, RingBinaryDescriptor::radius_px(static_cast<float>(p.num_scales) + 0.5f) + 1});
  integral_.create(max_h + 1, max_w + 1, CV_32S);
  for (int s = 0; s < p.num_scales; ++s) {
    resp_[s].create(max_h, max_w, CV_32F);
  }
  mask_.assign(static_cast<std::size_t>(max_w) + 8, 0);
  low_row_.assign(static_cast<std::size_t>(max_w), -1e30f);
  high_row_.assign(static_cast<std::size_t>(max_w), 1e30f);
  cands_.assign(static_cast<std::size_t>(std::max(4096, 40 * p.max_features)), Cand{});
  bucket_count_.assign(static_cast<std::size_t>(p.bucket_cols * p.bucket_rows), 0);
  return true;
}

void CenSurEDetector::compute_responses(int w, int h) {
  const std::int32_t* rows[2048 + 1];
  for (int y = 0; y <= h; ++y) rows[y] = integral_.ptr<std::int32_t>(y);
  for (int s = 0; s < p_.num_scales; ++s) {
    const int n = s + 1;
    const float ai = static_cast<float>((2 * n + 1) * (2 * n + 1));
    const float ao = static_cast<float>((4 * n + 1) * (4 * n + 1));
    const float wi = 1.0f / ai + 1.0f / (ao - ai);  // inner weight once the outer sum includes it
    const float wo = 1.0f / (ao - ai);
    for (int y = border_; y < h - border_; ++y) {
      float* r = resp_[s].ptr<float>(y);
      const std::int32_t* i0 = rows[y - n];
      const std::int32_t* i1 = rows[y + n + 1];
      const std::int32_t* o0 = rows[y - 2 * n];
      const std::int32_t* o1 = rows[y + 2 * n + 1];
      response_row(i0, i1, o0, o1, r, border_, w - border_, n, wi, wo);
    }
  }
}

bool CenSurEDetector::is_extremum(int s, int x, int y, float v, int sign) const {
  // Full test of a pre-screened pixel: >= every response of its own scale's 3x3 and > every
  // response of the neighbouring scales' 3x3 (a missing neighbour scale never vetoes).
  const float sv = static_cast<float>(sign) * v;
  for (int ds = -1; ds <= 1; ++ds) {
    const int q = s + ds;
    if (q < 0 || q >= p_.num_scales) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const float* r = resp_[q].ptr<float>(y + dy);
      for (int dx = -1; dx <= 1; ++dx) {
        const float o = static_cast<float>(sign) * r[x + dx];
        if (ds == 0 ? (o > sv) : (o >= sv)) return false;
      }
    }
  }
  return true;
}

void CenSurEDetector::collect_extrema(int w, int h) {
  // Two stages. A branch-free, vectorisable screen keeps pixels that beat the threshold, their
  // four spatial neighbours and the same pixel at the neighbouring scales (all necessary
  // conditions); only those few get the full 3x3x3 test. The candidates and their order are
  // exactly those of a dense 3x3 max/min filter, at a fraction of the memory traffic.
  n_cands_ = 0;
  const float thr = p_.response_threshold;
  const int cap = static_cast<int>(cands_.size());
  const int ns = p_.num_scales;
  const int x0 = border_ + 1, x1 = w - border_ - 1;
  for (int s = 0; s < ns; ++s) {
    for (int y = border_ + 1; y < h - border_ - 1; ++y) {
      const float* __restrict r = resp_[s].ptr<float>(y);
      const float* __restrict ra = resp_[s].ptr<float>(y - 1);
      const float* __restrict rb = resp_[s].ptr<float>(y + 1);
      // A missing neighbour scale never vetoes (its bound is -/+ infinity).
      const float* __restrict ux = s + 1 < ns ? resp_[s + 1].ptr<float>(y) : low_row_.data();
      const float* __restrict un = s + 1 < ns ? resp_[s + 1].ptr<float>(y) : high_row_.data();
      const float* __restrict lx = s > 0 ? resp_[s - 1].ptr<float>(y) : low_row_.data();
      const float* __restrict ln = s > 0 ? resp_[s - 1].ptr<float>(y) : high_row_.data();
      std::uint8_t* m = mask_.data();
      screen_row(r, ra, rb, ux, un, lx, ln, m, x0, x1, thr);
      std::memset(m + x1, 0, 8);  // the last word reads past x1 (mask_ has 8 spare bytes)
      for (int x = x0; x < x1; x += 8) {
        std::uint64_t word = 0;
        std::memcpy(&word, m + x, 8);
        // Visit the set bytes in increasing x (the order the candidates must keep).
        for (int guard = 0; word != 0 && guard < 8; ++guard) {
#if defined(__GNUC__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
          const int k = x + (__builtin_ctzll(word) >> 3);
          word &= word - 1;  // bytes are 0 or 1: clears exactly this byte
#else
          int b = 0;
          while (((word >> (8 * (7 - b))) & 0xFFu) == 0) ++b;  // big-endian: byte 0 is the top
          const int k = x + b;
          word &= ~(std::uint64_t{0xFF} << (8 * (7 - b)));
#endif
          const float v = r[k];
          const std::int8_t sg = v > 0 ? 1 : -1;
          if (!is_extremum(s, k, y, v, sg)) continue;
          if (n_cands_ >= cap) return;  // bounded: strongest are chosen later among these
          cands_[n_cands_++] = Cand{std::fabs(v), k, y, static_cast<std::int16_t>(s), sg, 0};
        }
      }
    }
  }
}

bool CenSurEDetector::harris_ok(const cv::Mat& gray, int x, int y, int level) const {
  // Second-moment matrix over the outer box: edges and lines give one dominant direction.
  const int rad = 2 * (level + 1);
  // Integer sums are exact (|g| <= 255, at most 25x25 terms: < 2^26) and vectorise.
  std::int32_t sxx = 0, syy = 0, sxy = 0;
  for (int dy = -rad; dy <= rad; ++dy) {
    const std::uint8_t* row = gray.ptr<std::uint8_t>(y + dy);
    const std::uint8_t* up = gray.ptr<std::uint8_t>(y + dy - 1);
    const std::uint8_t* dn = gray.ptr<std::uint8_t>(y + dy + 1);
    for (int dx = -rad; dx <= rad; ++dx) {
      const std::int32_t gx = static_cast<std::int32_t>(row[x + dx + 1]) - row[x + dx - 1];
      const std::int32_t gy = static_cast<std::int32_t>(dn[x + dx]) - up[x + dx];
      sxx += gx * gx;
      syy += gy * gy;
      sxy += gx * gy;
    }
  }
  const double det = static_cast<double>(sxx) * syy - static_cast<double>(sxy) * sxy;
  const double tr = static_cast<double>(sxx) + syy;
  if (det <= 1e-9) return false;
  const double r = p_.harris_ratio_max;
  return tr * tr / det < (r + 1.0) * (r + 1.0) / r;
}

bool CenSurEDetector::refine(const Cand& c, int w, Feature& f) const {
  const cv::Mat& R = resp_[c.level];
  const float sg = c.sign;
  auto at = [&](int dx, int dy) { return sg * R.ptr<float>(c.y + dy)[c.x + dx]; };
  const double v = at(0, 0);
  const double gx = 0.5 * (at(1, 0) - at(-1, 0));
  const double gy = 0.5 * (at(0, 1) - at(0, -1));
  const double hxx = at(1, 0) + at(-1, 0) - 2 * v;
  const double hyy = at(0, 1) + at(0, -1) - 2 * v;
  const double hxy = 0.25 * (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1));
  const double det = hxx * hyy - hxy * hxy;
  double ox = 0, oy = 0;
  if (det > 1e-12) {  // a proper maximum: hessian negative definite
    ox = -(hyy * gx - hxy * gy) / det;
    oy = -(hxx * gy - hxy * gx) / det;
  }
  if (std::fabs(ox) > 1.0 || std::fabs(oy) > 1.0) return false;  // not a clean peak
  double os = 0;
  if (c.level > 0 && c.level + 1 < p_.num_scales) {
    const double a = sg * resp_[c.level - 1].ptr<float>(c.y)[c.x];
    const double b = sg * resp_[c.level + 1].ptr<float>(c.y)[c.x];
    const double hs = a + b - 2 * v;
    if (hs < -1e-12) os = std::clamp(-0.5 * (b - a) / hs, -0.5, 0.5);
  }
  f.x = static_cast<float>(c.x + ox);
  f.y = static_cast<float>(c.y + oy);
  f.scale = static_cast<float>(c.level + 1 + os);
  f.response = c.sign * c.abs_response;
  f.sign = c.sign;
  f.level = static_cast<std::uint8_t>(c.level);
  (void)w;
  return true;
}

int CenSurEDetector::select_bucketed(const cv::Mat& gray, Feature* out, int capacity, int w, int h) {
  std::sort(cands_.begin(), cands_.begin() + n_cands_,
            [](const Cand& a, const Cand& b) { return a.abs_response > b.abs_response; });
  const int want = std::min(capacity, p_.max_features);
  const int cells = p_.bucket_cols * p_.bucket_rows;
  const int per_cell = std::max(1, (2 * want + cells - 1) / cells);
  std::fill(bucket_count_.begin(), bucket_count_.end(), 0);
  int n = 0;
  // Pass 0 honours the per-cell cap (spread); pass 1 fills what is left by strength.
  for (int pass = 0; pass < 2 && n < want; ++pass) {
    for (int i = 0; i < n_cands_ && n < want; ++i) {
      Cand& c = cands_[i];
      if (c.used) continue;
      const int cell = (c.y * p_.bucket_rows / h) * p_.bucket_cols + (c.x * p_.bucket_cols / w);
      if (pass == 0 && bucket_count_[cell] >= per_cell) continue;
      c.used = 1;
      if (!harris_ok(gray, c.x, c.y, c.level)) continue;
      if (!refine(c, w, out[n])) continue;
      ++bucket_count_[cell];
      ++n;
    }
  }
  return n;
}

int CenSurEDetector::detect(const cv::Mat& gray, Feature* out, int capacity) {
  if (gray.empty() || gray.type() != CV_8UC1 || gray.cols > max_w_ || gray.rows > max_h_ || out == nullptr ||
      gray.cols <= 2 * border_ + 4 || gray.rows <= 2 * border_ + 4 || gray.rows > 2048)
    return 0;
  const int w = gray.cols, h = gray.rows;
  cv::Mat ii = integral_(cv::Rect(0, 0, w + 1, h + 1));
  try {
    cv::integral(gray, ii, CV_32S);  // writes into the preallocated view
  } catch (const cv::Exception&) {
    return 0;
  }
  if (ii.data != integral_.data) return 0;  // must never reallocate on the frame path
  compute_responses(w, h);
  collect_extrema(w, h);
  last_candidates_ = n_cands_;
  return select_bucketed(gray, out, capacity, w, h);
}

// ---------------------------------------------------------------- ring binary descriptor
RingBinaryDescriptor::RingBinaryDescriptor() {
  static constexpr int kRingCount[5] = {1, 8, 12, 12, 15};
  static constexpr float kRingRadius[5] = {0.0f, 1.5f, 3.0f, 4.5f, 6.0f};
  static constexpr float kRingBox[5] = {0.6f, 0.7f, 1.0f, 1.2f, 1.5f};
  int k = 0;
  for (int r = 0; r < 5; ++r) {
    for (int i = 0; i < kRingCount[r]; ++i) {
      // Alternate rings are rotated half a step so samples interleave.
      const double a = 2.0 * M_PI * (i + 0.5 * (r % 2)) / kRingCount[r];
      px_[k] = static_cast<float>(kRingRadius[r] * std::cos(a));
      py_[k] = static_cast<float>(kRingRadius[r] * std::sin(a));
      box_[k] = kRingBox[r];
      ++k;
    }
  }
  // Fixed, seeded choice of pairs: the descriptor must be identical on every run and machine.
  std::uint8_t a[kPoints * (kPoints - 1) / 2], b[kPoints * (kPoints - 1) / 2];
  int m = 0;
  for (int i = 0; i < kPoints; ++i)
    for (int j = i + 1; j < kPoints; ++j) { a[m] = static_cast<std::uint8_t>(i); b[m] = static_cast<std::uint8_t>(j); ++m; }
  std::uint32_t state = 0x9E3779B9u;
  for (int i = m - 1; i > 0; --i) {
    state = state * 1664525u + 1013904223u;
    const int j = static_cast<int>((state >> 8) % static_cast<std::uint32_t>(i + 1));
    std::swap(a[i], a[j]);
    std::swap(b[i], b[j]);
  }
  for (int i = 0; i < kPairs; ++i) { pa_[i] = a[i]; pb_[i] = b[i]; }
}

int RingBinaryDescriptor::radius_px(float scale) {
  return static_cast<int>(std::ceil(6.0f * scale + 1.5f * scale + 1.0f));
}

bool RingBinaryDescriptor::describe(const cv::Mat& ii, Feature& f) const {
  const int rad = radius_px(f.scale);
  const int w = ii.cols - 1, h = ii.rows - 1;
  if (f.x - rad < 0 || f.y - rad < 0 || f.x + rad >= w || f.y + rad >= h) return false;
  float mean[kPoints];
  for (int k = 0; k < kPoints; ++k) {
    // Non-negative: the pattern lies inside the image (checked above) and boxes have size > 0.
    const int cx = round_nonneg(f.x + px_[k] * f.scale);
    const int cy = round_nonneg(f.y + py_[k] * f.scale);
    const int bh = std::max(1, round_nonneg(box_[k] * f.scale));
    const int s = box_sum_mat(ii, cx - bh, cy - bh, cx + bh, cy + bh);
    mean[k] = static_cast<float>(s) / static_cast<float>((2 * bh + 1) * (2 * bh + 1));
  }
  for (int wd = 0; wd < kDescWords; ++wd) {
    std::uint64_t bits = 0;
    for (int i = 0; i < 64; ++i) {
      const int t = wd * 64 + i;
      bits |= static_cast<std::uint64_t>(mean[pa_[t]] < mean[pb_[t]]) << i;
    }
    f.desc[wd] = bits;
  }
  return true;
}

// ---------------------------------------------------------------- extractor
bool FeatureExtractor::init(const VisionParams& p) {
  p_ = p;
  const int w = p.camera.width, h = p.camera.height;
  try {
    if (p.detector.kind == DetectorKind::kOrb || p.descriptor == DescriptorKind::kOrb) {
      orb_ = cv::ORB::create(p.detector.max_features, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20);
    }
    if (p.detector.kind == DetectorKind::kFast) {
      fast_ = cv::FastFeatureDetector::create(20, true);
    }
    kps_.reserve(static_cast<std::size_t>(p.detector.max_features * 8));
    integral_.create(h + 1, w + 1, CV_32S);
  } catch (const cv::Exception&) {
    return false;
  }
  return censure_.init(w, h, p.detector);
}

const char* FeatureExtractor::name() const {
  if (p_.detector.kind == DetectorKind::kOrb) return "orb";
  if (p_.detector.kind == DetectorKind::kFast) return "fast+ring";
  return "censure+ring";
}

int FeatureExtractor::extract(const cv::Mat& gray, Feature* out, int capacity) {
  if (p_.detector.kind != DetectorKind::kCenSurE) return extract_opencv(gray, out, capacity);
  const int n = censure_.detect(gray, out, capacity);
  int k = 0;
  for (int i = 0; i < n; ++i) {
    if (ring_.describe(censure_.integral(), out[i])) out[k++] = out[i];
  }
  return k;
}

int FeatureExtractor::extract_opencv(const cv::Mat& gray, Feature* out, int capacity) {
  if (gray.empty() || gray.type() != CV_8UC1) return 0;
  try {
    kps_.clear();
    if (p_.detector.kind == DetectorKind::kOrb) {
      orb_->detectAndCompute(gray, cv::noArray(), kps_, orb_desc_);
      int n = 0;
      for (std::size_t i = 0; i < kps_.size() && n < capacity; ++i) {
        Feature& f = out[n++];
        f.x = kps_[i].pt.x;
        f.y = kps_[i].pt.y;
        f.level = static_cast<std::uint8_t>(kps_[i].octave);
        f.scale = kps_[i].size / 31.0f;
        f.sign = 1;
        f.response = kps_[i].response;
        std::memcpy(f.desc, orb_desc_.ptr(static_cast<int>(i)), 32);
      }
      return n;
    }
    // FAST corners (integer positions), best by score, described with the ring pattern at n=2.
    fast_->detect(gray, kps_);
    cv::KeyPointsFilter::retainBest(kps_, p_.detector.max_features * 2);
    cv::Mat ii = integral_(cv::Rect(0, 0, gray.cols + 1, gray.rows + 1));
    cv::integral(gray, ii, CV_32S);
    int n = 0;
    for (std::size_t i = 0; i < kps_.size() && n < capacity && n < p_.detector.max_features; ++i) {
      Feature& f = out[n];
      f.x = kps_[i].pt.x;
      f.y = kps_[i].pt.y;
      f.scale = 2.0f;
      f.level = 1;
      f.sign = 1;
      f.response = kps_[i].response;
      if (ring_.describe(ii, f)) ++n;
    }
    return n;
  } catch (const cv::Exception&) {
    return 0;
  }
}

}  // namespace vision

#include "texture.hpp"

#include <algorithm>
#include <exception>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rng.hpp"

namespace sim {
namespace {

int floor_pow2(int v) {
  int p = 1;
  while (p * 2 <= v && p < 4096) p *= 2;
  return p;
}

// Smooth random field with period `size` (tileable): random values on a coarse grid, cubic
// upsampling of the wrap-padded grid, crop.
void add_value_noise(cv::Mat& img, int cells, float amplitude, Rng& rng) {
  const int size = img.cols;
  if (cells < 2 || cells > size) return;
  const int cell_px = size / cells;
  cv::Mat grid(cells, cells, CV_32F);
  for (int y = 0; y < cells; ++y) {
    for (int x = 0; x < cells; ++x) grid.at<float>(y, x) = static_cast<float>(rng.uniform(-1.0, 1.0));
  }
  cv::Mat padded;
  cv::copyMakeBorder(grid, padded, 2, 2, 2, 2, cv::BORDER_WRAP);
  cv::Mat up;
  cv::resize(padded, up, cv::Size((cells + 4) * cell_px, (cells + 4) * cell_px), 0, 0, cv::INTER_CUBIC);
  // INTER_CUBIC maps grid sample centres to pixel centres (cell_px apart), so cropping two
  // cells in keeps the field periodic.
  cv::Mat crop = up(cv::Rect(2 * cell_px, 2 * cell_px, size, size));
  cv::scaleAdd(crop, amplitude, img, img);
}

// Gaussian blur of a tiling image (OpenCV filters have no wrap border: pad, blur, crop).
void blur_wrapped(cv::Mat& img, double sigma) {
  const int pad = static_cast<int>(std::ceil(4.0 * sigma)) + 1;
  cv::Mat padded, blurred;
  cv::copyMakeBorder(img, padded, pad, pad, pad, pad, cv::BORDER_WRAP);
  cv::GaussianBlur(padded, blurred, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
  blurred(cv::Rect(pad, pad, img.cols, img.rows)).copyTo(img);
}

// Filled discs with wrap-around so the texture tiles without seams.
void draw_disc_wrapped(cv::Mat& img, double x, double y, double r, float value) {
  const int size = img.cols;
  const int shift = 4;
  const double sc = 1 << shift;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const double cx = x + dx * size, cy = y + dy * size;
      if (cx + r < 0 || cx - r > size || cy + r < 0 || cy - r > size) continue;
      cv::circle(img, cv::Point(static_cast<int>(cx * sc), static_cast<int>(cy * sc)), static_cast<int>(r * sc),
                 cv::Scalar(value), cv::FILLED, cv::LINE_AA, shift);
    }
  }
}

void draw_rect_wrapped(cv::Mat& img, double x, double y, double w, double h, float value) {
  const int size = img.cols;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const double x0 = x + dx * size, y0 = y + dy * size;
      if (x0 + w < 0 || x0 > size || y0 + h < 0 || y0 > size) continue;
      cv::rectangle(img, cv::Point(static_cast<int>(x0), static_cast<int>(y0)),
                    cv::Point(static_cast<int>(x0 + w), static_cast<int>(y0 + h)), cv::Scalar(value), cv::FILLED);
    }
  }
}

// Carpet: fibre-scale noise plus tufts at several scales (blob features at many sizes).
void make_carpet(cv::Mat& img, Rng& rng) {
  const int size = img.cols;
  add_value_noise(img, std::max(2, size / 256), 0.5f, rng);
  add_value_noise(img, std::max(2, size / 64), 0.6f, rng);
  add_value_noise(img, std::max(2, size / 16), 0.6f, rng);
  add_value_noise(img, std::max(2, size / 4), 0.35f, rng);
  // Tufts: many small, few large (density ~ 1/r^2 per log-radius bin), so there are blobs at
  // every scale the detector looks at.
  const int tufts = size * size / 400;
  for (int i = 0; i < tufts; ++i) {
    const double u = rng.uniform();
    const double r = 1.2 * std::pow(std::max(1.7, size / 160.0) / 1.2, u * u);
    draw_disc_wrapped(img, rng.uniform(0, size), rng.uniform(0, size), r, static_cast<float>(rng.uniform(-1.2, 1.2)));
  }
  blur_wrapped(img, 0.6);
}

// Gravel: overlapping stones of log-uniform radius and random brightness.
void make_gravel(cv::Mat& img, Rng& rng) {
  const int size = img.cols;
  add_value_noise(img, std::max(2, size / 32), 0.3f, rng);
  const int stones = size * size / 120;
  for (int i = 0; i < stones; ++i) {
    const double r = std::exp(rng.uniform(std::log(1.5), std::log(std::max(3.0, size / 40.0))));
    draw_disc_wrapped(img, rng.uniform(0, size), rng.uniform(0, size), r, static_cast<float>(rng.uniform(-1.0, 1.0)));
  }
  add_value_noise(img, std::max(2, size / 4), 0.15f, rng);
  blur_wrapped(img, 0.7);
}

// Paper with print: light sheet, lines of "words" (dark rectangles: corners), some figures
// (discs and blocks at larger scales) and faint fibre noise.
void make_paper(cv::Mat& img, Rng& rng) {
  const int size = img.cols;
  img.setTo(cv::Scalar(1.0));
  add_value_noise(img, std::max(2, size / 8), 0.05f, rng);
  const double line_px = std::max(4.0, size / 40.0);
  for (double y = rng.uniform(0, line_px); y < size; y += line_px * rng.uniform(1.0, 1.6)) {
    double x = rng.uniform(0, line_px);
    const double hgt = line_px * rng.uniform(0.35, 0.55);
    while (x < size) {
      const double w = line_px * rng.uniform(0.4, 2.5);
      draw_rect_wrapped(img, x, y, w, hgt, static_cast<float>(rng.uniform(-1.0, -0.3)));
      x += w + line_px * rng.uniform(0.3, 0.8);
    }
  }
  const int figures = std::max(4, size / 48);
  for (int i = 0; i < figures; ++i) {
    const double r = rng.uniform(size / 60.0, size / 12.0);
    if (rng.bernoulli(0.5)) {
      draw_disc_wrapped(img, rng.uniform(0, size), rng.uniform(0, size), r, static_cast<float>(rng.uniform(-1.5, 0.2)));
    } else {
      draw_rect_wrapped(img, rng.uniform(0, size), rng.uniform(0, size), r * 1.5, r, static_cast<float>(rng.uniform(-1.5, 0.2)));
    }
  }
  blur_wrapped(img, 0.5);
}

void make_checker(cv::Mat& img, double square_texels) {
  const int size = img.cols;
  const double sq = std::max(1.0, square_texels);
  for (int y = 0; y < size; ++y) {
    float* row = img.ptr<float>(y);
    for (int x = 0; x < size; ++x) {
      const int cx = static_cast<int>((x + 0.5) / sq), cy = static_cast<int>((y + 0.5) / sq);
      row[x] = ((cx + cy) & 1) ? 1.0f : -1.0f;
    }
  }
}

}  // namespace

bool Texture::fill_level0(const TextureSpec& spec, std::uint64_t seed, ImageRows rows, std::vector<float>& out,
                          std::string* err) {
  cv::Mat img;
  if (spec.kind == TextureKind::kFile) {
    cv::Mat raw = cv::imread(spec.file, cv::IMREAD_GRAYSCALE);
    if (raw.empty()) {
      if (err) *err = "cannot read texture image '" + spec.file + "'";
      return false;
    }
    const int w = floor_pow2(raw.cols), h = floor_pow2(raw.rows);
    cv::Mat resized;
    cv::resize(raw, resized, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    if (rows == ImageRows::kUpright) cv::flip(resized, resized, 0);  // bottom row first: v runs up
    if (rows == ImageRows::kUprightFacingNormal) cv::flip(resized, resized, -1);  // and right to left
    resized.convertTo(img, CV_32F);
    // Images keep their own brightness, scaled by contrast about their mean, then shifted to mean_dn.
    const double m = cv::mean(img)[0];
    img = (img - m) * spec.contrast + spec.mean_dn;
  } else {
    const int size = spec.size_px;
    img = cv::Mat(size, size, CV_32F, cv::Scalar(0.0));
    Rng rng(stream_seed(seed, 0x7E47u + spec.seed));
    switch (spec.kind) {
      case TextureKind::kPlain: break;
      case TextureKind::kCarpet: make_carpet(img, rng); break;
      case TextureKind::kGravel: make_gravel(img, rng); break;
      case TextureKind::kPaper: make_paper(img, rng); break;
      case TextureKind::kChecker: make_checker(img, spec.checker_m / spec.texel_m); break;
      case TextureKind::kFile: break;
    }
    if (spec.kind == TextureKind::kChecker) {
      img = img * (60.0 * spec.contrast) + spec.mean_dn;
    } else if (spec.kind != TextureKind::kPlain) {
      // Normalise to the requested mean and a standard deviation of 40 DN per unit contrast.
      cv::Scalar mean, sd;
      cv::meanStdDev(img, mean, sd);
      const double s = sd[0] > 1e-9 ? 40.0 * spec.contrast / sd[0] : 0.0;
      img = (img - mean[0]) * s + spec.mean_dn;
    } else {
      img.setTo(cv::Scalar(spec.mean_dn));
    }
  }
  w_[0] = img.cols;
  h_[0] = img.rows;
  out.assign(static_cast<std::size_t>(img.cols) * static_cast<std::size_t>(img.rows), 0.0f);
  for (int y = 0; y < img.rows; ++y) {
    const float* row = img.ptr<float>(y);
    std::copy(row, row + img.cols, out.begin() + static_cast<std::ptrdiff_t>(y) * img.cols);
  }
  return true;
}

// Box-filtered mip chain (each level is the exact 2x2 area average of the one above), stored
// as rounded 8-bit values in one allocation.
void Texture::build_mips(const std::vector<float>& img0) {
  levels_ = 1;
  while (levels_ < kMaxLevels && (w_[levels_ - 1] > 1 || h_[levels_ - 1] > 1)) {
    w_[levels_] = std::max(1, w_[levels_ - 1] / 2);
    h_[levels_] = std::max(1, h_[levels_ - 1] / 2);
    ++levels_;
  }
  std::size_t total = 0;
  for (int l = 0; l < levels_; ++l) {
    offset_[l] = total;
    total += static_cast<std::size_t>(w_[l]) * static_cast<std::size_t>(h_[l]);
    mask_w_[l] = w_[l] - 1;
    mask_h_[l] = h_[l] - 1;
    scale_[l] = static_cast<float>(w_[l]) / static_cast<float>(w_[0]);
  }
  data_.assign(total, 0);
  std::vector<float> cur = img0, next;
  for (int l = 0; l < levels_; ++l) {
    std::uint8_t* dst = data_.data() + offset_[l];
    for (std::size_t i = 0; i < cur.size(); ++i) {
      dst[i] = static_cast<std::uint8_t>(std::clamp(cur[i] + 0.5f, 0.0f, 255.0f));
    }
    if (l + 1 == levels_) break;
    const int w = w_[l], h = h_[l], nw = w_[l + 1], nh = h_[l + 1];
    next.assign(static_cast<std::size_t>(nw) * static_cast<std::size_t>(nh), 0.0f);
    for (int y = 0; y < nh; ++y) {
      for (int x = 0; x < nw; ++x) {
        const int x0 = (2 * x) % w, x1 = (2 * x + 1) % w, y0 = (2 * y) % h, y1 = (2 * y + 1) % h;
        next[static_cast<std::size_t>(y * nw + x)] =
            0.25f * (cur[static_cast<std::size_t>(y0 * w + x0)] + cur[static_cast<std::size_t>(y0 * w + x1)] +
                     cur[static_cast<std::size_t>(y1 * w + x0)] + cur[static_cast<std::size_t>(y1 * w + x1)]);
      }
    }
    cur.swap(next);
  }
}

bool Texture::build(const TextureSpec& spec, std::uint64_t scenario_seed, std::string* err, ImageRows rows) {
  texel_m_ = spec.texel_m;
  std::vector<float> img0;
  try {
    if (!fill_level0(spec, scenario_seed, rows, img0, err)) return false;
  } catch (const std::exception& e) {
    if (err) *err = std::string("texture generation failed: ") + e.what();
    return false;
  }
  build_mips(img0);
  return true;
}

double Texture::mean_dn() const {
  // The coarsest level is the mean of the whole texture.
  return levels_ > 0 ? static_cast<double>(data_[offset_[levels_ - 1]]) : 0.0;
}

}  // namespace sim

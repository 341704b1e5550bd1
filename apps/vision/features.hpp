// Feature detection and description.
//
// CenSurEDetector: centre-surround (CenSurE/STAR-like) bi-level box filters evaluated on an
// integral image at several scales, non-maximum suppression over space and scale, Harris
// line/edge suppression, and sub-pixel refinement by quadratic fits in x, y and scale.
// RingBinaryDescriptor: an upright binary descriptor of 256 intensity comparisons between box
// means sampled on concentric rings, scaled with the detection scale and read from the same
// integral image (so it costs ~200 memory reads per feature).
//
// Everything is allocated in init(); detect()/describe() do not touch the heap.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "vision_params.hpp"

namespace vision {

constexpr int kMaxScales = 6;
constexpr int kDescWords = 4;  // 256 bits

struct Feature {
  float x = 0, y = 0;      // pixels, sub-pixel
  float scale = 1;         // inner box half-size n (sub-level refined)
  float response = 0;      // signed centre-surround response
  std::int8_t sign = 1;    // +1 bright blob, -1 dark blob (matches only between equal signs)
  std::uint8_t level = 0;  // integer scale index (0-based)
  std::uint64_t desc[kDescWords] = {0, 0, 0, 0};
};

class CenSurEDetector {
 public:
  // Allocates every buffer for images up to max_w x max_h. False on bad parameters.
  bool init(int max_w, int max_h, const DetectorParams& p);
  // Detects up to capacity features in an 8-bit grey image; returns the count (0 on bad input).
  int detect(const cv::Mat& gray, Feature* out, int capacity);
  // Integral image of the last detect() call (CV_32S, (h+1) x (w+1)).
  const cv::Mat& integral() const { return integral_; }
  int border_px() const { return border_; }
  int candidates_last() const { return last_candidates_; }

 private:
  struct Cand {
    float abs_response;
    std::int32_t x, y;
    std::int16_t level;
    std::int8_t sign;
    std::uint8_t used;
  };
  void compute_responses(int w, int h);
  void collect_extrema(int w, int h);
  bool is_extremum(int s, int x, int y, float v, int sign) const;
  bool harris_ok(const cv::Mat& gray, int x, int y, int level) const;
  bool refine(const Cand& c, int w, Feature& f) const;
  int select_bucketed(const cv::Mat& gray, Feature* out, int capacity, int w, int h);

  DetectorParams p_;
  int max_w_ = 0, max_h_ = 0, border_ = 0;
  cv::Mat integral_;
  cv::Mat resp_[kMaxScales];
  std::vector<std::uint8_t> mask_;                // one row of extremum flags
  std::vector<float> low_row_, high_row_;         // stand-ins for a missing neighbour scale
  std::vector<Cand> cands_;
  std::vector<int> bucket_count_;
  int n_cands_ = 0;
  int last_candidates_ = 0;
};

class RingBinaryDescriptor {
 public:
  RingBinaryDescriptor();
  // Pixels around a feature of scale n that the pattern reads (for the detector border).
  static int radius_px(float scale);
  // Fills f.desc from the integral image. False if the pattern leaves the image.
  bool describe(const cv::Mat& integral, Feature& f) const;

 private:
  static constexpr int kPoints = 48;
  static constexpr int kPairs = 256;
  float px_[kPoints], py_[kPoints], box_[kPoints];
  std::uint8_t pa_[kPairs], pb_[kPairs];
};

// Any of the table-selectable detector/descriptor combinations behind one call.
class FeatureExtractor {
 public:
  bool init(const VisionParams& p);
  // Detect + describe. Returns the number of features written (<= capacity).
  int extract(const cv::Mat& gray, Feature* out, int capacity);
  const char* name() const;

 private:
  int extract_opencv(const cv::Mat& gray, Feature* out, int capacity);
  VisionParams p_;
  CenSurEDetector censure_;
  RingBinaryDescriptor ring_;
  cv::Ptr<cv::ORB> orb_;
  cv::Ptr<cv::FastFeatureDetector> fast_;
  std::vector<cv::KeyPoint> kps_;
  cv::Mat orb_desc_;
  cv::Mat integral_;
};

inline int hamming(const Feature& a, const Feature& b) {
  return __builtin_popcountll(a.desc[0] ^ b.desc[0]) + __builtin_popcountll(a.desc[1] ^ b.desc[1]) +
         __builtin_popcountll(a.desc[2] ^ b.desc[2]) + __builtin_popcountll(a.desc[3] ^ b.desc[3]);
}

}  // namespace vision

// Hamming matching with ratio test, mutual check and optional spatial gate.
//
// Without a gate every pair is compared (wide-baseline pairs). With a gate (frame-to-frame
// tracking) the second set is bucketed into a grid of cells at least one radius wide, so each
// feature of the first set is compared only with the 3x3 cells around it. The result is
// identical to the brute-force scan: ties are broken towards the lowest index explicitly, so
// the order in which candidates are visited does not matter.
#pragma once

#include <cstdint>
#include <vector>

#include "features.hpp"

namespace vision {

struct Match {
  std::int32_t a = -1;  // index in the first (reference) set
  std::int32_t b = -1;  // index in the second (current) set
  std::int32_t dist = 0;
};

class Matcher {
 public:
  static constexpr int kMaxGridSide = 64;  // cells per axis (grid memory is fixed at init)

  bool init(int max_features, const MatcherParams& p);
  // radius_px <= 0: no spatial gate (wide-baseline pairs); > 0: tracking between frames.
  // Returns the number of matches written to out (<= capacity).
  int match(const Feature* fa, int na, const Feature* fb, int nb, float radius_px, Match* out, int capacity);
  // Pairs whose descriptors were compared in the last match() call (profiling, tests).
  long comparisons_last() const { return comparisons_last_; }

 private:
  struct Best {
    std::int32_t b1, b2, bi;
  };
  void note(std::int32_t d, int i, int j, Best& best);
  void consider(const Feature& a, int i, const Feature& b, int j, Best& best);
  void scan_all(const Feature* fa, int na, const Feature* fb, int nb);
  void scan_grid(const Feature* fa, int na, const Feature* fb, int nb, float radius_px);
  void build_grid(const Feature* fb, int nb, float radius_px);

  MatcherParams p_;
  int max_ = 0;
  long comparisons_last_ = 0;
  std::vector<std::int32_t> best_a_, best_a_idx_, second_a_;  // per feature of a
  std::vector<std::int32_t> best_b_, best_b_idx_;             // per feature of b
  // Counting-sort grid of the second set: cell_start_[c]..cell_start_[c+1] index order_.
  std::vector<std::int32_t> cell_start_, cell_fill_, order_, cell_of_;
  // The second set copied in grid order (struct of arrays): the gate scan then reads each
  // row of cells as one contiguous stretch instead of chasing order_ into 56-byte features.
  std::vector<float> gx_, gy_;
  std::vector<std::int8_t> gsign_;
  std::vector<std::uint8_t> glevel_;
  std::vector<std::uint64_t> gdesc_;  // kDescWords per entry
  std::vector<std::uint8_t> gate_;    // per entry of one row stretch: passes radius, sign, scale
  float cell_px_ = 1.f, min_x_ = 0.f, min_y_ = 0.f;
  int gw_ = 0, gh_ = 0;
};

}  // namespace vision

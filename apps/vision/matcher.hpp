// Brute-force Hamming matching with ratio test, mutual check and optional spatial gate.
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
  bool init(int max_features, const MatcherParams& p);
  // radius_px <= 0: no spatial gate (wide-baseline pairs); > 0: tracking between frames.
  // Returns the number of matches written to out (<= capacity).
  int match(const Feature* fa, int na, const Feature* fb, int nb, float radius_px, Match* out, int capacity);

 private:
  MatcherParams p_;
  int max_ = 0;
  std::vector<std::int32_t> best_a_, best_a_idx_, second_a_;  // per feature of a
  std::vector<std::int32_t> best_b_, best_b_idx_;             // per feature of b
};

}  // namespace vision

// Hamming matching with ratio test, mutual check and optional spatial gate.
//
// Without a gate every pair is compared (wide-baseline pairs). With a gate (frame-to-frame
// tracking) the second set is bucketed into a grid of cells at least one radius wide, so each
// feature of the first set is compared only with the 3x3 cells around it. The result is
// identical to the brute-force scan: ties are broken towards the lowest index explicitly, so
// the order in which candidates are visited does not matter.
//
// Pose windows (tracking, optional): each feature of the first set may also carry a smaller
// window, where its pose prediction puts it and how far the prediction's uncertainty lets it
// be (PoseWindow). On a repeated texture every repeat inside the gate looks alike, and the
// ratio test then passes or fails by chance, so a gate match there is a repeat picked at
// random; the window tells which repeat is the feature. A feature with a window is matched
// inside it first: the same distance limit, the ratio test among the candidates inside the
// window (within the gate too), and the mutual check among the features whose windows hold
// the candidate. Without a match there, the gate's match (its tests as without windows) stands
// only if it lies within the window's radius of the feature's epipolar line (the positions any
// other depth would put it at; PoseWindow band_dx, band_dy): a repeat off that line that won
// the gate's ratio test by chance is refused. Gate matches never take a feature of the second
// set that a window match took. So the result is the window matches plus a subset of the
// matches without windows.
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

// A first-set feature's pose window: centre (pixels, second image) and radius; radius_px <= 0
// means none (no pose, or no depth to put it at). band_dx, band_dy: unit direction (pixels)
// of the feature's epipolar line through the centre; both 0: no band, the whole gate.
struct PoseWindow {
  float x = 0.f, y = 0.f;
  float radius_px = 0.f;
  float band_dx = 0.f, band_dy = 0.f;
};

class Matcher {
 public:
  static constexpr int kMaxGridSide = 64;  // cells per axis (grid memory is fixed at init)

  bool init(int max_features, const MatcherParams& p);
  // radius_px <= 0: no spatial gate (wide-baseline pairs); > 0: tracking between frames.
  // Returns the number of matches written to out (<= capacity).
  int match(const Feature* fa, int na, const Feature* fb, int nb, float radius_px, Match* out, int capacity);
  // The same, and with a gate (radius_px > 0) each fa[i] with a window matched inside
  // windows[i] first (see above). windows == nullptr: as match() above.
  int match(const Feature* fa, int na, const Feature* fb, int nb, float radius_px, const PoseWindow* windows,
            Match* out, int capacity);
  // Matches the last match() call made inside a pose window (profiling, tests).
  int window_matches_last() const { return window_matches_last_; }
  // Pairs whose descriptors were compared in the last match() call (profiling, tests).
  long comparisons_last() const { return comparisons_last_; }

 private:
  struct Best {
    std::int32_t b1, b2, bi;
  };
  void note(std::int32_t d, int i, int j, Best& best);
  void note_window(std::int32_t d, int i, int j, Best& best);
  void consider(const Feature& a, int i, const Feature& b, int j, Best& best);
  void scan_all(const Feature* fa, int na, const Feature* fb, int nb);
  void scan_grid(const Feature* fa, int na, const Feature* fb, int nb, float radius_px, const PoseWindow* windows);
  // Whether fa[i]'s best candidate inside its pose window passes the limit, ratio and mutual tests.
  bool window_accepts(int i) const;
  // Whether b lies within the window's radius of its epipolar line (true without a band).
  static bool on_band(const PoseWindow& w, const Feature& b);
  void build_grid(const Feature* fb, int nb, float radius_px);

  MatcherParams p_;
  int max_ = 0;
  long comparisons_last_ = 0;
  int window_matches_last_ = 0;
  std::vector<std::int32_t> best_a_, best_a_idx_, second_a_;  // per feature of a
  std::vector<std::int32_t> best_b_, best_b_idx_;             // per feature of b
  // The same inside the pose windows: per feature of a, and per feature of b over the
  // features of a whose window holds it.
  std::vector<std::int32_t> wbest_a_, wbest_a_idx_, wsecond_a_;
  std::vector<std::int32_t> wbest_b_, wbest_b_idx_;
  std::vector<std::uint8_t> window_match_a_, taken_b_;  // a matched in its window; b already matched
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

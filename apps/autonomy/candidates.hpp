// Landing: the tops detection has seen, one candidate per top, and the choice among them.
//
// A detection waypoint is the centre of the top it saw; views of the same top lie within half
// that top's long side of each other (a view of part of it is off by at most that), while two
// different tops a gear can land on stand at least their half sides apart. So a waypoint joins
// the nearest candidate within half the longer of the candidate's size and the view's
// footprint (at least min_join_m: a view without a footprint), or starts a new one.
//
// A candidate's size is the largest footprint TopSize::kConfirmViews of its views agree on
// (TopSize::same_size: one view with stray matches does not make a top larger), and its
// aim the mean of those views; until views agree, the median of its views' aims and no size.
//
// The choice rule (docs/landing.md "Choosing the target"): among the candidates not refused,
// one whose agreed size is narrower than the gear needs comes after the others (a top not yet
// sized may fit); then the one nearest the search centre. A view of part of a top reads it smaller, so "fits" here ranks;
// the refusal is refinement's, on the size near views agree on.
//
// Pure logic, fixed memory: kCap candidates of their last kViews views each; a top seen after
// that is counted, not kept.
#pragma once

#include <cstdint>

#include "estimators.hpp"
#include "mission_types.hpp"

namespace autonomy {

class TargetCandidates {
 public:
  static constexpr std::uint32_t kCap = 8;
  static constexpr std::uint32_t kViews = 16;        // per candidate, the newest kept

  void reset() { n_ = 0; dropped_ = 0; }
  // Index of the candidate the waypoint joined or started; -1 if it had no finite position or
  // the set was full (counted in dropped()).
  int add(const VisionWaypoint& w, double min_join_m);
  void refuse(int i) { if (i >= 0 && static_cast<std::uint32_t>(i) < n_) c_[i].refused = true; }
  // The candidate the rule picks, -1 if none is left. min_short_m: the top's shorter side the
  // gear needs (gear width plus the margin each side).
  int choose(const double center_xy_m[2], double min_short_m) const;

  // The candidate not refused nearest xy_m whose top covers it (within half its long side, at
  // least min_join_m); -1 if none.
  int nearest(const double xy_m[2], double min_join_m) const;

  std::uint32_t count() const { return n_; }
  std::uint32_t dropped() const { return dropped_; }
  std::uint32_t refused_count() const;
  bool refused(int i) const { return valid(i) && c_[i].refused; }
  std::uint32_t views(int i) const { return valid(i) ? c_[i].views : 0; }
  // The candidate's aim and size (above); 0 x 0 while too few views agree.
  const double* position_m(int i) const { return valid(i) ? c_[i].pos_m : kZero; }
  double long_m(int i) const { return valid(i) ? c_[i].long_m : 0.0; }
  double short_m(int i) const { return valid(i) ? c_[i].short_m : 0.0; }

 private:
  struct View {
    double pos_m[3];
    double long_m, short_m;
  };
  struct Candidate {
    View views_kept[kViews];
    std::uint32_t n_kept = 0, head = 0;
    double pos_m[3] = {0, 0, 0};
    double long_m = 0, short_m = 0;
    std::uint32_t views = 0;
    bool refused = false;
  };
  // Recomputes c's aim and size from its kept views: O(kViews^2).
  static void update(Candidate& c);
  static constexpr double kZero[3] = {0, 0, 0};
  bool valid(int i) const { return i >= 0 && static_cast<std::uint32_t>(i) < n_; }
  Candidate c_[kCap];
  std::uint32_t n_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace autonomy

// The per-frame vision pipeline (paper sections 3.1-3.3), no bus inside: it wires the parts
// together and owns their buffers.
//
// process_frame(): tracking.hpp extracts the frame's features, tracks them against the
// previous frame and picks the reference frame; plane_fit.hpp fits the dominant plane (and a
// second one) on the tracked correspondences; landing_solver.hpp or ingress_solver.hpp turns
// the planes into a waypoint. process_pair(): the same solve for an explicit pair matched by
// descriptor alone (tools, evaluation). diagnostics.hpp draws the last solve. All buffers are
// allocated in init(); the frame path does not touch the heap.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "diagnostics.hpp"
#include "footprint.hpp"
#include "ingress_solver.hpp"
#include "landing_solver.hpp"
#include "matcher.hpp"
#include "plane_fit.hpp"
#include "tracking.hpp"
#include "vision_params.hpp"
#include "vision_result.hpp"

namespace vision {

class VisionPipeline {
 public:
  bool init(const VisionParams& p, Mode mode);
  VisionResult process_frame(const FrameIn& in);
  VisionResult process_pair(const FrameIn& ref, const FrameIn& cur, bool align);
  // Same pair, both variants from one extraction and match (evaluation).
  void process_pair_both(const FrameIn& ref, const FrameIn& cur, VisionResult& aligned, VisionResult& single);
  // Clears the tracking history (e.g. after a mode change).
  void reset();
  // Draws the last solve's features (plane 1 green, plane 2 red, other blue) and the aim
  // point into bgr (must be width x height CV_8UC3, preallocated by the caller).
  bool draw_diagnostic(const cv::Mat& gray, cv::Mat& bgr) const { return draw_solve_bgr(corr_, gray, bgr); }
  // Grey version for the downlink (out: width x height CV_8UC1, preallocated).
  bool draw_diagnostic_gray(const cv::Mat& gray, cv::Mat& out) const { return draw_solve_gray(corr_, gray, out); }
  const VisionParams& params() const { return p_; }
  // Landing: the top footprint of the last solve that reached the aim point (evaluation).
  const PlatformFootprint& last_footprint() const { return landing_.last_footprint(); }
  Mode mode() const { return mode_; }

 private:
  // Solves the newest frame against the frame `back` frames before it, following each
  // continuous track back (process_frame's correspondences).
  VisionResult solve_back(int back, const FrameIn& in);
  // The pair's common checks and plane fits, then the mode's solver.
  VisionResult solve(const TrackedFrame& ref, const TrackedFrame& cur, const cv::Mat& cur_gray, bool align);
  // Descriptor matches of the explicit pair (pair_a_, pair_b_) into corr_.
  void match_explicit_pair();

  VisionParams p_;
  Mode mode_ = Mode::kLanding;
  FrameTracker tracker_;
  PlaneFitter fitter_;
  LandingSolver landing_;
  IngressSolver ingress_;
  Correspondences corr_;
  TrackedFrame pair_a_, pair_b_;  // process_pair's frames
  std::vector<Match> matches_;
};

}  // namespace vision

#include "pipeline.hpp"

namespace vision {

bool VisionPipeline::init(const VisionParams& p, Mode mode) {
  p_ = p;
  mode_ = mode;
  const int nf = p.detector.max_features;
  if (nf < 16 || p.tracker.history < 1 || p.tracker.history > 120) return false;
  if (!tracker_.init(p, mode) || !fitter_.init(p) || !ingress_.init(p) || !landing_.init(p)) return false;
  pair_a_.allocate(nf, p.camera.width, p.camera.height);
  pair_b_.allocate(nf, p.camera.width, p.camera.height);
  matches_.assign(static_cast<std::size_t>(nf), Match{});
  corr_.allocate(nf);
  reset();
  return true;
}

void VisionPipeline::reset() {
  tracker_.reset();
  landing_.reset();
}

void VisionPipeline::match_explicit_pair() {
  const int nm = tracker_.match_pair(pair_a_, pair_b_, matches_.data(), static_cast<int>(matches_.size()));
  corr_.build(pair_a_, pair_b_, matches_.data(), nm, p_.camera);
}

VisionResult VisionPipeline::process_pair(const FrameIn& ref, const FrameIn& cur, bool align) {
  VisionResult r;
  r.mode = mode_;
  r.frame_time_us = cur.time_us;
  r.ref_time_us = ref.time_us;
  if (!tracker_.extract(ref, pair_a_) || !tracker_.extract(cur, pair_b_)) return rejected(r, Reject::kBadImage);
  match_explicit_pair();
  return solve(pair_a_, pair_b_, *cur.gray, align);
}

void VisionPipeline::process_pair_both(const FrameIn& ref, const FrameIn& cur, VisionResult& aligned,
                                       VisionResult& single) {
  aligned = process_pair(ref, cur, true);
  // Re-solve the same matches without alignment (extraction and matching are deterministic).
  match_explicit_pair();
  single = (aligned.reason == Reject::kBadImage) ? aligned : solve(pair_a_, pair_b_, *cur.gray, false);
}

VisionResult VisionPipeline::process_frame(const FrameIn& in) {
  VisionResult r;
  r.mode = mode_;
  r.frame_time_us = in.time_us;
  if (!tracker_.track(in)) return rejected(r, Reject::kBadImage);
  const TrackedFrame& cur = tracker_.newest();
  r.n_features = cur.n;
  if (cur.n < p_.landing.min_matches) return rejected(r, Reject::kTooFewFeatures);
  if (!in.pose_valid) return rejected(r, Reject::kNoPose);
  const int back = tracker_.select_reference();
  if (back < 0) return rejected(r, Reject::kNoReference);
  VisionResult out = solve_back(back, in);
  if (mode_ == Mode::kIngress && out.reason == Reject::kNoOpening && p_.ingress.retry_baseline_m > 0) {
    // One retry, bounded: a nearer reference keeps more of the room behind the opening tracked.
    // Its result replaces the first only when it finds the opening (the diagnostic image then
    // shows the retry's features either way).
    const int nearer = tracker_.retry_reference(back);
    if (nearer > 0) {
      const VisionResult again = solve_back(nearer, in);
      if (again.valid) return again;
    }
  }
  return out;
}

VisionResult VisionPipeline::solve_back(int back, const FrameIn& in) {
  const TrackedFrame& cur = tracker_.newest();
  const TrackedFrame& ref = tracker_.frame_back(back);
  const int nm = tracker_.follow_tracks(back, matches_.data(), static_cast<int>(matches_.size()));
  corr_.build(ref, cur, matches_.data(), nm, p_.camera);
  VisionResult out = solve(ref, cur, *in.gray, p_.landing.align_homographies);
  out.ref_time_us = ref.time_us;
  return out;
}

VisionResult VisionPipeline::solve(const TrackedFrame& ref, const TrackedFrame& cur, const cv::Mat& cur_gray,
                                   bool align) {
  VisionResult r;
  r.mode = mode_;
  r.frame_time_us = cur.time_us;
  r.ref_time_us = ref.time_us;
  r.n_features = cur.n;
  r.n_matches = corr_.n;
  corr_.n_drawn = 0;
  if (ref.n < p_.landing.min_matches || cur.n < p_.landing.min_matches) return rejected(r, Reject::kTooFewFeatures);
  if (!ref.pose_valid || !cur.pose_valid) return rejected(r, Reject::kNoPose);
  r.baseline_m = scale_from_pose(ref.pose, cur.pose, p_.camera);
  if (r.baseline_m < p_.tracker.min_baseline_m) return rejected(r, Reject::kSmallBaseline);
  if (corr_.n < p_.landing.min_matches) return rejected(r, Reject::kTooFewMatches);
  // With the parallel-platform model the platform is searched for under the floor's motion
  // later, so a failed general second-plane fit is not final there.
  const bool landing = mode_ == Mode::kLanding;
  const bool second_optional = align && p_.landing.parallel_platform;
  if (!fitter_.fit_first_plane(corr_, r)) return r;
  bool have_h2 = landing && fitter_.fit_second_plane(corr_, r);
  if (landing && !have_h2 && !second_optional) return r;
  if (p_.refine_correspondences) {
    // Re-align each plane's correspondences under its homography, then re-fit on them.
    fitter_.refine_plane(ref.gray, cur.gray, corr_.h1, corr_.in1.data(), corr_);
    if (have_h2) fitter_.refine_plane(ref.gray, cur.gray, corr_.h2, corr_.in2.data(), corr_);
    if (!fitter_.fit_first_plane(corr_, r)) return r;
    have_h2 = landing && fitter_.fit_second_plane(corr_, r);
    if (landing && !have_h2 && !second_optional) return r;
  }
  corr_.h2_valid = have_h2;
  corr_.n_drawn = corr_.n;
  const bool ok = landing ? landing_.solve(ref, cur, align, fitter_, corr_, r)
                          : ingress_.solve(ref, cur, cur_gray, fitter_, corr_, r);
  r.valid = ok;
  if (ok) r.reason = Reject::kNone;
  return r;
}

}  // namespace vision

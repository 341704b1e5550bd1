// Feature tracking and reference-frame selection (paper section 3.1), no bus inside.
//
// The ring of tracker.history + 1 kept frames holds key frames spaced by camera travel
// (tracker.keyframe_spacing_m) plus the newest frame: a newest frame that moved less than the
// spacing from the key frame before it is replaced by the next one, which is matched to that
// key frame directly (around the pose-predicted positions of its features). So the history
// spans camera travel and tracks run through key frames only, not through every frame: the
// same table serves any processing rate. Each feature knows across how many kept frames it
// has been tracked continuously, and at what inverse depth (a per-track filter of the depths its
// matches measured under the pose's motion): the depth puts the feature's pose window, where
// the next frame must show it (matcher.hpp, PoseWindow), so on a repeated texture the pose
// decides which repeat is the feature. The reference for a solve is the oldest kept frame from which
// at least tracker.min_tracked features have been tracked and whose camera baseline the mode
// accepts. All buffers are taken in init(); track() does not touch the heap.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "camera_geometry.hpp"
#include "features.hpp"
#include "matcher.hpp"
#include "vision_params.hpp"
#include "vision_result.hpp"

namespace vision {

// One processed frame: its features, their tracks and the pose at its exposure.
struct TrackedFrame {
  std::vector<Feature> feats;
  std::vector<std::int32_t> prev;   // index in the previous frame, -1 if new
  std::vector<std::int32_t> track;  // kept frames tracked continuously before this one
  // Inverse depth along the feature's ray in this frame's camera (1/m) and its variance
  // (1/m^2) from the track's matches; variance 0: not measured (a new feature).
  std::vector<float> inv_depth, inv_depth_var;
  int n = 0;
  std::uint64_t time_us = 0;
  VehiclePose pose;
  bool pose_valid = false;
  bool used = false;
  cv::Mat gray;  // copy of the frame (correspondence refinement against a later frame)
  // Start-up: room for max_features features and one width x height image.
  void allocate(int max_features, int width, int height);
};

class FrameTracker {
 public:
  bool init(const VisionParams& p, Mode mode);
  // Forgets every kept frame (e.g. after a mode change).
  void reset();
  // Features of one image into f, without tracking (explicit pairs). False for an image of
  // the wrong type or size (f then has no features).
  bool extract(const FrameIn& in, TrackedFrame& f);
  // Descriptor matching of two frames without a track history (explicit pairs).
  int match_pair(const TrackedFrame& a, const TrackedFrame& b, Match* out, int capacity);
  // Adds the frame as the newest and tracks its features against the previous frame. False
  // (and the frame not kept) for an unusable image.
  bool track(const FrameIn& in);
  const TrackedFrame& newest() const { return frames_[static_cast<std::size_t>(head_)]; }
  // The kept frame `back` kept frames before the newest (0: the newest).
  const TrackedFrame& frame_back(int back) const;
  // Reference rule: of the kept frames with at least min_tracked features tracked from it to
  // the newest and a baseline baseline_usable accepts, the one with the baseline nearest
  // tracker.preferred_baseline_m (0: the oldest). Returns how many kept frames back it is, -1
  // when there is none.
  int select_reference() const;
  // Ingress retry reference: the oldest frame younger than `back` within
  // ingress.retry_baseline_m that baseline_usable accepts; -1 when none.
  int retry_reference(int back) const;
  // Correspondences newest <-> `back` frames before it: each continuous track followed back.
  // Match::a indexes the older frame's features, Match::b the newest's.
  int follow_tracks(int back, Match* out, int capacity) const;

 private:
  // Reference-frame rule: enough baseline (ingress: across the optical axis, little along it).
  bool baseline_usable(const VehiclePose& ref, const VehiclePose& cur) const;
  // f stays in the history: its camera moved at least keyframe_spacing_m from `kept` (or a
  // pose is missing, or the spacing is 0: every frame kept).
  bool is_keyframe(const TrackedFrame& f, const TrackedFrame& kept) const;
  // The previous frame's features at their pose-predicted positions (pred_), or the features
  // themselves when prediction is off or a pose is missing. With the pose, also the motion
  // (motion_R_, motion_T_) and, with matcher.pose_window, each feature's pose window
  // (windows_): none when the pose window is off or the motion unknown.
  const Feature* predict_tracks(const TrackedFrame& prev, const VehiclePose& cur, bool cur_valid);
  // The pose window of one previous-frame feature at normalised position a with inverse depth
  // w (variance var_w) under the motion: centre and radius from the pose's and the features'
  // noise and the depth's uncertainty.
  // With the direction of its epipolar line (PoseWindow::band_dx, band_dy).
  PoseWindow pose_window(const Point2& a, double w, double var_w) const;
  // The inverse depth of each matched feature of cur, measured from its match under the
  // motion and fused with the previous frame's value of the track.
  void update_depths(const TrackedFrame& prev, TrackedFrame& cur, int n_matches) const;
  // The feature of prev nearest feature i (within matcher.depth_neighbour_px) whose track
  // measured its depth; -1 when none.
  int nearest_measured(const TrackedFrame& prev, int i) const;
  // Variance of one feature's predicted position in normalised image units (both exposures'
  // pose noise and both features' position noise) at inverse depth w.
  double prediction_var_norm(double w) const;

  VisionParams p_;
  Mode mode_ = Mode::kLanding;
  FeatureExtractor extractor_;
  Matcher matcher_;
  std::vector<TrackedFrame> frames_;  // ring of history + 1 kept frames
  TrackedFrame incoming_;             // the frame being tracked (swapped into the ring)
  int head_ = -1;                     // newest frame
  int kept_ = 0;                      // frames in the ring
  std::vector<Match> matches_;        // frame-to-frame tracking
  std::vector<Feature> pred_;         // previous frame's features moved to where the pose predicts them
  std::vector<PoseWindow> windows_;   // their pose windows (matcher.pose_window)
  bool windows_valid_ = false;        // windows_ hold this frame pair's windows
  std::vector<std::int32_t> measured_;  // previous frame's features with a measured depth
  int n_measured_ = 0;
  bool motion_valid_ = false;         // motion_R_, motion_T_ hold this frame pair's motion
  Eigen::Matrix3d motion_R_ = Eigen::Matrix3d::Identity();  // previous camera -> current: X2 = R X1 + T
  Eigen::Vector3d motion_T_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d floor_n_ = Eigen::Vector3d::Zero();        // landing: n . X1 = 1 on the floor (0: unknown)
};

}  // namespace vision

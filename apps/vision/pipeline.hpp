// The per-frame vision pipeline (paper sections 3.1-3.3), no bus inside.
//
// process_frame(): extract features, track them against the previous frame, pick the
// reference frame (the oldest kept frame from which at least min_tracked features have been
// tracked continuously), then solve the two-view problem against it.
// process_pair(): the same solve for an explicit pair matched by descriptor alone (tools,
// evaluation). All buffers are allocated in init(); the frame path does not touch the heap.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "features.hpp"
#include "camera_geometry.hpp"
#include "footprint.hpp"
#include "plane_alignment.hpp"
#include "plane_motion.hpp"
#include "homography.hpp"
#include "opening_detector.hpp"
#include "matcher.hpp"
#include "vision_params.hpp"

namespace vision {

enum class Mode : std::uint8_t { kLanding = 0, kIngress = 1 };

// Why a frame produced no waypoint. Counted per reason in VISION.HK.
enum class Reject : std::uint8_t {
  kNone = 0,
  kBadImage,           // empty, wrong type or size
  kNoPose,             // pose at exposure missing for either frame
  kTooFewFeatures,
  kNoReference,        // no past frame with enough continuous tracks and a usable baseline yet
  kSmallBaseline,      // camera moved less than min_baseline_m
  kTooFewMatches,
  kNoDominantPlane,    // floor/wall RANSAC failed or too little support
  kDegenerateHomography,
  kNoPlatform,         // landing: no second plane with enough support
  kNoDecomposition,    // no physical decomposition
  kInconsistentMotion, // decomposition disagrees with the pose source's rotation
  kBadGeometry,        // result outside physical bounds (behind camera, negative height...)
  kNoOpening,          // ingress: no opening block
  kPlatformAtEdge,     // landing: platform features reach the image border (partly out of view)
  kCount
};
const char* to_string(Reject r);
constexpr int kRejectCount = static_cast<int>(Reject::kCount);

struct FrameIn {
  const cv::Mat* gray = nullptr;  // 8-bit, camera.width x camera.height
  std::uint64_t time_us = 0;
  VehiclePose pose;
  bool pose_valid = false;
};

struct VisionResult {
  bool valid = false;
  Reject reason = Reject::kNone;
  Mode mode = Mode::kLanding;
  std::uint64_t frame_time_us = 0, ref_time_us = 0;
  Eigen::Vector3d waypoint_w = Eigen::Vector3d::Zero();  // landing: aim point on the platform
  double platform_height_m = 0;                          // above the floor plane
  bool has_platform_yaw = false;                         // landing: footprint side direction
  double platform_yaw_rad = 0;                           // world, [0, pi/2)
  int n_features = 0, n_matches = 0, n_plane1_inliers = 0, n_plane2_inliers = 0;
  double plane1_inlier_ratio = 0, plane2_inlier_ratio = 0;
  double quality = 0;              // 0..1
  double baseline_m = 0;
  double rot_err_rad = 0;          // decomposition vs pose-source rotation
  double align_rms_before = 0, align_rms_after = 0;  // normalised units
  Eigen::Vector3d aim_px = Eigen::Vector3d::Zero();  // (u, v, 1) in the current frame
  // ingress
  double opening_width_m = 0, opening_height_m = 0;
  Eigen::Vector3d opening_left_w = Eigen::Vector3d::Zero(), opening_right_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d opening_top_w = Eigen::Vector3d::Zero(), opening_bottom_w = Eigen::Vector3d::Zero();
  OpeningBox box;
  bool width_valid = false, height_valid = false;
};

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
  bool draw_diagnostic(const cv::Mat& gray, cv::Mat& bgr) const;
  // Grey version for the downlink (out: width x height CV_8UC1, preallocated).
  bool draw_diagnostic_gray(const cv::Mat& gray, cv::Mat& out) const;
  const VisionParams& params() const { return p_; }
  // Landing: the top footprint of the last solve that reached the aim point (evaluation).
  const PlatformFootprint& last_footprint() const { return last_footprint_; }
  Mode mode() const { return mode_; }

 private:
  struct Slot {
    std::vector<Feature> feats;
    std::vector<std::int32_t> prev;   // index in the previous slot, -1 if new
    std::vector<std::int32_t> track;  // frames tracked continuously before this one
    int n = 0;
    std::uint64_t time_us = 0;
    VehiclePose pose;
    bool pose_valid = false;
    bool used = false;
    cv::Mat gray;  // copy of the frame (correspondence refinement against a later frame)
  };
  bool extract(const FrameIn& in, Slot& s);
  // Reference-frame rule: enough baseline (ingress: across the optical axis, little along it).
  bool baseline_usable(const VehiclePose& ref, const VehiclePose& cur) const;
  // Solves the current slot against the slot `back` frames before it, following each
  // continuous track back (process_frame's correspondences).
  VisionResult solve_back(int cur_i, int back, const FrameIn& in);
  // Ingress retry reference: the oldest frame younger than `back` within
  // ingress.retry_baseline_m that baseline_usable accepts; -1 when none.
  int retry_reference(int cur_i, int back, const VehiclePose& cur) const;
  int build_pairs_from_matches(const Slot& a, const Slot& b, int nm);
  VisionResult solve(const Slot& ref, const Slot& cur, const cv::Mat& cur_gray, int np, bool align);
  bool fit_first_plane(int np, VisionResult& r);
  bool fit_second_plane(int np, VisionResult& r);
  void refine_plane(const cv::Mat& img1, const cv::Mat& img2, const Eigen::Matrix3d& Hn, const std::uint8_t* mask, int np);
  bool solve_landing(const Slot& ref, const Slot& cur, int np, bool align, VisionResult& r);
  bool solve_ingress(const Slot& ref, const Slot& cur, const cv::Mat& gray, int np, VisionResult& r);
  // Tracking: the previous frame's features at their pose-predicted positions (pred_), or
  // the features themselves when prediction is off or a pose is missing.
  const Feature* predict_tracks(const Slot& prev, const VehiclePose& cur, bool cur_valid);
  // Ingress: makes plane 1 (h1_, in1_) the nearer of the two strongest planes (the wall).
  void choose_wall_plane(const Slot& ref, const Slot& cur, int np, VisionResult& r);
  // Mean depth (m, along camera 2's axis) of a plane's features under the pose-consistent
  // decomposition; -1 if none.
  double plane_depth_m(const Slot& ref, const Slot& cur, const Eigen::Matrix3d& H, const std::uint8_t* mask, int np,
                       double baseline_m);
  static constexpr double kNearerPlaneFrac = 0.9;  // second plane must be this much nearer to be the wall
  // Ingress: everything seen through an opening is behind the wall. Triangulates the opening
  // features (in2_) with the pose's relative motion and compares each depth with the wall
  // plane's along the same ray. False when most of them are not behind it: the "wall" is then
  // a plane behind the real wall (a richly textured room seen through a large opening in a
  // sparsely textured wall) and the "opening" is whatever stands in front of it.
  bool opening_behind_wall(const Slot& ref, const Slot& cur, const CamPlane& wall_c, int np) const;
  static constexpr double kDepthOrderFrac = 0.05;  // depths within 5 % of the wall's are undecided
  static constexpr double kMinBehindFrac = 0.6;    // of the decided opening features
  bool choose_motion(const Slot& ref, const Slot& cur, const Eigen::Matrix3d& H, const std::uint8_t* mask, int np,
                     PlaneMotion& out, Eigen::Matrix3d& Hn, VisionResult& r);

  VisionParams p_;
  Mode mode_ = Mode::kLanding;
  FeatureExtractor extractor_;
  Matcher matcher_;
  HomographyRansac ransac_;
  OpeningDetector opening_;
  std::vector<Slot> slots_;  // ring of history + 1 frames
  int head_ = -1;            // newest slot
  int frames_ = 0;
  Slot pair_a_, pair_b_;
  std::vector<Match> matches_;
  std::vector<Feature> pred_;  // previous frame's features moved to where the pose predicts them
  std::vector<Point2> x1_, x2_, px1_, px2_, sub1_, sub2_;
  std::vector<std::int32_t> sub_idx_;
  std::vector<std::uint8_t> in1_, in2_, sub_in_;
  int last_np_ = 0;
  bool h2_valid_ = false;
  Eigen::Matrix3d h1_ = Eigen::Matrix3d::Identity(), h2_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d last_aim_px_ = Eigen::Vector3d::Zero();
  // Landing aim point: the top's footprint in the plane (footprint.hpp platform_footprint).
  bool aim_at_footprint(const Slot& cur, const CamPlane& plat_c, int np, double& ax, double& ay);
  // The footprint rectangle's corners, projected into both frames of the pair, lie at least
  // the edge margin inside the detector border. A top cut by either frame's border ends where
  // the tracked features end, which is rarely within a few pixels of the border: the feature
  // extent test alone let cut footprints through (SIL: aim point 0.5 x the camera's offset
  // off the centre, vision_eval --track).
  bool footprint_in_view(const Slot& ref, const Slot& cur) const;
  // Landing, parallel model: when no plane nearer than the dominant one has support, the
  // dominant plane may be the top. Finds a farther parallel plane with floor support and swaps
  // the roles (in1_ floor, in2_ top, floor_m and alpha rewritten). Returns the top's inlier
  // count, 0 if there is no such floor (masks then unchanged apart from in2_).
  int swap_if_top_dominant(int np, PlaneMotion& floor_m, double& alpha, VisionResult& r);
  static constexpr double kMinFloorAlpha = 0.2;  // floor at most 5x the top's depth
  double last_footprint_z_m_ = 0;  // world height of the footprint's points (mean)
  std::vector<Eigen::Vector2d> plat_xy_;  // world xy of the platform inliers (start-up sized)
  std::vector<double> plat_work_;
  PlatformFootprint last_footprint_;
  FootprintReference footprint_ref_;
};

}  // namespace vision

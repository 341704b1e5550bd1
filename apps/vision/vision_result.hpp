// What the vision pipeline takes in (one grey frame and the pose at its exposure) and what it
// gives back (a waypoint, or the reason there is none, plus the solve's figures).
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "camera_geometry.hpp"
#include "opening_detector.hpp"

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
  // Landing, not valid (platform_at_edge): waypoint_w is the centroid of the part of a top in
  // view, a sighting to fly toward, never an aim point.
  bool sighting = false;
  double platform_height_m = 0;                          // above the floor plane
  bool has_platform_yaw = false;                         // landing: footprint side direction
  double platform_yaw_rad = 0;                           // world, [0, pi/2)
  double footprint_long_m = 0, footprint_short_m = 0;    // landing, with the yaw: footprint sides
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
  // The wall plane's unit normal in the world, pointing from the wall toward the camera
  // (zero when no wall was measured).
  Eigen::Vector3d wall_normal_w = Eigen::Vector3d::Zero();
  OpeningBox box;
  bool width_valid = false, height_valid = false;
};

// r marked invalid for the given reason.
inline VisionResult rejected(VisionResult r, Reject why) {
  r.valid = false;
  r.reason = why;
  return r;
}

}  // namespace vision

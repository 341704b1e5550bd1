// Parameters of the vision pipeline. The table loader (vision_table.cpp) fills these from
// tables/vision.toml and validates them; the logic classes take them by value at start-up.
#pragma once

#include <cstdint>

namespace vision {

enum class DetectorKind : std::uint8_t { kCenSurE = 0, kOrb = 1, kFast = 2 };
enum class DescriptorKind : std::uint8_t { kRingBinary = 0, kOrb = 1 };

struct DetectorParams {
  DetectorKind kind = DetectorKind::kCenSurE;
  int num_scales = 4;               // centre-surround box scales n = 1..num_scales
  float response_threshold = 6.0f;  // |inner mean - surround mean|, grey levels
  float harris_ratio_max = 10.0f;   // line suppression: reject if tr^2/det >= (r+1)^2/r
  int max_features = 600;           // strongest kept after spatial bucketing
  int bucket_cols = 8;              // bucketing grid: spreads features over the image
  int bucket_rows = 6;
  int border_px = 24;               // no features this close to the image edge
};

struct MatcherParams {
  int max_hamming = 60;             // of 256 bits
  float ratio = 0.8f;               // best / second-best distance
  bool mutual = true;               // cross-check
  float track_radius_px = 48.0f;    // frame-to-frame search radius (tracking)
  int max_scale_diff = 1;           // scale levels a match may jump
  bool predict_motion = false;      // search around where the pose predicts a feature moved (flight table: true)
};

struct RansacParams {
  double threshold_px = 1.5;        // reprojection threshold
  int max_iterations = 400;
  double confidence = 0.999;
  int refine_rounds = 3;            // inlier re-selection + least-squares rounds
  std::uint32_t seed = 12345u;
};

struct TrackerParams {
  int min_tracked = 60;             // reference frame: oldest with >= this many continuous tracks
  int history = 20;                 // frames kept for reference selection
  double min_baseline_m = 0.05;     // camera-centre separation needed for a usable pair
  // Landing: the reference is the oldest frame within this separation (0: no cap). Flown fast
  // over a small top, the oldest frame with min_tracked tracks is 0.4-0.8 m back and shares
  // only a strip of floor with this frame: a top that entered the view since has no tracks.
  double max_baseline_m = 0.0;
};

struct LandingParams {
  int min_matches = 40;             // fewer: kTooFewFeatures
  int min_floor_inliers = 30;
  int min_platform_inliers = 12;    // support on the second plane that means "platform"
  double min_floor_inlier_ratio = 0.25;
  bool align_homographies = true;   // the paper's accuracy step
  double min_edge_margin_px = 20;   // platform features this close to the border: reject
  bool aim_box_centre = true;       // aim at the platform features' box centre (else centroid)
  bool parallel_platform = true;    // alignment constrains the platform top parallel to the floor
  double max_rotation_disagreement_rad = 0.15;  // vs pose-source relative rotation
  double max_normal_angle_rad = 0.35;           // platform normal vs floor normal
};

struct IngressParams {
  int min_opening_outliers = 8;
  int max_inliers_in_opening = 0;
  int cell_px = 16;                       // inlier/outlier histogram cell side
  double min_edge_step_dn = 6.0;          // mean intensity step an edge snap needs
  double min_opening_frac = 0.06;         // block side, fraction of the image
  bool require_closed_box = true;         // wall inliers on all four sides, off the border
  // Forward camera: only the baseline across the optical axis makes wall/room parallax (motion
  // towards the wall barely separates them near the focus of expansion). A reference frame
  // needs min_baseline_m across the axis and at most this much along it per metre across.
  double max_axial_baseline_ratio = 0.5;
  // m, 0 = off. When the oldest usable reference shows no opening, the frame is solved again
  // against the oldest younger frame at most this far back. On a straight search line the oldest
  // reference is the whole history back (0.6 m at 0.3 m/s): the room seen through a 0.5-0.6 m
  // opening slides ~half the opening's width against it over that baseline, and few room
  // features stay tracked (5-7 per frame; 16 needed). Refinement's successful frames keep
  // their long baselines: only frames that found nothing are solved twice.
  double retry_baseline_m = 0.0;
};

struct CameraModel {
  double fx = 400, fy = 400, cx = 319.5, cy = 239.5;
  double k1 = 0, k2 = 0;
  // camera-to-body rotation R_c (row-major) and lever arm t_c (camera centre, body frame, m)
  double r_cb[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};  // down camera (conventions.md)
  double t_cb_m[3] = {0, 0, -0.05};
  int width = 640, height = 480;
};

struct VisionParams {
  DetectorParams detector;
  DescriptorKind descriptor = DescriptorKind::kRingBinary;
  bool refine_correspondences = true;  // LK patch re-alignment under each plane's homography
  MatcherParams matcher;
  RansacParams ransac;
  TrackerParams tracker;
  LandingParams landing;
  IngressParams ingress;
  CameraModel camera;
};

}  // namespace vision

// Parameters of the vision pipeline (tables/vision.toml): declared once, here.
//
// The vision table is sectioned ([detector], [matcher], ...; keys "detector.num_scales"): each
// section is one list in the framework's sectioned form (fsw/params.hpp, "A table in
// sections"), the section first in every row:
//   F(sec, name, unit, min, max, default, flags, description)           double
//   I(sec, name, type, unit, min, max, default, flags, description)     integer of `type`
//   B(sec, name, default, flags, description)                            bool
//   E(sec, name, EnumType, kDefault, "default", flags, description)     a name in the table,
//       an EnumType member in the struct (vision_table.cpp maps the names; the schema's
//       names_known rule lists them)
// From each list come the logic's struct (FSW_SECTION_FIELDS), the schema rows
// (FSW_SECTION_DESCS) and the reader (FSW_SECTION_READ); the compiler checks every default
// against its range as it does for the other apps.
//
// The lists' order in vision_table.cpp is the table's order: the order of Table::dump() and so
// of the CRC in VISION.HK. Append new keys; do not reorder old ones.
#pragma once

#include <cstdint>

#include "camera_calibration.hpp"
#include "fsw/params.hpp"

namespace vision {

enum class DetectorKind : std::uint8_t { kCenSurE = 0, kOrb = 1, kFast = 2 };
enum class DescriptorKind : std::uint8_t { kRingBinary = 0, kOrb = 1 };

// Start-up only: sizes the feature, track and match buffers (and picks the detector object)
// that the pipeline allocates once at init.
constexpr unsigned kSizesBuffers = fsw::kStartupOnly;

#define VISION_PIPELINE_PARAMS(F, I, B, S, A, E)                                                               \
  B(pipeline, refine_correspondences, true, fsw::kTunable, "LK patch re-alignment under each plane's homography")

#define VISION_DETECTOR_PARAMS(F, I, B, S, A, E)                                                               \
  E(detector, kind, DetectorKind, kCenSurE, "censure", kSizesBuffers,                                     \
    "censure, orb or fast (the benchmark picks censure); orb also selects the ORB descriptor")            \
  I(detector, num_scales, int, "", 2, 6, 4, kSizesBuffers, "centre-surround scales n = 1..N")             \
  F(detector, response_threshold, "grey", 0.5, 100, 6.0, fsw::kTunable, "minimum absolute difference of the centre and surround box means") \
  F(detector, harris_ratio_max, "", 1.5, 100, 10.0, fsw::kTunable,                                        \
    "edge suppression: eigenvalue ratio limit (reject if tr^2/det >= (r+1)^2/r)")                         \
  I(detector, max_features, int, "", 16, 2000, 600, kSizesBuffers, "features kept per frame (strongest after bucketing)") \
  I(detector, bucket_cols, int, "", 1, 32, 8, fsw::kTunable, "bucketing grid columns (spreads features over the image)") \
  I(detector, bucket_rows, int, "", 1, 32, 6, fsw::kTunable, "bucketing grid rows")                       \
  I(detector, border_px, int, "px", 0, 64, 24, fsw::kTunable, "no features this close to the edge")

#define VISION_MATCHER_PARAMS(F, I, B, S, A, E)                                                                \
  I(matcher, max_hamming, int, "bits", 1, 256, 60, fsw::kTunable, "largest descriptor distance accepted (of 256)") \
  F(matcher, ratio, "", 0.3, 1.0, 0.8, fsw::kTunable,                                                     \
    "best / second-best distance ratio (compared in single precision)")                                  \
  B(matcher, mutual, true, fsw::kTunable, "cross-check matches")                                          \
  F(matcher, track_radius_px, "px", 2, 400, 144.0, fsw::kTunable,                                         \
    "frame-to-frame search radius around the pose-predicted position (covers platform parallax and "     \
    "pose noise left after the prediction)")                                                             \
  I(matcher, max_scale_diff, int, "", 0, 5, 1, fsw::kTunable, "scale levels a match may jump")            \
  B(matcher, predict_motion, true, fsw::kTunable,                                                         \
    "track around the pose-predicted position (floor homography down, rotation forward)")                \
  B(matcher, pose_window, false, fsw::kTunable,                                                           \
    "landing: match each feature first inside the window its pose prediction and depth allow, a gate "   \
    "match only on its epipolar line (repeated textures; needs predict_motion; off: the gate alone)")    \
  F(matcher, pose_sigma_m, "m", 0.0, 0.1, 0.001, fsw::kTunable,                                           \
    "pose source: position noise at one exposure, per axis (sizes the pose window)")                     \
  F(matcher, pose_sigma_rad, "rad", 0.0, 0.1, 0.002, fsw::kTunable,                                       \
    "pose source: attitude noise at one exposure, per axis (sizes the pose window)")                     \
  F(matcher, feature_sigma_px, "px", 0.05, 5, 0.5, fsw::kTunable,                                         \
    "a feature's position noise in one image (sizes the pose window and the depth of a track)")         \
  F(matcher, window_sigmas, "", 1, 10, 3.0, fsw::kTunable,                                                \
    "pose window radius in standard deviations of the predicted position")                               \
  F(matcher, depth_neighbour_px, "px", 0, 400, 32.0, fsw::kTunable,                                       \
    "a new feature's window is at the depth of the nearest tracked feature within this (the same "       \
    "surface, most likely), else at the floor's (0 = always the floor's)")

#define VISION_RANSAC_PARAMS(F, I, B, S, A, E)                                                                 \
  F(ransac, threshold_px, "px", 0.1, 20, 1.5, fsw::kTunable, "reprojection threshold")                    \
  I(ransac, max_iterations, int, "", 10, 10000, 400, fsw::kTunable, "iteration cap")                      \
  F(ransac, confidence, "", 0.5, 0.99999, 0.999, fsw::kTunable, "adaptive stop confidence")               \
  I(ransac, refine_rounds, int, "", 0, 10, 3, fsw::kTunable, "inlier re-selection + least squares rounds") \
  I(ransac, seed, std::uint32_t, "", 1, 2147483647, 12345, fsw::kTunable, "RNG seed (reproducible)")

#define VISION_TRACKER_PARAMS(F, I, B, S, A, E)                                                                \
  I(tracker, min_tracked, int, "", 8, 2000, 60, fsw::kTunable,                                            \
    "continuous tracks the reference frame needs (the oldest frame with this many is taken)")            \
  I(tracker, history, int, "frames", 1, 120, 20, kSizesBuffers,                                         \
    "key frames kept for reference selection (history x keyframe_spacing_m must reach max_baseline_m)")  \
  F(tracker, keyframe_spacing_m, "m", 0.0, 0.5, 0.02, fsw::kTunable,                                      \
    "camera travel between kept frames (0 = keep every processed frame); frames in between are "        \
    "tracked through, so the history spans travel at any processing rate")                              \
  F(tracker, min_baseline_m, "m", 0.005, 5, 0.12, fsw::kTunable, "camera travel needed for a pair")       \
  F(tracker, max_baseline_m, "m", 0.0, 5, 0.3, fsw::kTunable,                                             \
    "landing: reference at most this far back (0 = oldest with min_tracked tracks); a top that entered " \
    "the view after an older reference has no tracks to it")                                            \
  F(tracker, preferred_baseline_m, "m", 0.0, 5, 0.2, fsw::kTunable,                                       \
    "of the usable references, the one with the baseline nearest this (0 = the oldest); longer pairs "  \
    "keep fewer tracks on the top (a biased centre) or in the room behind an opening")

#define VISION_LANDING_PARAMS(F, I, B, S, A, E)                                                                \
  I(landing, min_matches, int, "", 8, 2000, 40, fsw::kTunable, "fewer matches: too_few_matches")          \
  I(landing, min_floor_inliers, int, "", 8, 2000, 30, fsw::kTunable, "dominant-plane support")            \
  I(landing, min_platform_inliers, int, "", 4, 2000, 12, fsw::kTunable, "second-plane support = platform") \
  F(landing, min_floor_inlier_ratio, "", 0.0, 1.0, 0.25, fsw::kTunable, "dominant-plane inliers / matches") \
  B(landing, align_homographies, true, fsw::kTunable, "align both planes to one motion")                  \
  F(landing, min_edge_margin_px, "px", 0, 200, 4.0, fsw::kTunable,                                        \
    "platform features closer than this to the image border (inside detector.border_px): platform_at_edge") \
  B(landing, aim_box_centre, true, fsw::kTunable, "aim at the features' box centre (else centroid)")      \
  B(landing, parallel_platform, true, fsw::kTunable, "platform top parallel to the floor")                \
  F(landing, max_rotation_disagreement_rad, "rad", 0.001, 1.0, 0.15, fsw::kTunable,                       \
    "decomposition vs pose-source rotation")                                                             \
  F(landing, max_normal_angle_rad, "rad", 0.01, 1.5, 0.35, fsw::kTunable, "platform vs floor normal")

#define VISION_INGRESS_PARAMS(F, I, B, S, A, E)                                                                \
  I(ingress, min_opening_outliers, int, "", 1, 1000, 16, fsw::kTunable, "outliers an opening block needs") \
  I(ingress, max_inliers_in_opening, int, "", 0, 100, 2, fsw::kTunable, "wall inliers tolerated in the block") \
  I(ingress, cell_px, int, "px", 4, 64, 16, fsw::kTunable, "inlier/outlier histogram cell side")          \
  F(ingress, min_edge_step_dn, "DN", 0.5, 255, 6.0, fsw::kTunable, "mean intensity step an opening edge snap needs") \
  F(ingress, min_opening_frac, "", 0.0, 1.0, 0.06, fsw::kTunable, "smallest block side / image size")     \
  B(ingress, require_closed_box, true, fsw::kTunable,                                                     \
    "wall inliers on the opening sides (one may be a depth step instead), box off the border")           \
  F(ingress, max_axial_baseline_ratio, "", 0.0, 10.0, 0.5, fsw::kTunable,                                 \
    "reference frame: baseline along / across the optical axis at most (only the baseline across the "   \
    "axis separates wall and room)")                                                                     \
  F(ingress, retry_baseline_m, "m", 0.0, 5, 0.2, fsw::kTunable,                                           \
    "no opening against the oldest reference: solve again against the oldest within this baseline (0 = off)")

// The sections of the vision table (fsw/params.hpp, "A table in sections"); `pipeline` keys
// have no prefix although the pipeline's struct holds them.
#define FSW_PARAM_KEY_pipeline(name) name
#define FSW_PARAM_KEY_detector(name) detector.name
#define FSW_PARAM_KEY_matcher(name) matcher.name
#define FSW_PARAM_KEY_ransac(name) ransac.name
#define FSW_PARAM_KEY_tracker(name) tracker.name
#define FSW_PARAM_KEY_landing(name) landing.name
#define FSW_PARAM_KEY_ingress(name) ingress.name
#define FSW_PARAM_KEY_diag(name) diag.name

struct DetectorParams {
  FSW_SECTION_FIELDS(VISION_DETECTOR_PARAMS)
};
struct MatcherParams {
  FSW_SECTION_FIELDS(VISION_MATCHER_PARAMS)
};
struct RansacParams {
  FSW_SECTION_FIELDS(VISION_RANSAC_PARAMS)
};
struct TrackerParams {
  FSW_SECTION_FIELDS(VISION_TRACKER_PARAMS)
};
struct LandingParams {
  FSW_SECTION_FIELDS(VISION_LANDING_PARAMS)
};
struct IngressParams {
  FSW_SECTION_FIELDS(VISION_INGRESS_PARAMS)
};

// Not in the vision table: the app fills it from tables/camera.toml at start-up (the camera
// calibration's schema, lib/camera_model, declares it; the defaults serve tests and tools).
struct CameraModel {
  // Defaults: the camera table's declared calibration (lib/camera_model), never a second copy.
  double fx = camera::TableParams{}.fx, fy = camera::TableParams{}.fy;
  double cx = camera::TableParams{}.cx, cy = camera::TableParams{}.cy;
  double k1 = camera::TableParams{}.k1, k2 = camera::TableParams{}.k2;
  // camera-to-body rotation R_c (row-major) and lever arm t_c (camera centre, body frame, m)
  double r_cb[9] = {0, -1, 0, -1, 0, 0, 0, 0, -1};  // the down mount (conventions.md)
  double t_cb_m[3] = {camera::TableParams{}.lever_arm_m[0], camera::TableParams{}.lever_arm_m[1],
                      camera::TableParams{}.lever_arm_m[2]};
  int width = static_cast<int>(camera::TableParams{}.width), height = static_cast<int>(camera::TableParams{}.height);
};

struct VisionParams {
  DetectorParams detector;
  // Derived from detector.kind: orb pairs with the ORB descriptor, the others with the ring.
  DescriptorKind descriptor = DescriptorKind::kRingBinary;
  FSW_SECTION_FIELDS(VISION_PIPELINE_PARAMS)
  MatcherParams matcher;
  RansacParams ransac;
  TrackerParams tracker;
  LandingParams landing;
  IngressParams ingress;
  CameraModel camera;
};

}  // namespace vision

#include "vision_table.hpp"

#include <cstdio>
#include <cstring>
#include <iterator>

namespace vision {
namespace {

using fsw::ParamType;
const fsw::ParamDesc kParams[] = {
    {"mode", ParamType::kString, "", 1, 15, true, "landing | ingress"},
    {"refine_correspondences", ParamType::kBool, "", 0, 0, true, "LK patch re-alignment under each plane's homography"},
    {"detector.kind", ParamType::kString, "", 1, 15, true, "censure | orb | fast (benchmark decides: censure)"},
    {"detector.num_scales", ParamType::kInt, "", 2, 6, true, "centre-surround scales n = 1..N"},
    {"detector.response_threshold", ParamType::kFloat, "grey", 0.5, 100, true, "minimum |centre - surround| mean"},
    {"detector.harris_ratio_max", ParamType::kFloat, "", 1.5, 100, true, "edge suppression: eigenvalue ratio limit"},
    {"detector.max_features", ParamType::kInt, "", 16, 2000, true, "features kept per frame"},
    {"detector.bucket_cols", ParamType::kInt, "", 1, 32, true, "bucketing grid columns"},
    {"detector.bucket_rows", ParamType::kInt, "", 1, 32, true, "bucketing grid rows"},
    {"detector.border_px", ParamType::kInt, "px", 0, 64, true, "no features this close to the edge"},
    {"matcher.max_hamming", ParamType::kInt, "bits", 1, 256, true, "largest descriptor distance accepted"},
    {"matcher.ratio", ParamType::kFloat, "", 0.3, 1.0, true, "best / second-best distance ratio"},
    {"matcher.mutual", ParamType::kBool, "", 0, 0, true, "cross-check matches"},
    {"matcher.track_radius_px", ParamType::kFloat, "px", 2, 400, true, "frame-to-frame search radius"},
    {"matcher.max_scale_diff", ParamType::kInt, "", 0, 5, true, "scale levels a match may jump"},
    {"matcher.predict_motion", ParamType::kBool, "", 0, 0, false,
     "track around the pose-predicted position (floor homography down, rotation forward)", 0},
    {"ransac.threshold_px", ParamType::kFloat, "px", 0.1, 20, true, "reprojection threshold"},
    {"ransac.max_iterations", ParamType::kInt, "", 10, 10000, true, "iteration cap"},
    {"ransac.confidence", ParamType::kFloat, "", 0.5, 0.99999, true, "adaptive stop confidence"},
    {"ransac.refine_rounds", ParamType::kInt, "", 0, 10, true, "inlier re-selection + least squares rounds"},
    {"ransac.seed", ParamType::kInt, "", 1, 2147483647, true, "RNG seed (reproducible)"},
    {"tracker.min_tracked", ParamType::kInt, "", 8, 2000, true, "continuous tracks the reference frame needs"},
    {"tracker.history", ParamType::kInt, "frames", 1, 120, true, "frames kept for reference selection"},
    {"tracker.min_baseline_m", ParamType::kFloat, "m", 0.005, 5, true, "camera travel needed for a pair"},
    {"tracker.max_baseline_m", ParamType::kFloat, "m", 0.0, 5, false,
     "landing: reference at most this far back (0 = oldest with min_tracked tracks)", 0},
    {"landing.min_matches", ParamType::kInt, "", 8, 2000, true, "fewer matches: too_few_matches"},
    {"landing.min_floor_inliers", ParamType::kInt, "", 8, 2000, true, "dominant-plane support"},
    {"landing.min_platform_inliers", ParamType::kInt, "", 4, 2000, true, "second-plane support = platform"},
    {"landing.min_floor_inlier_ratio", ParamType::kFloat, "", 0.0, 1.0, true, "dominant-plane inliers / matches"},
    {"landing.align_homographies", ParamType::kBool, "", 0, 0, true, "align both planes to one motion"},
    {"landing.min_edge_margin_px", ParamType::kFloat, "px", 0, 200, true,
     "platform features closer than this to the image border: platform_at_edge"},
    {"landing.aim_box_centre", ParamType::kBool, "", 0, 0, true, "aim at the features' box centre (else centroid)"},
    {"landing.parallel_platform", ParamType::kBool, "", 0, 0, true, "platform top parallel to the floor"},
    {"landing.max_rotation_disagreement_rad", ParamType::kFloat, "rad", 0.001, 1.0, true,
     "decomposition vs pose-source rotation"},
    {"landing.max_normal_angle_rad", ParamType::kFloat, "rad", 0.01, 1.5, true, "platform vs floor normal"},
    {"ingress.min_opening_outliers", ParamType::kInt, "", 1, 1000, true, "outliers an opening block needs"},
    {"ingress.max_inliers_in_opening", ParamType::kInt, "", 0, 100, true, "wall inliers tolerated in the block"},
    {"ingress.cell_px", ParamType::kInt, "px", 4, 64, true, "inlier/outlier histogram cell side"},
    {"ingress.min_edge_step_dn", ParamType::kFloat, "DN", 0.5, 255, true, "mean intensity step an opening edge snap needs"},
    {"ingress.min_opening_frac", ParamType::kFloat, "", 0.0, 1.0, true, "smallest block side / image size"},
    {"ingress.require_closed_box", ParamType::kBool, "", 0, 0, true, "wall inliers on the opening sides (one may be a depth step instead), box off the border"},
    {"ingress.max_axial_baseline_ratio", ParamType::kFloat, "", 0.0, 10.0, false, "reference frame: baseline along / across the optical axis at most", 0.5},
    {"ingress.retry_baseline_m", ParamType::kFloat, "m", 0.0, 5, false,
     "no opening against the oldest reference: solve again against the oldest within this baseline (0 = off)", 0},
    {"diag.period_frames", ParamType::kInt, "frames", 0, 10000, true, "diagnostic image every N frames (0 off)"},
    {"diag.jpeg_quality", ParamType::kInt, "", 1, 100, true, "diagnostic JPEG quality"},
    {"hk_divisor", ParamType::kInt, "cycles", 1, 1000, true, "housekeeping every N cycles"},
    {"worker_latency_us", ParamType::kInt, "us", 0, 1000000, true, "lockstep model of one pipeline run"},
    {"process_rate_hz", ParamType::kFloat, "Hz", 0.5, 120, false,
     "frames processed per second (<= camera rate_hz; 30 Hz camera / 10 Hz = every 3rd frame)", 10.0},
    {"allow_idle", ParamType::kBool, "", 0, 0, false, "VISION.SET_ACTIVE may idle vision (false: always processing)", 1},
};

bool rule_names(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const char* m = t.get_string("mode");
  const char* d = t.get_string("detector.kind");
  if (std::strcmp(m, "landing") && std::strcmp(m, "ingress")) {
    std::snprintf(msg, cap, "mode '%s' is not landing or ingress", m);
    return false;
  }
  if (std::strcmp(d, "censure") && std::strcmp(d, "orb") && std::strcmp(d, "fast")) {
    std::snprintf(msg, cap, "detector.kind '%s' is not censure, orb or fast", d);
    return false;
  }
  return true;
}
bool rule_counts(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const auto mf = t.get_int("detector.max_features");
  if (t.get_int("landing.min_matches") > mf || t.get_int("tracker.min_tracked") > mf ||
      t.get_int("landing.min_floor_inliers") > t.get_int("landing.min_matches")) {
    std::snprintf(msg, cap, "counts must satisfy min_floor_inliers <= min_matches <= max_features and min_tracked <= max_features");
    return false;
  }
  return true;
}
bool rule_baselines(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const double max_m = t.get_float("tracker.max_baseline_m", 0.0);
  if (max_m > 0 && max_m < t.get_float("tracker.min_baseline_m")) {
    std::snprintf(msg, cap, "tracker.max_baseline_m %.3f is below min_baseline_m %.3f (no pair could be used)", max_m,
                  t.get_float("tracker.min_baseline_m"));
    return false;
  }
  const double retry_m = t.get_float("ingress.retry_baseline_m", 0.0);
  if (retry_m > 0 && retry_m < t.get_float("tracker.min_baseline_m")) {
    std::snprintf(msg, cap, "ingress.retry_baseline_m %.3f is below min_baseline_m %.3f (no pair could be used)", retry_m,
                  t.get_float("tracker.min_baseline_m"));
    return false;
  }
  return true;
}
const fsw::CrossRule kRules[] = {
    {"names_known", "mode and detector.kind are known names", rule_names},
    {"baselines_ordered", "tracker.max_baseline_m and ingress.retry_baseline_m are 0 (off) or >= min_baseline_m", rule_baselines},
    {"counts_consistent", "min_floor_inliers <= min_matches <= max_features; min_tracked <= max_features", rule_counts},
};

}  // namespace

const fsw::TableSchema kTableSchema = {"vision", "vision.toml",
                                       "Vision pipeline: detector, matcher, RANSAC, tracking, landing, ingress.",
                                       kParams, std::size(kParams), kRules,
                                       std::size(kRules)};

bool params_from_table(const fsw::TableImage& t, AppParams& o) {
  if (t.index_of("detector.kind") < 0 || t.index_of("worker_latency_us") < 0) return false;
  VisionParams& p = o.pipeline;
  o.mode = std::strcmp(t.get_string("mode"), "ingress") == 0 ? Mode::kIngress : Mode::kLanding;
  p.refine_correspondences = t.get_bool("refine_correspondences", true);
  const char* k = t.get_string("detector.kind");
  p.detector.kind = !std::strcmp(k, "orb") ? DetectorKind::kOrb : !std::strcmp(k, "fast") ? DetectorKind::kFast
                                                                                         : DetectorKind::kCenSurE;
  p.descriptor = p.detector.kind == DetectorKind::kOrb ? DescriptorKind::kOrb : DescriptorKind::kRingBinary;
  p.detector.num_scales = static_cast<int>(t.get_int("detector.num_scales", 4));
  p.detector.response_threshold = static_cast<float>(t.get_float("detector.response_threshold", 6));
  p.detector.harris_ratio_max = static_cast<float>(t.get_float("detector.harris_ratio_max", 10));
  p.detector.max_features = static_cast<int>(t.get_int("detector.max_features", 600));
  p.detector.bucket_cols = static_cast<int>(t.get_int("detector.bucket_cols", 8));
  p.detector.bucket_rows = static_cast<int>(t.get_int("detector.bucket_rows", 6));
  p.detector.border_px = static_cast<int>(t.get_int("detector.border_px", 24));
  p.matcher.max_hamming = static_cast<int>(t.get_int("matcher.max_hamming", 60));
  p.matcher.ratio = static_cast<float>(t.get_float("matcher.ratio", 0.8));
  p.matcher.mutual = t.get_bool("matcher.mutual", true);
  p.matcher.track_radius_px = static_cast<float>(t.get_float("matcher.track_radius_px", 48));
  p.matcher.max_scale_diff = static_cast<int>(t.get_int("matcher.max_scale_diff", 1));
  p.matcher.predict_motion = t.get_bool("matcher.predict_motion", false);
  p.ransac.threshold_px = t.get_float("ransac.threshold_px", 1.5);
  p.ransac.max_iterations = static_cast<int>(t.get_int("ransac.max_iterations", 400));
  p.ransac.confidence = t.get_float("ransac.confidence", 0.999);
  p.ransac.refine_rounds = static_cast<int>(t.get_int("ransac.refine_rounds", 3));
  p.ransac.seed = static_cast<std::uint32_t>(t.get_int("ransac.seed", 12345));
  p.tracker.min_tracked = static_cast<int>(t.get_int("tracker.min_tracked", 60));
  p.tracker.history = static_cast<int>(t.get_int("tracker.history", 20));
  p.tracker.min_baseline_m = t.get_float("tracker.min_baseline_m", 0.05);
  p.tracker.max_baseline_m = t.get_float("tracker.max_baseline_m", 0.0);
  p.landing.min_matches = static_cast<int>(t.get_int("landing.min_matches", 40));
  p.landing.min_floor_inliers = static_cast<int>(t.get_int("landing.min_floor_inliers", 30));
  p.landing.min_platform_inliers = static_cast<int>(t.get_int("landing.min_platform_inliers", 12));
  p.landing.min_floor_inlier_ratio = t.get_float("landing.min_floor_inlier_ratio", 0.25);
  p.landing.align_homographies = t.get_bool("landing.align_homographies", true);
  p.landing.parallel_platform = t.get_bool("landing.parallel_platform", true);
  p.landing.aim_box_centre = t.get_bool("landing.aim_box_centre", true);
  p.landing.min_edge_margin_px = t.get_float("landing.min_edge_margin_px", 20);
  p.landing.max_rotation_disagreement_rad = t.get_float("landing.max_rotation_disagreement_rad", 0.15);
  p.landing.max_normal_angle_rad = t.get_float("landing.max_normal_angle_rad", 0.35);
  p.ingress.min_opening_outliers = static_cast<int>(t.get_int("ingress.min_opening_outliers", 8));
  p.ingress.max_inliers_in_opening = static_cast<int>(t.get_int("ingress.max_inliers_in_opening", 0));
  p.ingress.cell_px = static_cast<int>(t.get_int("ingress.cell_px", 16));
  p.ingress.min_edge_step_dn = t.get_float("ingress.min_edge_step_dn", 6.0);
  p.ingress.min_opening_frac = t.get_float("ingress.min_opening_frac", 0.06);
  p.ingress.require_closed_box = t.get_bool("ingress.require_closed_box", true);
  p.ingress.max_axial_baseline_ratio = t.get_float("ingress.max_axial_baseline_ratio", 0.5);
  p.ingress.retry_baseline_m = t.get_float("ingress.retry_baseline_m", 0.0);
  o.diag_period_frames = t.get_int("diag.period_frames", 30);
  o.diag_jpeg_quality = t.get_int("diag.jpeg_quality", 60);
  o.hk_divisor = t.get_int("hk_divisor", 30);
  o.worker_latency_us = t.get_int("worker_latency_us", 30000);
  o.process_rate_hz = t.get_float("process_rate_hz", 10.0);
  o.allow_idle = t.get_bool("allow_idle", true);
  return true;
}

bool rate_valid(const AppParams& p, char* why, std::size_t cap) {
  // 1 % slack: 30 Hz in both tables must pass however the decimals round.
  if (p.camera_rate_hz > 0 && p.process_rate_hz > 0 && p.process_rate_hz <= p.camera_rate_hz * 1.01) return true;
  std::snprintf(why, cap, "process_rate_hz %.2f must be > 0 and <= the camera rate_hz %.2f", p.process_rate_hz,
                p.camera_rate_hz);
  return false;
}

std::uint32_t process_period_us(const AppParams& p) {
  return p.process_rate_hz > 0 ? static_cast<std::uint32_t>(1e6 / p.process_rate_hz + 0.5) : 0u;
}

std::uint32_t frame_tolerance_us(const AppParams& p) {
  return p.camera_rate_hz > 0 ? static_cast<std::uint32_t>(0.5e6 / p.camera_rate_hz) : 0u;
}

}  // namespace vision

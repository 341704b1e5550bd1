#include "vision_table.hpp"

#include <cstdio>
#include <cstring>
#include <iterator>

namespace vision {
namespace {

const fsw::ParamDesc kParams[] = {
    FSW_SECTION_DESCS(VISION_MODE_PARAMS)       //
    FSW_SECTION_DESCS(VISION_PIPELINE_PARAMS)   //
    FSW_SECTION_DESCS(VISION_DETECTOR_PARAMS)   //
    FSW_SECTION_DESCS(VISION_MATCHER_PARAMS)    //
    FSW_SECTION_DESCS(VISION_RANSAC_PARAMS)     //
    FSW_SECTION_DESCS(VISION_TRACKER_PARAMS)    //
    FSW_SECTION_DESCS(VISION_LANDING_PARAMS)    //
    FSW_SECTION_DESCS(VISION_INGRESS_PARAMS)    //
    FSW_SECTION_DESCS(VISION_DIAG_PARAMS)       //
    FSW_SECTION_DESCS(VISION_SHELL_PARAMS)      //
};

// The names the E rows accept (the names_known rule and read_name both use these).
template <class E>
struct NamedValue {
  const char* name;
  E value;
};
const NamedValue<Mode> kModeNames[] = {{"landing", Mode::kLanding}, {"ingress", Mode::kIngress}};
const NamedValue<DetectorKind> kDetectorNames[] = {
    {"censure", DetectorKind::kCenSurE}, {"orb", DetectorKind::kOrb}, {"fast", DetectorKind::kFast}};

template <class E, std::size_t N>
bool find_name(const char* name, const NamedValue<E> (&names)[N], E& out) {
  for (const NamedValue<E>& n : names) {
    if (std::strcmp(name, n.name) != 0) continue;
    out = n.value;
    return true;
  }
  return false;
}

template <class E, std::size_t N>
bool read_named(const fsw::TableImage& t, const char* key, const NamedValue<E> (&names)[N], E& out) {
  char name[16] = {0};
  return fsw::param_read(t, key, name) && find_name(name, names, out);
}

bool rule_names(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const char* m = t.get_string("mode");
  const char* d = t.get_string("detector.kind");
  Mode mode = Mode::kLanding;
  DetectorKind kind = DetectorKind::kCenSurE;
  if (!find_name(m, kModeNames, mode)) {
    std::snprintf(msg, cap, "mode '%s' is not landing or ingress", m);
    return false;
  }
  if (!find_name(d, kDetectorNames, kind)) {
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
                                       std::size(kRules), fsw::TableActivation::kAnyCycle};

bool read_name(const fsw::TableImage& t, const char* key, Mode& out) { return read_named(t, key, kModeNames, out); }
bool read_name(const fsw::TableImage& t, const char* key, DetectorKind& out) {
  return read_named(t, key, kDetectorNames, out);
}

bool read_params(const fsw::TableImage& t, AppParams& out) {
  bool ok = true;
  FSW_SECTION_READ(VISION_MODE_PARAMS, out)
  FSW_SECTION_READ(VISION_PIPELINE_PARAMS, out.pipeline)
  FSW_SECTION_READ(VISION_DETECTOR_PARAMS, out.pipeline.detector)
  FSW_SECTION_READ(VISION_MATCHER_PARAMS, out.pipeline.matcher)
  FSW_SECTION_READ(VISION_RANSAC_PARAMS, out.pipeline.ransac)
  FSW_SECTION_READ(VISION_TRACKER_PARAMS, out.pipeline.tracker)
  FSW_SECTION_READ(VISION_LANDING_PARAMS, out.pipeline.landing)
  FSW_SECTION_READ(VISION_INGRESS_PARAMS, out.pipeline.ingress)
  FSW_SECTION_READ(VISION_DIAG_PARAMS, out.diag)
  FSW_SECTION_READ(VISION_SHELL_PARAMS, out)
  out.pipeline.descriptor =
      out.pipeline.detector.kind == DetectorKind::kOrb ? DescriptorKind::kOrb : DescriptorKind::kRingBinary;
  return ok;
}

bool rate_valid(const AppParams& p, char* why, std::size_t cap) {
  // 1 % slack: 30 Hz in both tables must pass however the decimals round.
  if (p.camera_rate_hz > 0 && p.process_rate_hz >= 0 && p.process_rate_hz <= p.camera_rate_hz * 1.01) return true;
  std::snprintf(why, cap, "process_rate_hz %.2f must be 0 (uncapped) or <= the camera rate_hz %.2f", p.process_rate_hz,
                p.camera_rate_hz);
  return false;
}

bool tracker_valid(const AppParams& p, char* why, std::size_t cap) {
  const TrackerParams& t = p.pipeline.tracker;
  if (!(t.keyframe_spacing_m > 0) || !(t.max_baseline_m > 0) || t.history * t.keyframe_spacing_m >= t.max_baseline_m)
    return true;
  std::snprintf(why, cap, "tracker.history %d x keyframe_spacing_m %.3f m spans less than max_baseline_m %.3f m",
                t.history, t.keyframe_spacing_m, t.max_baseline_m);
  return false;
}

std::uint32_t process_period_us(const AppParams& p) {
  // Uncapped: every camera frame is offered; the worker takes the newest whenever it is free.
  const double rate_hz = p.process_rate_hz > 0 ? p.process_rate_hz : p.camera_rate_hz;
  return rate_hz > 0 ? static_cast<std::uint32_t>(1e6 / rate_hz + 0.5) : 0u;
}

std::uint32_t frame_tolerance_us(const AppParams& p) {
  return p.camera_rate_hz > 0 ? static_cast<std::uint32_t>(0.5e6 / p.camera_rate_hz) : 0u;
}

}  // namespace vision

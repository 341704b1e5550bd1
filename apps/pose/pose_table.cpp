#include "pose_table.hpp"

#include "onboard_pose.hpp"

#include <cstdio>
#include <iterator>

namespace pose {

namespace {
// The stale timeout must cover at least two nominal 100 Hz samples, else jitter alone trips it.
bool stale_covers_two_samples(const PoseParams& p, char* msg, std::size_t cap) {
  if (p.stale_timeout_us >= 20000) return true;
  std::snprintf(msg, cap, "stale_timeout_us must be >= 20000 (two 100 Hz samples)");
  return false;
}

bool source_is_known(const PoseParams& p, char* msg, std::size_t cap) {
  PoseSourceKind k;
  if (parse_source(p.source, k)) return true;
  std::snprintf(msg, cap, "source must be mocap, onboard or onboard_height");
  return false;
}

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(POSE_MONITOR_PARAMS) FSW_PARAM_DESCS(ESTIMATOR_PARAMS)
                                      FSW_PARAM_DESCS(POSE_APP_PARAMS)};
const fsw::CrossRule kRules[] = {
    {"stale_covers_two_samples", "stale_timeout_us >= 20 ms", fsw::typed_rule<PoseParams, &stale_covers_two_samples>},
    {"source_is_known", "source is mocap, onboard or onboard_height", fsw::typed_rule<PoseParams, &source_is_known>}};
}  // namespace

const fsw::TableSchema kPoseTableSchema = {"pose", "pose.toml", "Vehicle state from the pose source: staleness and jump gates",
                                           kParams, std::size(kParams), kRules,
                                           std::size(kRules), fsw::TableActivation::kAnyCycle};

bool read_params(const fsw::TableImage& t, PoseParams& out) {
  bool ok = true;
  FSW_PARAM_READ_LIST(POSE_MONITOR_PARAMS)
  FSW_PARAM_READ_LIST(ESTIMATOR_PARAMS)
  FSW_PARAM_READ_LIST(POSE_APP_PARAMS)
  return ok;
}

}  // namespace pose

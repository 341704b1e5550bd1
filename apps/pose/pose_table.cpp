#include "pose_table.hpp"

#include <cstdio>
#include <iterator>

namespace pose {

namespace {
// The stale timeout must cover at least two nominal 100 Hz samples, else jitter alone trips it.
bool rule_stale(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_int("stale_timeout_us") >= 20000) return true;
  std::snprintf(msg, cap, "stale_timeout_us must be >= 20000 (two 100 Hz samples)");
  return false;
}

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(POSE_MONITOR_PARAMS) FSW_PARAM_DESCS(POSE_APP_PARAMS)};
const fsw::CrossRule kRules[] = {{"stale_covers_two_samples", "stale_timeout_us >= 20 ms", rule_stale}};
}  // namespace

const fsw::TableSchema kPoseTableSchema = {"pose", "pose.toml", "Vehicle state from the pose source: staleness and jump gates",
                                           kParams, std::size(kParams), kRules,
                                           std::size(kRules), fsw::TableActivation::kAnyCycle};

FSW_PARAM_READER2(PoseParams, POSE_MONITOR_PARAMS, POSE_APP_PARAMS)

}  // namespace pose

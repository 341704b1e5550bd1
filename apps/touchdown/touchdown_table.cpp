#include "touchdown_table.hpp"

#include <cstdio>
#include <iterator>

namespace touchdown {

namespace {
// A persistence longer than the jerk window cannot hide a spike; shorter than it, the
// candidate could fire on the jerk window alone.
bool rule_persist(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_int("persistence") >= 2) return true;
  std::snprintf(msg, cap, "persistence must be >= 2 samples (one-sample spikes must never fire)");
  return false;
}

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(TOUCHDOWN_DETECTOR_PARAMS) FSW_PARAM_DESCS(TOUCHDOWN_APP_PARAMS)};
const fsw::CrossRule kRules[] = {{"persistence_min", "persistence >= 2", rule_persist}};
}  // namespace

const fsw::TableSchema kTouchdownTableSchema = {
    "touchdown", "touchdown.toml", "Accelerometer touchdown detector and motor cut", kParams,
    std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kWhenDisarmed};

FSW_PARAM_READER2(TouchdownParams, TOUCHDOWN_DETECTOR_PARAMS, TOUCHDOWN_APP_PARAMS)

}  // namespace touchdown

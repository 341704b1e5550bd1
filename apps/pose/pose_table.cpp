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

const fsw::ParamDesc kParams[] = {
    {"stale_timeout_us", fsw::ParamType::kInt, "us", 5000, 1000000, true, "no accepted sample for this long: state stale"},
    {"max_speed_mps", fsw::ParamType::kFloat, "m/s", 0.5, 30, true, "fastest plausible vehicle speed (jump gate)"},
    {"jump_margin_m", fsw::ParamType::kFloat, "m", 0.001, 1.0, true, "position step allowed on top of speed * dt"},
    {"max_rate_radps", fsw::ParamType::kFloat, "rad/s", 0.5, 50, true, "fastest plausible attitude rate (jump gate)"},
    {"jump_margin_rad", fsw::ParamType::kFloat, "rad", 0.001, 1.0, true, "attitude step allowed on top of rate * dt"},
    {"reacquire_count", fsw::ParamType::kInt, "", 0, 100, true, "consecutive consistent rejected samples before re-seeding (0 = never)"},
    {"velocity_tau_s", fsw::ParamType::kFloat, "s", 0.0, 1.0, true, "time constant of the differenced-velocity filter"},
    {"quat_norm_tol", fsw::ParamType::kFloat, "", 0.001, 0.5, true, "allowed | |q| - 1 | before a sample is invalid"},
    {"hk_period_us", fsw::ParamType::kInt, "us", 100000, 10000000, false, "housekeeping period", 1000000},
};
const fsw::CrossRule kRules[] = {{"stale_covers_two_samples", "stale_timeout_us >= 20 ms", rule_stale}};
}  // namespace

const fsw::TableSchema kPoseTableSchema = {"pose", "pose.toml", "Vehicle state from the pose source: staleness and jump gates",
                                           kParams, std::size(kParams), kRules,
                                           std::size(kRules)};

PoseParams read_params(const fsw::TableImage& t) {
  PoseParams p;
  p.monitor.stale_timeout_us = static_cast<std::uint64_t>(t.get_int("stale_timeout_us", 50000));
  p.monitor.max_speed_mps = t.get_float("max_speed_mps", 6.0);
  p.monitor.jump_margin_m = t.get_float("jump_margin_m", 0.05);
  p.monitor.max_rate_radps = t.get_float("max_rate_radps", 10.0);
  p.monitor.jump_margin_rad = t.get_float("jump_margin_rad", 0.1);
  p.monitor.reacquire_count = static_cast<std::uint32_t>(t.get_int("reacquire_count", 5));
  p.monitor.velocity_tau_s = t.get_float("velocity_tau_s", 0.03);
  p.monitor.quat_norm_tol = t.get_float("quat_norm_tol", 0.05);
  p.hk_period_us = static_cast<std::uint64_t>(t.get_int("hk_period_us", 1000000));
  return p;
}

}  // namespace pose

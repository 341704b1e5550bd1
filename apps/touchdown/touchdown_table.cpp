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

using P = fsw::ParamType;
const fsw::ParamDesc kParams[] = {
    {"impulse_mps2", P::kFloat, "m/s^2", 1, 50, true, "rise of filtered body-z specific force above baseline"},
    {"jerk_mps3", P::kFloat, "m/s^3", 100, 20000, true, "rise rate that opens a candidate (above thrust's reach)"},
    {"jerk_window", P::kInt, "samples", 1, 8, true, "samples over which the rise rate is measured"},
    {"persistence", P::kInt, "samples", 1, 20, true, "samples the rise must hold"},
    {"baseline_tau_s", P::kFloat, "s", 0.01, 2, true, "baseline filter time constant"},
    {"min_armed_samples", P::kInt, "samples", 0, 1000, true, "samples after arming before it may fire"},
    {"max_dt_s", P::kFloat, "s", 0.001, 0.5, true, "longer sample gap restarts the filters"},
    {"imu_silent_cycles", P::kInt, "", 1, 1000, true, "armed cycles with no IMU sample before an event"},
    {"hk_period_us", P::kInt, "us", 100000, 10000000, false, "housekeeping period", 1000000},
};
const fsw::CrossRule kRules[] = {{"persistence_min", "persistence >= 2", rule_persist}};
}  // namespace

const fsw::TableSchema kTouchdownTableSchema = {
    "touchdown", "touchdown.toml", "Accelerometer touchdown detector and motor cut", kParams,
    std::size(kParams), kRules, std::size(kRules)};

TouchdownParams read_params(const fsw::TableImage& t) {
  TouchdownParams p;
  p.detector.impulse_mps2 = t.get_float("impulse_mps2");
  p.detector.jerk_mps3 = t.get_float("jerk_mps3");
  p.detector.jerk_window = static_cast<std::uint32_t>(t.get_int("jerk_window"));
  p.detector.persistence = static_cast<std::uint32_t>(t.get_int("persistence"));
  p.detector.baseline_tau_s = t.get_float("baseline_tau_s");
  p.detector.min_armed_samples = static_cast<std::uint32_t>(t.get_int("min_armed_samples"));
  p.detector.max_dt_s = t.get_float("max_dt_s");
  p.imu_silent_cycles = static_cast<std::uint32_t>(t.get_int("imu_silent_cycles"));
  p.hk_period_us = static_cast<std::uint64_t>(t.get_int("hk_period_us", 1000000));
  return p;
}

}  // namespace touchdown

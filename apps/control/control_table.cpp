#include "control_table.hpp"

#include <cstdio>
#include <iterator>

namespace control {

namespace {
bool rule_thrust(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const double hover = t.get_float("mass_kg") * t.get_float("gravity_mps2");
  if (t.get_float("thrust_min_n") < hover && t.get_float("thrust_max_n") > 1.3 * hover) return true;
  std::snprintf(msg, cap, "need thrust_min_n < hover (%.2f N) and thrust_max_n > 1.3 x hover", hover);
  return false;
}
bool rule_descent(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_float("max_accel_down_mps2") < t.get_float("gravity_mps2")) return true;
  std::snprintf(msg, cap, "max_accel_down_mps2 must be below g (thrust cannot pull down)");
  return false;
}

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(CONTROL_GAINS_PARAMS) FSW_PARAM_DESCS(CONTROL_APP_PARAMS)};
const fsw::CrossRule kRules[] = {
    {"thrust_range_brackets_hover", "thrust_min_n < hover < thrust_max_n / 1.3", rule_thrust},
    {"descent_below_g", "max_accel_down_mps2 < g", rule_descent},
};
}  // namespace

const fsw::TableSchema kControlTableSchema = {
    "control", "control.toml", "Outer-loop position PID: gains, limits, slew", kParams,
    std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kAnyCycle};

FSW_PARAM_READER2(ControlParams, CONTROL_GAINS_PARAMS, CONTROL_APP_PARAMS)

}  // namespace control

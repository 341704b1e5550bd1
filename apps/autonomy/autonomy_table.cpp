#include "autonomy_table.hpp"

#include <cstdio>
#include <cstring>
#include <iterator>

namespace autonomy {

namespace {
bool rule_mission(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const char* m = t.get_string("mission");
  if (std::strcmp(m, "landing") == 0 || std::strcmp(m, "ingress") == 0) return true;
  std::snprintf(msg, cap, "mission must be \"landing\" or \"ingress\"");
  return false;
}
bool rule_search(const fsw::TableImage& t, char* msg, std::size_t cap) {
  double x[kMaxSearchPoints], y[kMaxSearchPoints], z[kMaxSearchPoints];
  const std::size_t nx = t.get_array("search_x_m", x, kMaxSearchPoints);
  const std::size_t ny = t.get_array("search_y_m", y, kMaxSearchPoints);
  const std::size_t nz = t.get_array("search_z_m", z, kMaxSearchPoints);
  if (nx == ny && ny == nz && nx >= 1) return true;
  std::snprintf(msg, cap, "search_x_m, search_y_m, search_z_m need the same length (>= 1)");
  return false;
}
bool rule_heights(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_float("threshold_height_m") < t.get_float("refine_height_m")) return true;
  std::snprintf(msg, cap, "threshold_height_m must be below refine_height_m");
  return false;
}
bool rule_speeds(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_float("drop_speed_mps") >= t.get_float("v_des_mps")) return true;
  std::snprintf(msg, cap, "drop_speed_mps must be >= v_des_mps");
  return false;
}
bool rule_sigma(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_float("max_sigma_m") >= t.get_float("min_sigma_m")) return true;
  std::snprintf(msg, cap, "max_sigma_m must be >= min_sigma_m");
  return false;
}

// The schema rows come from the one declaration of every key (autonomy_params.hpp).
#define AUTONOMY_PTYPE_F fsw::ParamType::kFloat
#define AUTONOMY_PTYPE_U32 fsw::ParamType::kInt
#define AUTONOMY_PTYPE_U64 fsw::ParamType::kInt
#define AUTONOMY_PTYPE_B fsw::ParamType::kBool
#define AUTONOMY_PTYPE_STR fsw::ParamType::kString
#define AUTONOMY_PTYPE_ARR fsw::ParamType::kFloatArray
#define AUTONOMY_MAXLEN_F 1
#define AUTONOMY_MAXLEN_U32 1
#define AUTONOMY_MAXLEN_U64 1
#define AUTONOMY_MAXLEN_B 1
#define AUTONOMY_MAXLEN_STR 1
#define AUTONOMY_MAXLEN_ARR kMaxSearchPoints
#define AUTONOMY_SCHEMA_ROW(part, kind, key, unit, mn, mx, req, def, desc) \
  {#key, AUTONOMY_PTYPE_##kind, unit, mn, mx, req, desc, static_cast<double>(def), "", 1, AUTONOMY_MAXLEN_##kind},
const fsw::ParamDesc kParams[] = {AUTONOMY_PARAMS(AUTONOMY_SCHEMA_ROW)};
const fsw::CrossRule kRules[] = {
    {"mission_known", "mission is landing or ingress", rule_mission},
    {"search_lengths", "search arrays have equal length", rule_search},
    {"threshold_below_refine", "threshold_height_m < refine_height_m", rule_heights},
    {"drop_faster_than_descent", "drop_speed_mps >= v_des_mps", rule_speeds},
    {"sigma_order", "max_sigma_m >= min_sigma_m", rule_sigma},
};
}  // namespace

const fsw::TableSchema kAutonomyTableSchema = {
    "autonomy", "autonomy.toml", "Mission state machine: search pattern, refinement, approach, timeouts, ingress",
    kParams, std::size(kParams), kRules, std::size(kRules)};

// The typed copy of every scalar row (autonomy_params.hpp); the mission and the search
// pattern are read by hand below.
#define AUTONOMY_READ_F(dst, key) dst.key = t.get_float(#key);
#define AUTONOMY_READ_U32(dst, key) dst.key = static_cast<std::uint32_t>(t.get_int(#key));
#define AUTONOMY_READ_U64(dst, key) dst.key = static_cast<std::uint64_t>(t.get_int(#key));
#define AUTONOMY_READ_B(dst, key) dst.key = t.get_bool(#key);
#define AUTONOMY_READ_STR(dst, key)
#define AUTONOMY_READ_ARR(dst, key)
#define AUTONOMY_READ_ROW(part, kind, key, unit, mn, mx, req, def, desc)                                    \
  AUTONOMY_IN_##part(AUTONOMY_READ_##kind(c.common, key), AUTONOMY_READ_##kind(c.common.refine, key),       \
                     AUTONOMY_READ_##kind(c.landing, key), AUTONOMY_READ_##kind(c.ingress, key),           \
                     AUTONOMY_READ_##kind(out.app, key))

bool read_params(const fsw::TableImage& t, AutonomyParams& out, const char** why) {
  AutonomyConfig& c = out.sm;
  AUTONOMY_PARAMS(AUTONOMY_READ_ROW)
  c.common.mission = std::strcmp(t.get_string("mission"), "ingress") == 0 ? MissionKind::kIngress : MissionKind::kLanding;
  double x[kMaxSearchPoints], y[kMaxSearchPoints], z[kMaxSearchPoints];
  const std::size_t n = t.get_array("search_x_m", x, kMaxSearchPoints);
  t.get_array("search_y_m", y, kMaxSearchPoints);
  t.get_array("search_z_m", z, kMaxSearchPoints);
  c.common.search_count = static_cast<std::uint32_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.common.search_m[i][0] = x[i];
    c.common.search_m[i][1] = y[i];
    c.common.search_m[i][2] = z[i];
  }
  return MissionCore::config_valid(c, why);
}

}  // namespace autonomy

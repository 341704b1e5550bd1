#include "autonomy_table.hpp"

#include <cstdio>
#include <cstring>
#include <iterator>

namespace autonomy {

namespace {
bool check_mission(const AutonomyParams& p, char* msg, std::size_t cap) {
  if (std::strcmp(p.plan.mission, "landing") == 0 || std::strcmp(p.plan.mission, "ingress") == 0) return true;
  std::snprintf(msg, cap, "mission must be \"landing\" or \"ingress\"");
  return false;
}
bool check_search(const AutonomyParams& p, char* msg, std::size_t cap) {
  const std::uint16_t nx = p.plan.search_x_m_count;
  if (nx == p.plan.search_y_m_count && nx == p.plan.search_z_m_count && nx >= 1) return true;
  std::snprintf(msg, cap, "search_x_m, search_y_m, search_z_m need the same length (>= 1)");
  return false;
}
bool check_heights(const AutonomyParams& p, char* msg, std::size_t cap) {
  if (LandingMission::threshold_below_refine(p.sm.landing)) return true;
  std::snprintf(msg, cap, "landing.threshold_height_m must be below landing.refine_height_m");
  return false;
}
bool check_speeds(const AutonomyParams& p, char* msg, std::size_t cap) {
  if (LandingMission::drop_faster_than_descent(p.sm.landing, p.sm.common)) return true;
  std::snprintf(msg, cap, "landing.drop_speed_mps must be >= v_des_mps");
  return false;
}
bool check_sigma(const AutonomyParams& p, char* msg, std::size_t cap) {
  if (p.sm.common.refine.max_sigma_m >= p.sm.common.refine.min_sigma_m) return true;
  std::snprintf(msg, cap, "max_sigma_m must be >= min_sigma_m");
  return false;
}

// The root's keys first, then [landing] and [ingress]: the table's dump and CRC order.
const fsw::ParamDesc kParams[] = {
    FSW_SECTION_DESCS(AUTONOMY_PLAN_PARAMS)     //
    FSW_SECTION_DESCS(AUTONOMY_COMMON_PARAMS)   //
    FSW_SECTION_DESCS(AUTONOMY_REFINE_PARAMS)   //
    FSW_SECTION_DESCS(AUTONOMY_APP_PARAMS)      //
    FSW_SECTION_DESCS(AUTONOMY_LANDING_PARAMS)  //
    FSW_SECTION_DESCS(AUTONOMY_INGRESS_PARAMS)  //
};
const fsw::CrossRule kRules[] = {
    {"mission_known", "mission is landing or ingress", fsw::typed_rule<AutonomyParams, &check_mission>},
    {"search_lengths", "search arrays have equal length", fsw::typed_rule<AutonomyParams, &check_search>},
    {"threshold_below_refine", "landing.threshold_height_m < landing.refine_height_m", fsw::typed_rule<AutonomyParams, &check_heights>},
    {"drop_faster_than_descent", "landing.drop_speed_mps >= v_des_mps", fsw::typed_rule<AutonomyParams, &check_speeds>},
    {"sigma_order", "max_sigma_m >= min_sigma_m", fsw::typed_rule<AutonomyParams, &check_sigma>},
};
}  // namespace

const fsw::TableSchema kAutonomyTableSchema = {
    "autonomy", "autonomy.toml", "Mission state machine: search pattern, refinement, approach, timeouts, ingress",
    kParams, std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kOnGround};

bool read_params(const fsw::TableImage& t, AutonomyParams& out) {
  AutonomyConfig& c = out.sm;
  bool ok = true;
  FSW_SECTION_READ(AUTONOMY_PLAN_PARAMS, out.plan)
  FSW_SECTION_READ(AUTONOMY_COMMON_PARAMS, c.common)
  FSW_SECTION_READ(AUTONOMY_REFINE_PARAMS, c.common.refine)
  FSW_SECTION_READ(AUTONOMY_APP_PARAMS, out.app)
  FSW_SECTION_READ(AUTONOMY_LANDING_PARAMS, c.landing)
  FSW_SECTION_READ(AUTONOMY_INGRESS_PARAMS, c.ingress)
  c.common.mission = std::strcmp(out.plan.mission, "ingress") == 0 ? MissionKind::kIngress : MissionKind::kLanding;
  // The search_lengths rule holds the three arrays to one length.
  const std::uint16_t n = out.plan.search_x_m_count;
  c.common.search_count = n;
  for (std::size_t i = 0; i < n && i < kMaxSearchPoints; ++i) {
    c.common.search_m[i][0] = out.plan.search_x_m[i];
    c.common.search_m[i][1] = out.plan.search_y_m[i];
    c.common.search_m[i][2] = out.plan.search_z_m[i];
  }
  return ok;
}

}  // namespace autonomy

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

using P = fsw::ParamType;
const fsw::ParamDesc kParams[] = {
    {"mission", P::kString, "", 7, 7, true, "landing or ingress"},
    {"takeoff_alt_m", P::kFloat, "m", 0.3, 10, true, "climb above the start position"},
    {"takeoff_timeout_s", P::kFloat, "s", 1, 120, true, "takeoff phase timeout (-> hold)"},
    {"arrive_tol_m", P::kFloat, "m", 0.01, 1, true, "distance to a setpoint that counts as arrived"},
    {"search_x_m", P::kFloatArray, "m", -100, 100, true, "search pattern x (world)", 0, "", 1, kMaxSearchPoints},
    {"search_y_m", P::kFloatArray, "m", -100, 100, true, "search pattern y (world)", 0, "", 1, kMaxSearchPoints},
    {"search_z_m", P::kFloatArray, "m", 0.3, 10, true, "search pattern altitude (world)", 0, "", 1, kMaxSearchPoints},
    {"search_yaw_rad", P::kFloat, "rad", -3.1416, 3.1416, true, "yaw held while landing"},
    {"detection_timeout_s", P::kFloat, "s", 1, 600, true, "no waypoint for this long in detection: no_target"},
    {"n_min", P::kInt, "", 2, 1000, true, "eq. 7: minimum waypoints before the estimate can be stable"},
    {"eps_horz_m", P::kFloat, "m", 0.0001, 1, true, "eq. 8: horizontal change of the mean"},
    {"eps_vert_m", P::kFloat, "m", 0.0001, 1, true, "eq. 9: vertical change of the mean"},
    {"cutoff_m", P::kFloat, "m", 0.01, 5, true, "vantage draws farther than this from the mean are discarded"},
    {"min_sigma_m", P::kFloat, "m", 0, 2, true, "spread floor of the vantage distribution"},
    {"max_sigma_m", P::kFloat, "m", 0, 5, true, "spread cap of the vantage distribution"},
    {"gate_m", P::kFloat, "m", 0.01, 10, true, "waypoint farther than this from the mean is an outlier"},
    {"gate_min_n", P::kInt, "", 1, 100, true, "the outlier gate applies from this many waypoints"},
    {"max_draws", P::kInt, "", 1, 64, true, "bounded rejection sampling of vantage points"},
    {"refine_height_m", P::kFloat, "m", 0.3, 5, true, "landing: vantage height above the estimate"},
    {"refine_dwell_s", P::kFloat, "s", 0, 10, true, "time at a vantage point before the next draw"},
    {"refine_speed_mps", P::kFloat, "m/s", 0, 2, false,
     "landing: setpoint speed along each leg to the next vantage point (0 = jump; fast hops tilt the views)", 0.0},
    {"max_per_vantage", P::kInt, "", 1, 100, true, "waypoints taken per vantage point (decorrelates the mean)"},
    {"max_view_offset_m", P::kFloat, "m", 0, 2, false,
     "landing: refinement ignores waypoints seen from farther aside (0 = off; views from aside cut the top)", 0.0},
    {"landing_max_dv_mps", P::kFloat, "m/s", 0, 1, false,
     "landing: use a waypoint only if the velocity at its two exposures agrees within this (0 = off)", 0.0},
    {"landing_max_speed_mps", P::kFloat, "m/s", 0, 2, false,
     "landing refinement: use a waypoint only if the vehicle's speed at both exposures is within this (0 = off)", 0.0},
    {"median_xy", P::kBool, "", 0, 1, false,
     "landing: final lateral estimate = per-axis median of the accepted waypoints (false: their mean)", 0.0},
    {"seed_ring_radius_m", P::kFloat, "m", 0, 0.5, false,
     "landing: after a vision loss with only the detection seed, fly a ring of this radius around it (0 = off)", 0.0},
    {"align_gear_yaw", P::kBool, "", 0, 1, false, "landing: square the gear to the platform's sides before the drop", 0.0},
    {"gear_yaw_robust", P::kBool, "", 0, 1, false,
     "landing: platform yaw = circular medoid of the views' yaws, refined within 10 deg (false: mean)", 0.0},
    {"yaw_tol_rad", P::kFloat, "rad", 0.005, 0.5, false, "landing: the drop waits for the yaw within this of the squared heading", 0.05},
    {"refinement_timeout_s", P::kFloat, "s", 1, 600, true, "refinement phase timeout (-> abort)"},
    {"vision_loss_timeout_s", P::kFloat, "s", 0.5, 60, true, "no waypoint in refinement: return over the mean, then abort"},
    {"waypoint_max_age_s", P::kFloat, "s", 0.05, 10, true, "older waypoints are ignored"},
    {"rng_seed", P::kInt, "", 0, 2147483647, true, "seed of the vantage-point generator"},
    {"radial_tol_m", P::kFloat, "m", 0.005, 1, true, "descend only within this radial offset of the estimate"},
    {"drop_radial_tol_m", P::kFloat, "m", 0.002, 0.2, false, "fast drop only within this radial offset of the estimate", 0.008},
    {"drop_settle_s", P::kFloat, "s", 0, 10, false, "radial offset held inside drop_radial_tol_m this long before the drop", 0.5},
    {"drop_relax_after_s", P::kFloat, "s", 0, 60, false,
     "at the threshold height this long without the strict drop rule: a gust lull will do (0 = never)", 0.0},
    {"drop_gust_tol_m", P::kFloat, "m", 0.002, 0.2, false,
     "gust lull: present and predicted radial offset within this (mean offset over drop_settle_s within drop_radial_tol_m)", 0.015},
    {"drop_predict_s", P::kFloat, "s", 0, 2, false, "gust lull: the offset is predicted this far ahead (position + velocity x this)", 0.25},
    {"v_des_mps", P::kFloat, "m/s", 0.05, 1, true, "descent rate in approach"},
    {"threshold_height_m", P::kFloat, "m", 0.05, 2, true, "height above the estimate where the fast drop starts"},
    {"drop_speed_mps", P::kFloat, "m/s", 0.05, 5, true, "setpoint speed of the fast final drop"},
    {"drop_below_m", P::kFloat, "m", 0.05, 2, true, "final setpoint below the estimated top"},
    {"approach_timeout_s", P::kFloat, "s", 1, 600, true, "approach phase timeout (-> abort)"},
    {"final_descent_timeout_s", P::kFloat, "s", 0.5, 60, true, "no touchdown in this time: abort (climb)"},
    {"abort_climb_m", P::kFloat, "m", 0, 5, true, "abort climbs this much (at least to safe_alt_m)"},
    {"safe_alt_m", P::kFloat, "m", 0.3, 10, true, "minimum altitude after an abort"},
    {"abort_timeout_s", P::kFloat, "s", 1, 120, true, "abort climb timeout (-> hold where it is)"},
    {"pose_loss_timeout_s", P::kFloat, "s", 0.05, 5, true, "pose invalid this long while airborne: emergency land"},
    {"ingress_yaw_rad", P::kFloat, "rad", -3.1416, 3.1416, true, "ingress: heading with the camera facing the wall"},
    {"wall_standoff_m", P::kFloat, "m", 0.4, 10, true, "ingress: refinement/alignment distance from the wall"},
    {"vehicle_width_m", P::kFloat, "m", 0.05, 3, true, "ingress: vehicle width incl. rotors"},
    {"vehicle_height_m", P::kFloat, "m", 0.05, 3, true, "ingress: vehicle height"},
    {"fit_margin_m", P::kFloat, "m", 0, 1, true, "ingress: clearance required on each side"},
    {"beyond_m", P::kFloat, "m", 0.1, 10, true, "ingress: hold point past the wall plane"},
    {"transit_speed_mps", P::kFloat, "m/s", 0.05, 2, true, "ingress: speed through the opening"},
    {"corridor_tol_m", P::kFloat, "m", 0.005, 0.5, true, "ingress: cross-track error allowed while advancing"},
    {"ingress_timeout_s", P::kFloat, "s", 1, 600, true, "ingress align/transit timeout (-> hold)"},
    {"pass_hold_m", P::kFloat, "m", 0, 1, false,
     "ingress: the transit waits with the vehicle's front this far before the wall plane for a lull (0 = no gate)", 0.05},
    {"pass_tol_frac", P::kFloat, "", 0.05, 1, false,
     "ingress: commit when the present and predicted offset are within this fraction of the measured margin", 0.5},
    {"sweep_min_m", P::kFloat, "m", 0, 2, false, "ingress refinement: least along-wall offset of a vantage point", 0.12},
    {"sweep_max_m", P::kFloat, "m", 0, 2, false, "ingress refinement: largest along-wall offset (opening stays in view)", 0.25},
    {"sweep_speed_mps", P::kFloat, "m/s", 0.05, 2, false, "ingress refinement: setpoint speed along the wall", 0.25},
    {"search_speed_mps", P::kFloat, "m/s", 0, 2, false,
     "ingress detection: setpoint speed along the search line (0 = jump to each search point)", 0.0},
    {"view_tan_half_w", P::kFloat, "", 0.05, 5, false, "ingress: forward camera half image width / fx", 0.48},
    {"view_tan_half_h", P::kFloat, "", 0.05, 5, false, "ingress: forward camera half image height / fy", 0.36},
    {"view_margin_m", P::kFloat, "m", 0, 2, false, "ingress: wall kept in view around the opening", 0.12},
    {"ingress_max_dv_mps", P::kFloat, "m/s", 0, 1, false,
     "ingress: waypoint used only if the velocity at its two exposures agrees within this (0 = off)", 0.0},
    {"ingress_max_range_m", P::kFloat, "m", 0, 50, false,
     "ingress: waypoints farther ahead of the vehicle than this are not on the wall and are dropped (0 = off)", 0.0},
    {"hk_period_us", P::kInt, "us", 100000, 10000000, false, "housekeeping period", 1000000},
};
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

bool read_params(const fsw::TableImage& t, AutonomyParams& out, const char** why) {
  AutonomyConfig& c = out.sm;
  c.mission = std::strcmp(t.get_string("mission"), "ingress") == 0 ? Mission::kIngress : Mission::kLanding;
  c.takeoff_alt_m = t.get_float("takeoff_alt_m");
  c.takeoff_timeout_s = t.get_float("takeoff_timeout_s");
  c.arrive_tol_m = t.get_float("arrive_tol_m");
  double x[kMaxSearchPoints], y[kMaxSearchPoints], z[kMaxSearchPoints];
  const std::size_t n = t.get_array("search_x_m", x, kMaxSearchPoints);
  t.get_array("search_y_m", y, kMaxSearchPoints);
  t.get_array("search_z_m", z, kMaxSearchPoints);
  c.search_count = static_cast<std::uint32_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    c.search_m[i][0] = x[i];
    c.search_m[i][1] = y[i];
    c.search_m[i][2] = z[i];
  }
  c.search_yaw_rad = t.get_float("search_yaw_rad");
  c.detection_timeout_s = t.get_float("detection_timeout_s");
  c.refine.n_min = static_cast<std::uint32_t>(t.get_int("n_min"));
  c.refine.eps_horz_m = t.get_float("eps_horz_m");
  c.refine.eps_vert_m = t.get_float("eps_vert_m");
  c.refine.cutoff_m = t.get_float("cutoff_m");
  c.refine.min_sigma_m = t.get_float("min_sigma_m");
  c.refine.max_sigma_m = t.get_float("max_sigma_m");
  c.refine.gate_m = t.get_float("gate_m");
  c.refine.gate_min_n = static_cast<std::uint32_t>(t.get_int("gate_min_n"));
  c.refine.max_draws = static_cast<std::uint32_t>(t.get_int("max_draws"));
  c.refine_height_m = t.get_float("refine_height_m");
  c.refine_dwell_s = t.get_float("refine_dwell_s");
  c.refine_speed_mps = t.get_float("refine_speed_mps", 0.0);
  c.max_per_vantage = static_cast<std::uint32_t>(t.get_int("max_per_vantage"));
  c.max_view_offset_m = t.get_float("max_view_offset_m", 0.0);
  c.landing_max_dv_mps = t.get_float("landing_max_dv_mps", 0.0);
  c.landing_max_speed_mps = t.get_float("landing_max_speed_mps", 0.0);
  c.median_xy = t.get_bool("median_xy", false);
  c.seed_ring_radius_m = t.get_float("seed_ring_radius_m", 0.0);
  c.align_gear_yaw = t.get_bool("align_gear_yaw", false);
  c.gear_yaw_robust = t.get_bool("gear_yaw_robust", false);
  c.yaw_tol_rad = t.get_float("yaw_tol_rad", 0.05);
  c.refinement_timeout_s = t.get_float("refinement_timeout_s");
  c.vision_loss_timeout_s = t.get_float("vision_loss_timeout_s");
  c.waypoint_max_age_s = t.get_float("waypoint_max_age_s");
  c.rng_seed = static_cast<std::uint64_t>(t.get_int("rng_seed"));
  c.radial_tol_m = t.get_float("radial_tol_m");
  c.drop_radial_tol_m = t.get_float("drop_radial_tol_m", 0.008);
  c.drop_settle_s = t.get_float("drop_settle_s", 0.5);
  c.drop_relax_after_s = t.get_float("drop_relax_after_s", 0.0);
  c.drop_gust_tol_m = t.get_float("drop_gust_tol_m", 0.015);
  c.drop_predict_s = t.get_float("drop_predict_s", 0.25);
  c.v_des_mps = t.get_float("v_des_mps");
  c.threshold_height_m = t.get_float("threshold_height_m");
  c.drop_speed_mps = t.get_float("drop_speed_mps");
  c.drop_below_m = t.get_float("drop_below_m");
  c.approach_timeout_s = t.get_float("approach_timeout_s");
  c.final_descent_timeout_s = t.get_float("final_descent_timeout_s");
  c.abort_climb_m = t.get_float("abort_climb_m");
  c.safe_alt_m = t.get_float("safe_alt_m");
  c.abort_timeout_s = t.get_float("abort_timeout_s");
  c.pose_loss_timeout_s = t.get_float("pose_loss_timeout_s");
  c.ingress_yaw_rad = t.get_float("ingress_yaw_rad");
  c.wall_standoff_m = t.get_float("wall_standoff_m");
  c.vehicle_width_m = t.get_float("vehicle_width_m");
  c.vehicle_height_m = t.get_float("vehicle_height_m");
  c.fit_margin_m = t.get_float("fit_margin_m");
  c.beyond_m = t.get_float("beyond_m");
  c.transit_speed_mps = t.get_float("transit_speed_mps");
  c.corridor_tol_m = t.get_float("corridor_tol_m");
  c.ingress_timeout_s = t.get_float("ingress_timeout_s");
  c.pass_hold_m = t.get_float("pass_hold_m", 0.05);
  c.pass_tol_frac = t.get_float("pass_tol_frac", 0.5);
  c.sweep_min_m = t.get_float("sweep_min_m", 0.12);
  c.sweep_max_m = t.get_float("sweep_max_m", 0.25);
  c.sweep_speed_mps = t.get_float("sweep_speed_mps", 0.25);
  c.search_speed_mps = t.get_float("search_speed_mps", 0.0);
  c.view_tan_half_w = t.get_float("view_tan_half_w", 0.48);
  c.view_tan_half_h = t.get_float("view_tan_half_h", 0.36);
  c.view_margin_m = t.get_float("view_margin_m", 0.12);
  c.ingress_max_dv_mps = t.get_float("ingress_max_dv_mps", 0.0);
  c.ingress_max_range_m = t.get_float("ingress_max_range_m", 0.0);
  out.hk_period_us = static_cast<std::uint64_t>(t.get_int("hk_period_us", 1000000));
  return StateMachine::config_valid(c, why);
}

}  // namespace autonomy

// Autonomy parameters: each key of tables/autonomy.toml is declared once, below, with its
// part (common, refine, landing, ingress, app), type, unit, range, required flag, default and
// description. From this one list come the typed configuration structs (CommonConfig,
// RefineConfig, LandingConfig, IngressConfig), the table schema (autonomy_table.cpp) and so
// docs/tables.md, and the copy of a validated table into the structs (read_params).
//
// The list keeps the order of the table's canonical dump: that dump's CRC-32 is reported in
// AUTONOMY.HK and in the table events, so reordering rows changes every recorded telemetry
// stream without changing what flies. The default is the value a configuration built in code
// has, and the value an optional key takes when the table leaves it out.
//
// Rows of kind STR and ARR (mission, the search pattern) are read by hand in read_params:
// their typed form (MissionKind, search_m[][3]) is not one value per key.
#pragma once

#include <cstdint>

namespace autonomy {

constexpr std::uint32_t kMaxSearchPoints = 16;

// X(part, kind, key, unit, min, max, required, default, description)
//   kind: F double, U32 / U64 unsigned integer, B bool, STR string, ARR float array
// Why the less obvious values are what they are is said at the struct fields' uses (the
// missions' sources) and measured in docs/tuning.md.
#define AUTONOMY_PARAMS(X)                                                                                          \
  X(hand, STR, mission, "", 7, 7, true, 0, "landing or ingress")                                                     \
  X(common, F, takeoff_alt_m, "m", 0.3, 10, true, 1.5, "climb above the start position")                            \
  X(common, F, takeoff_timeout_s, "s", 1, 120, true, 15, "takeoff phase timeout (-> hold)")                         \
  X(common, F, arrive_tol_m, "m", 0.01, 1, true, 0.10, "distance to a setpoint that counts as arrived")             \
  X(hand, ARR, search_x_m, "m", -100, 100, true, 0, "search pattern x (world)")                                     \
  X(hand, ARR, search_y_m, "m", -100, 100, true, 0, "search pattern y (world)")                                     \
  X(hand, ARR, search_z_m, "m", 0.3, 10, true, 0, "search pattern altitude (world)")                                \
  X(landing, F, search_yaw_rad, "rad", -3.1416, 3.1416, true, 0, "yaw held while landing")                          \
  X(common, F, detection_timeout_s, "s", 1, 600, true, 60, "no waypoint for this long in detection: no_target")     \
  X(refine, U32, n_min, "", 2, 1000, true, 10, "eq. 7: minimum waypoints before the estimate can be stable")        \
  X(refine, F, eps_horz_m, "m", 0.0001, 1, true, 0.01, "eq. 8: horizontal change of the mean")                      \
  X(refine, F, eps_vert_m, "m", 0.0001, 1, true, 0.02, "eq. 9: vertical change of the mean")                        \
  X(refine, F, cutoff_m, "m", 0.01, 5, true, 0.5, "vantage draws farther than this from the mean are discarded")    \
  X(refine, F, min_sigma_m, "m", 0, 2, true, 0.15, "spread floor of the vantage distribution")                      \
  X(refine, F, max_sigma_m, "m", 0, 5, true, 0.5, "spread cap of the vantage distribution")                         \
  X(refine, F, gate_m, "m", 0.01, 10, true, 0.5, "waypoint farther than this from the mean is an outlier")          \
  X(refine, U32, gate_min_n, "", 1, 100, true, 3, "the outlier gate applies from this many waypoints")              \
  X(refine, U32, max_draws, "", 1, 64, true, 16, "bounded rejection sampling of vantage points")                    \
  X(landing, F, refine_height_m, "m", 0.3, 5, true, 1.0, "landing: vantage height above the estimate")              \
  X(common, F, refine_dwell_s, "s", 0, 10, true, 1.0, "time at a vantage point before the next draw")               \
  X(landing, F, refine_speed_mps, "m/s", 0, 2, false, 0.0,                                                          \
    "landing: setpoint speed along each leg to the next vantage point (0 = jump; fast hops tilt the views)")        \
  X(common, U32, max_per_vantage, "", 1, 100, true, 3, "waypoints taken per vantage point (decorrelates the mean)") \
  X(landing, F, max_view_offset_m, "m", 0, 2, false, 0.0,                                                           \
    "landing: refinement ignores waypoints seen from farther aside (0 = off; views from aside cut the top)")        \
  X(landing, F, landing_max_dv_mps, "m/s", 0, 1, false, 0.0,                                                        \
    "landing: use a waypoint only if the velocity at its two exposures agrees within this (0 = off)")               \
  X(landing, F, landing_max_speed_mps, "m/s", 0, 2, false, 0.0,                                                     \
    "landing refinement: use a waypoint only if the vehicle's speed at both exposures is within this (0 = off)")    \
  X(landing, B, median_xy, "", 0, 1, false, false,                                                                  \
    "landing: final lateral estimate = per-axis median of the accepted waypoints (false: their mean)")              \
  X(landing, F, seed_ring_radius_m, "m", 0, 0.5, false, 0.0,                                                        \
    "landing: after a vision loss with only the detection seed, fly a ring of this radius around it (0 = off)")     \
  X(landing, B, align_gear_yaw, "", 0, 1, false, false, "landing: square the gear to the platform's sides before the drop") \
  X(landing, B, gear_yaw_robust, "", 0, 1, false, false,                                                            \
    "landing: platform yaw = circular medoid of the views' yaws, refined within 10 deg (false: mean)")              \
  X(landing, F, yaw_tol_rad, "rad", 0.005, 0.5, false, 0.05,                                                        \
    "landing: the drop waits for the yaw within this of the squared heading")                                       \
  X(common, F, refinement_timeout_s, "s", 1, 600, true, 60, "refinement phase timeout (-> abort)")                  \
  X(common, F, vision_loss_timeout_s, "s", 0.5, 60, true, 5, "no waypoint in refinement: return over the mean, then abort") \
  X(common, F, waypoint_max_age_s, "s", 0.05, 10, true, 1.0, "older waypoints are ignored")                         \
  X(common, U64, rng_seed, "", 0, 2147483647, true, 1, "seed of the vantage-point generator")                       \
  X(landing, F, radial_tol_m, "m", 0.005, 1, true, 0.05, "descend only within this radial offset of the estimate")  \
  X(landing, F, drop_radial_tol_m, "m", 0.002, 0.2, false, 0.008,                                                   \
    "fast drop only within this radial offset of the estimate")                                                     \
  X(landing, F, drop_settle_s, "s", 0, 10, false, 0.5,                                                              \
    "radial offset held inside drop_radial_tol_m this long before the drop")                                        \
  X(landing, F, drop_relax_after_s, "s", 0, 60, false, 0.0,                                                         \
    "at the threshold height this long without the strict drop rule: a gust lull will do (0 = never)")              \
  X(landing, F, drop_gust_tol_m, "m", 0.002, 0.2, false, 0.015,                                                     \
    "gust lull: present and predicted radial offset within this (mean offset over drop_settle_s within "           \
    "drop_radial_tol_m)")                                                                                           \
  X(landing, F, drop_predict_s, "s", 0, 2, false, 0.25,                                                             \
    "gust lull: the offset is predicted this far ahead (position + velocity x this)")                               \
  X(common, F, v_des_mps, "m/s", 0.05, 1, true, 0.3, "descent rate in approach")                                    \
  X(landing, F, threshold_height_m, "m", 0.05, 2, true, 0.25, "height above the estimate where the fast drop starts") \
  X(landing, F, drop_speed_mps, "m/s", 0.05, 5, true, 1.5, "setpoint speed of the fast final drop")                 \
  X(landing, F, drop_below_m, "m", 0.05, 2, true, 0.5, "final setpoint below the estimated top")                    \
  X(landing, F, approach_timeout_s, "s", 1, 600, true, 40, "approach phase timeout (-> abort)")                     \
  X(landing, F, final_descent_timeout_s, "s", 0.5, 60, true, 5, "no touchdown in this time: abort (climb)")         \
  X(common, F, abort_climb_m, "m", 0, 5, true, 0.5, "abort climbs this much (at least to safe_alt_m)")              \
  X(common, F, safe_alt_m, "m", 0.3, 10, true, 1.0, "minimum altitude after an abort")                              \
  X(common, F, abort_timeout_s, "s", 1, 120, true, 15, "abort climb timeout (-> hold where it is)")                 \
  X(common, F, pose_loss_timeout_s, "s", 0.05, 5, true, 0.3, "pose invalid this long while airborne: emergency land") \
  X(ingress, F, ingress_yaw_rad, "rad", -3.1416, 3.1416, true, 0, "ingress: heading with the camera facing the wall") \
  X(ingress, F, wall_standoff_m, "m", 0.4, 10, true, 1.5, "ingress: refinement/alignment distance from the wall")   \
  X(ingress, F, vehicle_width_m, "m", 0.05, 3, true, 0.50, "ingress: vehicle width incl. rotors")                   \
  X(ingress, F, vehicle_height_m, "m", 0.05, 3, true, 0.50, "ingress: vehicle height")                              \
  X(ingress, F, fit_margin_m, "m", 0, 1, true, 0.02, "ingress: clearance required on each side")                    \
  X(ingress, F, beyond_m, "m", 0.1, 10, true, 1.0, "ingress: hold point past the wall plane")                       \
  X(ingress, F, transit_speed_mps, "m/s", 0.05, 2, true, 0.4, "ingress: speed through the opening")                 \
  X(ingress, F, corridor_tol_m, "m", 0.005, 0.5, true, 0.05, "ingress: cross-track error allowed while advancing")  \
  X(ingress, F, ingress_timeout_s, "s", 1, 600, true, 40, "ingress align/transit timeout (-> hold)")                \
  X(ingress, F, pass_hold_m, "m", 0, 1, false, 0.05,                                                                \
    "ingress: the transit waits with the vehicle's front this far before the wall plane for a lull (0 = no gate)")  \
  X(ingress, F, pass_tol_frac, "", 0.05, 1, false, 0.5,                                                             \
    "ingress: commit when the present and predicted offset are within this fraction of the measured margin")        \
  X(ingress, F, sweep_min_m, "m", 0, 2, false, 0.12, "ingress refinement: least along-wall offset of a vantage point") \
  X(ingress, F, sweep_max_m, "m", 0, 2, false, 0.25,                                                                \
    "ingress refinement: largest along-wall offset (opening stays in view)")                                        \
  X(ingress, F, sweep_speed_mps, "m/s", 0.05, 2, false, 0.25, "ingress refinement: setpoint speed along the wall")  \
  X(ingress, F, search_speed_mps, "m/s", 0, 2, false, 0.0,                                                          \
    "ingress detection: setpoint speed along the search line (0 = jump to each search point)")                      \
  X(ingress, F, view_tan_half_w, "", 0.05, 5, false, 0.48, "ingress: forward camera half image width / fx")         \
  X(ingress, F, view_tan_half_h, "", 0.05, 5, false, 0.36, "ingress: forward camera half image height / fy")        \
  X(ingress, F, view_margin_m, "m", 0, 2, false, 0.20, "ingress: wall kept in view around the opening")             \
  X(ingress, F, ingress_max_dv_mps, "m/s", 0, 1, false, 0.0,                                                        \
    "ingress: waypoint used only if the velocity at its two exposures agrees within this (0 = off)")                \
  X(ingress, F, ingress_max_range_m, "m", 0, 50, false, 0.0,                                                        \
    "ingress: waypoints farther ahead of the vehicle than this are not on the wall and are dropped (0 = off)")      \
  X(app, U64, hk_period_us, "us", 100000, 10000000, false, 1000000, "housekeeping period")

// C++ type of a row's kind (STR and ARR rows have no struct field).
#define AUTONOMY_CTYPE_F double
#define AUTONOMY_CTYPE_U32 std::uint32_t
#define AUTONOMY_CTYPE_U64 std::uint64_t
#define AUTONOMY_CTYPE_B bool
// Selects a row's field for the struct of one part: AUTONOMY_IN_<part>(common, refine,
// landing, ingress, app) expands to the argument in that part's position.
#define AUTONOMY_IN_common(c, r, l, i, a) c
#define AUTONOMY_IN_refine(c, r, l, i, a) r
#define AUTONOMY_IN_landing(c, r, l, i, a) l
#define AUTONOMY_IN_ingress(c, r, l, i, a) i
#define AUTONOMY_IN_app(c, r, l, i, a) a
#define AUTONOMY_IN_hand(c, r, l, i, a)
#define AUTONOMY_FIELD(kind, key, def) AUTONOMY_CTYPE_##kind key = def;
#define AUTONOMY_COMMON_FIELD(part, kind, key, unit, mn, mx, req, def, desc) \
  AUTONOMY_IN_##part(AUTONOMY_FIELD(kind, key, def), , , , )
#define AUTONOMY_REFINE_FIELD(part, kind, key, unit, mn, mx, req, def, desc) \
  AUTONOMY_IN_##part(, AUTONOMY_FIELD(kind, key, def), , , )
#define AUTONOMY_LANDING_FIELD(part, kind, key, unit, mn, mx, req, def, desc) \
  AUTONOMY_IN_##part(, , AUTONOMY_FIELD(kind, key, def), , )
#define AUTONOMY_INGRESS_FIELD(part, kind, key, unit, mn, mx, req, def, desc) \
  AUTONOMY_IN_##part(, , , AUTONOMY_FIELD(kind, key, def), )
#define AUTONOMY_APP_FIELD(part, kind, key, unit, mn, mx, req, def, desc) \
  AUTONOMY_IN_##part(, , , , AUTONOMY_FIELD(kind, key, def))

enum class MissionKind : std::uint8_t { kLanding = 0, kIngress = 1 };

// Refinement statistics and vantage draws (paper eq. 7-9), shared by both missions.
struct RefineConfig {
  AUTONOMY_PARAMS(AUTONOMY_REFINE_FIELD)
};

// Modes, commands, search pattern, refinement loop, timeouts and safe responses.
struct CommonConfig {
  MissionKind mission = MissionKind::kLanding;
  // Search pattern: world-frame points flown in order (and repeated) until a detection.
  std::uint32_t search_count = 0;
  double search_m[kMaxSearchPoints][3] = {};
  RefineConfig refine;
  AUTONOMY_PARAMS(AUTONOMY_COMMON_FIELD)
};

// Landing on the platform: vantage legs, waypoint gates, final estimate, approach and drop.
struct LandingConfig {
  AUTONOMY_PARAMS(AUTONOMY_LANDING_FIELD)
};

// Flying through the opening: sweep, fit check, alignment and the pass.
struct IngressConfig {
  AUTONOMY_PARAMS(AUTONOMY_INGRESS_FIELD)
  // The opening's centre and size come from the median of each edge's position over the
  // accepted waypoints (left/right along the wall, top/bottom in height, depth along the
  // heading) instead of the mean centre and the median width/height: a view with one edge on
  // the room behind the opening shrinks the box from that side only. Not a table key: false
  // only in the tests of the old rule.
  bool ingress_edge_median = true;
};

struct AutonomyConfig {
  CommonConfig common;
  LandingConfig landing;
  IngressConfig ingress;
};

// App-level keys (the shell's, not the missions').
struct AutonomyAppConfig {
  AUTONOMY_PARAMS(AUTONOMY_APP_FIELD)
};

}  // namespace autonomy

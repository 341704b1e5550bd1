// Autonomy parameters: each key of tables/autonomy.toml is declared once, below, with the
// framework's mechanism (fsw/params.hpp): name, type, unit, range, default, flags and
// description, and the part whose struct holds it (a list in parts, see fsw/params.hpp). From
// this one list come the typed configuration structs (CommonConfig, RefineConfig,
// LandingConfig, IngressConfig, the shell's AutonomyAppConfig and the table's MissionPlanKeys),
// the table schema (autonomy_table.cpp) and so docs/tables.md, and the copy of a validated table
// into the structs (read_params, autonomy_table.cpp).
//
// The list keeps the order of the table's canonical dump: that dump's CRC-32 is reported in
// AUTONOMY.HK and in the table events, so reordering rows changes every recorded telemetry
// stream without changing what flies. The default is the value a configuration built in code
// has, and the value an optional key takes when the table leaves it out.
//
// The plan part (mission, search_x_m/y_m/z_m) is the table's spelling of what the mission core
// holds typed: read_params turns it into CommonConfig::mission and CommonConfig::search_m.
#pragma once

#include <cstdint>

#include "camera_calibration.hpp"
#include "fsw/params.hpp"

namespace autonomy {

constexpr std::uint32_t kMaxSearchPoints = 16;

// part(F)(name, unit, min, max, default, flags, description)                 double
// part(I)(name, type, unit, min, max, default, flags, description)           integer
// part(B)(name, default, flags, description)                                 bool
// part(S)(name, min_len, max_len, "default", flags, description)             string
// part(A)(name, type, unit, min, max, min_len, max_len, (defaults), flags, description)
// Why the less obvious values are what they are is said at the struct fields' uses (the
// missions' sources) and measured in docs/tuning.md.
#define AUTONOMY_PARAMS(F, I, B, S, A, plan, common, refine, landing, ingress, app)                                    \
  plan(S)(mission, 7, 7, "landing", fsw::kRequired, "landing or ingress")                                              \
  common(F)(takeoff_alt_m, "m", 0.3, 10, 1.5, fsw::kRequired, "climb above the start position")                        \
  common(F)(takeoff_timeout_s, "s", 1, 120, 15, fsw::kRequired, "takeoff phase timeout (-> hold)")                     \
  common(F)(arrive_tol_m, "m", 0.01, 1, 0.10, fsw::kRequired, "distance to a setpoint that counts as arrived")         \
  plan(A)(search_x_m, double, "m", -100, 100, 1, kMaxSearchPoints, (), fsw::kRequired, "search pattern x (world)")     \
  plan(A)(search_y_m, double, "m", -100, 100, 1, kMaxSearchPoints, (), fsw::kRequired, "search pattern y (world)")     \
  plan(A)(search_z_m, double, "m", 0.3, 10, 1, kMaxSearchPoints, (), fsw::kRequired,                                   \
      "search pattern altitude (world)")                                                                               \
  landing(F)(search_yaw_rad, "rad", -3.1416, 3.1416, 0, fsw::kRequired, "yaw held while landing")                      \
  common(F)(detection_timeout_s, "s", 1, 600, 60, fsw::kRequired,                                                      \
      "no waypoint for this long in detection: no_target")                                                             \
  common(F)(search_travel_per_frame_m, "m", 0.01, 1, 0.25, fsw::kTunable,                                             \
      "detection: camera travel between two processed vision frames at most (the search speed is this over the "       \
      "measured frame period; keep it within vision's tracker.max_baseline_m so consecutive frames make a pair)")      \
  common(F)(vision_period_assumed_s, "s", 0.03, 5, 0.5, fsw::kTunable,                                                \
      "vision frame period assumed until it is measured from VISION.WAYPOINT exposure times (the slowest vision "     \
      "the mission is flown with)")                                                                                    \
  common(F)(sighting_separation_m, "m", 0, 10, 0.5, fsw::kTunable,                                                   \
      "detection: a sighting (part of a target at the image border) farther than this from every sighting flown "     \
      "to turns the search toward it (0 = sightings ignored)")                                                         \
  landing(F)(landing_search_speed_mps, "m/s", 0, 2, 1.0, fsw::kTunable,                                               \
      "landing detection: setpoint speed cap along the search line (0 = no cap but the travel per frame)")             \
  refine(I)(n_min, std::uint32_t, "", 2, 1000, 10, fsw::kRequired,                                                     \
      "eq. 7: minimum waypoints before the estimate can be stable")                                                    \
  refine(F)(eps_horz_m, "m", 0.0001, 1, 0.01, fsw::kRequired, "eq. 8: horizontal change of the mean")                  \
  refine(F)(eps_vert_m, "m", 0.0001, 1, 0.02, fsw::kRequired, "eq. 9: vertical change of the mean")                    \
  refine(F)(cutoff_m, "m", 0.01, 5, 0.5, fsw::kRequired,                                                               \
      "vantage draws farther than this from the mean are discarded")                                                   \
  refine(F)(min_sigma_m, "m", 0, 2, 0.15, fsw::kRequired, "spread floor of the vantage distribution")                  \
  refine(F)(max_sigma_m, "m", 0, 5, 0.5, fsw::kRequired, "spread cap of the vantage distribution")                     \
  refine(F)(gate_m, "m", 0.01, 10, 0.5, fsw::kRequired, "waypoint farther than this from the mean is an outlier")      \
  refine(I)(gate_min_n, std::uint32_t, "", 1, 100, 3, fsw::kRequired,                                                  \
      "the outlier gate applies from this many waypoints")                                                             \
  refine(I)(max_draws, std::uint32_t, "", 1, 64, 16, fsw::kRequired, "bounded rejection sampling of vantage points")   \
  landing(F)(refine_height_m, "m", 0.3, 5, 1.0, fsw::kRequired, "landing: vantage height above the estimate")          \
  common(F)(refine_dwell_s, "s", 0, 10, 1.0, fsw::kRequired, "time at a vantage point before the next draw")           \
  landing(F)(refine_speed_mps, "m/s", 0, 2, 0.0, fsw::kTunable,                                                        \
      "landing: setpoint speed along each leg to the next vantage point (0 = jump; fast hops tilt the views)")         \
  common(I)(max_per_vantage, std::uint32_t, "", 1, 100, 3, fsw::kRequired,                                             \
      "waypoints taken per vantage point (decorrelates the mean)")                                                     \
  common(F)(vantage_sample_spacing_s, "s", 0, 10, 0.0, fsw::kTunable,                                                 \
      "refinement: waypoints taken from one vantage leg at least this far apart in exposure time (frames closer "     \
      "share their error whatever the vision rate; 0 = consecutive frames)")                                          \
  landing(F)(max_view_offset_m, "m", 0, 2, 0.0, fsw::kTunable,                                                         \
      "landing: refinement ignores waypoints seen from farther aside (0 = off; views from aside cut the top)")         \
  landing(F)(landing_max_dv_mps, "m/s", 0, 1, 0.0, fsw::kTunable,                                                      \
      "landing: use a waypoint only if the velocity at its two exposures agrees within this (0 = off)")                \
  landing(F)(landing_max_speed_mps, "m/s", 0, 2, 0.0, fsw::kTunable,                                                   \
      "landing refinement: use a waypoint only if the vehicle's speed at both exposures is within this (0 = off)")     \
  landing(B)(median_xy, false, fsw::kTunable,                                                                          \
      "landing: final lateral estimate = per-axis median of the accepted waypoints (false: their mean)")               \
  landing(F)(seed_ring_radius_m, "m", 0, 0.5, 0.0, fsw::kTunable,                                                      \
      "landing: after a vision loss with only the detection seed, fly a ring of this radius around it (0 = off)")      \
  landing(B)(align_gear_yaw, false, fsw::kTunable,                                                                     \
      "landing: square the gear to the platform's sides before the drop")                                              \
  landing(B)(gear_yaw_robust, false, fsw::kTunable,                                                                    \
      "landing: platform yaw = circular medoid of the views' yaws, refined within 10 deg (false: mean)")               \
  landing(F)(yaw_tol_rad, "rad", 0.005, 0.5, 0.05, fsw::kTunable,                                                      \
      "landing: the drop waits for the yaw within this of the squared heading")                                        \
  common(F)(refinement_timeout_s, "s", 1, 600, 60, fsw::kRequired, "refinement phase timeout (-> abort)")              \
  common(F)(vision_loss_timeout_s, "s", 0.5, 60, 5, fsw::kRequired,                                                    \
      "no waypoint in refinement: return over the mean, then abort")                                                   \
  common(F)(waypoint_max_age_s, "s", 0.05, 10, 1.0, fsw::kRequired, "older waypoints are ignored")                     \
  common(I)(rng_seed, std::uint64_t, "", 0, 2147483647, 1, fsw::kRequired, "seed of the vantage-point generator")      \
  landing(F)(radial_tol_m, "m", 0.005, 1, 0.05, fsw::kRequired,                                                        \
      "descend only within this radial offset of the estimate")                                                        \
  landing(F)(drop_radial_tol_m, "m", 0.002, 0.2, 0.008, fsw::kTunable,                                                 \
      "fast drop only within this radial offset of the estimate")                                                      \
  landing(F)(drop_settle_s, "s", 0, 10, 0.5, fsw::kTunable,                                                            \
      "radial offset held inside drop_radial_tol_m this long before the drop")                                         \
  landing(F)(drop_relax_after_s, "s", 0, 60, 0.0, fsw::kTunable,                                                       \
      "at the threshold height this long without the strict drop rule: a gust lull will do (0 = never)")               \
  landing(F)(drop_gust_tol_m, "m", 0.002, 0.2, 0.015, fsw::kTunable,                                                   \
      "gust lull: present and predicted radial offset within this (mean offset over drop_settle_s within "             \
      "drop_radial_tol_m)")                                                                                            \
  landing(F)(drop_predict_s, "s", 0, 2, 0.25, fsw::kTunable,                                                           \
      "gust lull: the offset is predicted this far ahead (position + velocity x this)")                                \
  common(F)(v_des_mps, "m/s", 0.05, 1, 0.3, fsw::kRequired, "descent rate in approach")                                \
  landing(F)(threshold_height_m, "m", 0.05, 2, 0.25, fsw::kRequired,                                                   \
      "height above the estimate where the fast drop starts")                                                          \
  landing(F)(drop_speed_mps, "m/s", 0.05, 5, 1.5, fsw::kRequired, "setpoint speed of the fast final drop")             \
  landing(F)(drop_below_m, "m", 0.05, 2, 0.5, fsw::kRequired, "final setpoint below the estimated top")                \
  landing(F)(approach_timeout_s, "s", 1, 600, 40, fsw::kRequired, "approach phase timeout (-> abort)")                 \
  landing(F)(final_descent_timeout_s, "s", 0.5, 60, 5, fsw::kRequired, "no touchdown in this time: abort (climb)")     \
  common(F)(abort_climb_m, "m", 0, 5, 0.5, fsw::kRequired, "abort climbs this much (at least to safe_alt_m)")          \
  common(F)(safe_alt_m, "m", 0.3, 10, 1.0, fsw::kRequired, "minimum altitude after an abort")                          \
  common(F)(abort_timeout_s, "s", 1, 120, 15, fsw::kRequired, "abort climb timeout (-> hold where it is)")             \
  common(F)(pose_loss_timeout_s, "s", 0.05, 5, 0.3, fsw::kRequired,                                                    \
      "pose invalid this long while airborne: emergency land")                                                         \
  ingress(F)(ingress_yaw_rad, "rad", -3.1416, 3.1416, 0, fsw::kRequired,                                               \
      "ingress: heading with the camera facing the wall")                                                              \
  ingress(F)(wall_standoff_m, "m", 0.4, 10, 1.5, fsw::kRequired,                                                       \
      "ingress: refinement/alignment distance from the wall")                                                          \
  ingress(F)(vehicle_width_m, "m", 0.05, 3, 0.50, fsw::kRequired, "ingress: vehicle width incl. rotors")               \
  ingress(F)(vehicle_height_m, "m", 0.05, 3, 0.50, fsw::kRequired, "ingress: vehicle height")                          \
  ingress(F)(fit_margin_m, "m", 0, 1, 0.02, fsw::kRequired, "ingress: clearance required on each side")                \
  ingress(F)(beyond_m, "m", 0.1, 10, 1.0, fsw::kRequired, "ingress: hold point past the wall plane")                   \
  ingress(F)(transit_speed_mps, "m/s", 0.05, 2, 0.4, fsw::kRequired, "ingress: speed through the opening")             \
  ingress(F)(corridor_tol_m, "m", 0.005, 0.5, 0.05, fsw::kRequired,                                                    \
      "ingress: cross-track error allowed while advancing")                                                            \
  ingress(F)(ingress_timeout_s, "s", 1, 600, 40, fsw::kRequired, "ingress align/transit timeout (-> hold)")            \
  ingress(F)(pass_hold_m, "m", 0, 1, 0.05, fsw::kTunable,                                                              \
      "ingress: the transit waits with the vehicle's front this far before the wall plane for a lull (0 = no gate)")   \
  ingress(F)(pass_tol_frac, "", 0.05, 1, 0.5, fsw::kTunable,                                                           \
      "ingress: commit when the present and predicted offset are within this fraction of the measured margin")         \
  ingress(F)(sweep_min_m, "m", 0, 2, 0.12, fsw::kTunable,                                                              \
      "ingress refinement: least along-wall offset of a vantage point")                                                \
  ingress(F)(sweep_max_m, "m", 0, 2, 0.25, fsw::kTunable,                                                              \
      "ingress refinement: largest along-wall offset (opening stays in view)")                                         \
  ingress(F)(sweep_speed_mps, "m/s", 0.05, 2, 0.25, fsw::kTunable,                                                     \
      "ingress refinement: setpoint speed along the wall")                                                             \
  ingress(F)(search_speed_mps, "m/s", 0, 2, 0.0, fsw::kTunable,                                                        \
      "ingress detection: setpoint speed along the search line (0 = jump to each search point)")                       \
  ingress(F)(view_margin_m, "m", 0, 2, 0.20, fsw::kTunable, "ingress: wall kept in view around the opening")           \
  ingress(F)(ingress_max_dv_mps, "m/s", 0, 1, 0.0, fsw::kTunable,                                                      \
      "ingress: waypoint used only if the velocity at its two exposures agrees within this (0 = off)")                 \
  ingress(F)(ingress_max_range_m, "m", 0, 50, 0.0, fsw::kTunable,                                                      \
      "ingress: waypoints farther ahead of the vehicle than this are not on the wall and are dropped (0 = off)")       \
  app(I)(hk_period_us, std::uint64_t, "us", 100000, 10000000, 1000000, fsw::kTunable, "housekeeping period")

// The part selectors of one struct (FSW_PARAM_KEEP the part's rows, FSW_PARAM_DROP the others),
// in the order plan, common, refine, landing, ingress, app.
#define AUTONOMY_PART_PLAN FSW_PARAM_KEEP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP
#define AUTONOMY_PART_COMMON FSW_PARAM_DROP, FSW_PARAM_KEEP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP
#define AUTONOMY_PART_REFINE FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_KEEP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP
#define AUTONOMY_PART_LANDING FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_KEEP, FSW_PARAM_DROP, FSW_PARAM_DROP
#define AUTONOMY_PART_INGRESS FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_KEEP, FSW_PARAM_DROP
#define AUTONOMY_PART_APP FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_DROP, FSW_PARAM_KEEP
#define AUTONOMY_PART_ALL FSW_PARAM_KEEP, FSW_PARAM_KEEP, FSW_PARAM_KEEP, FSW_PARAM_KEEP, FSW_PARAM_KEEP, FSW_PARAM_KEEP

enum class MissionKind : std::uint8_t { kLanding = 0, kIngress = 1 };

// The table's mission name and search pattern as written (read_params types them).
struct MissionPlanKeys {
  FSW_PARAM_FIELDS_OF(AUTONOMY_PARAMS, AUTONOMY_PART_PLAN)
};

// Refinement statistics and vantage draws (paper eq. 7-9), shared by both missions.
struct RefineConfig {
  FSW_PARAM_FIELDS_OF(AUTONOMY_PARAMS, AUTONOMY_PART_REFINE)
};

// Modes, commands, search pattern, refinement loop, timeouts and safe responses.
struct CommonConfig {
  MissionKind mission = MissionKind::kLanding;
  // Search pattern: world-frame points flown in order (and repeated) until a detection.
  std::uint32_t search_count = 0;
  double search_m[kMaxSearchPoints][3] = {};
  RefineConfig refine;
  FSW_PARAM_FIELDS_OF(AUTONOMY_PARAMS, AUTONOMY_PART_COMMON)
};

// Landing on the platform: vantage legs, waypoint gates, final estimate, approach and drop.
struct LandingConfig {
  FSW_PARAM_FIELDS_OF(AUTONOMY_PARAMS, AUTONOMY_PART_LANDING)
};

// Flying through the opening: sweep, fit check, alignment and the pass.
struct IngressConfig {
  FSW_PARAM_FIELDS_OF(AUTONOMY_PARAMS, AUTONOMY_PART_INGRESS)
  // The opening's centre and size come from the median of each edge's position over the
  // accepted waypoints (left/right along the wall, top/bottom in height, depth along the
  // heading) instead of the mean centre and the median width/height: a view with one edge on
  // the room behind the opening shrinks the box from that side only. Not a table key: false
  // only in the tests of the old rule.
  bool ingress_edge_median = true;
  // The camera's field of view, half image size over focal length (CameraView), from the
  // camera calibration (tables/camera.toml) at start-up. Not a table key; defaults: the
  // calibration's declared ones.
  double view_tan_half_w = camera_view(camera::Params{}).tan_half_w;
  double view_tan_half_h = camera_view(camera::Params{}).tan_half_h;
};

struct AutonomyConfig {
  CommonConfig common;
  LandingConfig landing;
  IngressConfig ingress;
};

// App-level keys (the shell's, not the missions').
struct AutonomyAppConfig {
  FSW_PARAM_FIELDS_OF(AUTONOMY_PARAMS, AUTONOMY_PART_APP)
};

}  // namespace autonomy

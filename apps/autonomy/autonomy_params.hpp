// Autonomy parameters: each key of tables/autonomy.toml is declared once, below, in the
// framework's sectioned form (fsw/params.hpp, "A table in sections"): section, name, type,
// unit, range, default, flags and description. The keys the mission core and both missions
// use sit at the file's root (section `top`); the landing mission's in [landing] (keys
// "landing.refine_height_m"), the ingress mission's in [ingress]. From these lists come the
// typed configuration structs (CommonConfig, RefineConfig, LandingConfig, IngressConfig, the
// shell's AutonomyAppConfig and the table's MissionPlanKeys), the table schema
// (autonomy_table.cpp) and so docs/tables.md, and the copy of a validated table into the
// structs (read_params, autonomy_table.cpp).
//
// The lists' order in the schema is the order of the table's canonical dump: that dump's
// CRC-32 is reported in AUTONOMY.HK and in the table events, so reordering rows changes every
// recorded telemetry stream without changing what flies. Append new keys to their section.
// The default is the value a configuration built in code has, and the value an optional key
// takes when the table leaves it out.
//
// The plan list (mission, search_x_m/y_m/z_m) is the table's spelling of what the mission core
// holds typed: read_params turns it into CommonConfig::mission and CommonConfig::search_m.
#pragma once

#include <cstdint>

#include "camera_calibration.hpp"
#include "fsw/params.hpp"

namespace autonomy {

constexpr std::uint32_t kMaxSearchPoints = 16;

// F(sec, name, unit, min, max, default, flags, description)                 double
// I(sec, name, type, unit, min, max, default, flags, description)           integer
// B(sec, name, default, flags, description)                                 bool
// S(sec, name, min_len, max_len, "default", flags, description)             string
// A(sec, name, type, unit, min, max, min_len, max_len, (defaults), flags, description)
// Why the less obvious values are what they are is said at the struct fields' uses (the
// missions' sources) and measured in docs/tuning.md.
#define FSW_PARAM_KEY_landing(name) landing.name
#define FSW_PARAM_KEY_ingress(name) ingress.name

// The mission and its search pattern (the file's root).
#define AUTONOMY_PLAN_PARAMS(F, I, B, S, A, E)                                                                    \
  S(top, mission, 7, 7, "landing", fsw::kRequired, "landing or ingress")                                          \
  A(top, search_x_m, double, "m", -100, 100, 1, kMaxSearchPoints, (), fsw::kRequired, "search pattern x (world)") \
  A(top, search_y_m, double, "m", -100, 100, 1, kMaxSearchPoints, (), fsw::kRequired, "search pattern y (world)") \
  A(top, search_z_m, double, "m", 0.3, 10, 1, kMaxSearchPoints, (), fsw::kRequired,                               \
      "search pattern altitude (world)")

// The mission core: take-off, search, the refinement loop, timeouts, safe responses (root).
#define AUTONOMY_COMMON_PARAMS(F, I, B, S, A, E)                                                                  \
  F(top, takeoff_alt_m, "m", 0.3, 10, 1.5, fsw::kRequired, "climb above the start position")                      \
  F(top, takeoff_timeout_s, "s", 1, 120, 15, fsw::kRequired, "takeoff phase timeout (-> hold)")                   \
  F(top, arrive_tol_m, "m", 0.01, 1, 0.10, fsw::kRequired, "distance to a setpoint that counts as arrived")       \
  F(top, detection_timeout_s, "s", 1, 600, 60, fsw::kRequired,                                                    \
      "no waypoint for this long in detection: no_target")                                                        \
  F(top, search_travel_per_frame_m, "m", 0.01, 1, 0.25, fsw::kTunable,                                            \
      "detection: camera travel between two processed vision frames at most (the search speed is this over the "  \
      "measured frame period; keep it within vision's tracker.max_baseline_m so consecutive frames make a pair)") \
  F(top, vision_period_assumed_s, "s", 0.03, 5, 0.5, fsw::kTunable,                                               \
      "vision frame period assumed until it is measured from VISION.WAYPOINT exposure times (the slowest vision " \
      "the mission is flown with)")                                                                               \
  F(top, sighting_separation_m, "m", 0, 10, 0.5, fsw::kTunable,                                                   \
      "detection: a sighting (part of a target at the image border) farther than this from every sighting flown " \
      "to turns the search toward it (0 = sightings ignored)")                                                    \
  F(top, refine_dwell_s, "s", 0, 10, 1.0, fsw::kRequired, "time at a vantage point before the next draw")         \
  I(top, max_per_vantage, std::uint32_t, "", 1, 100, 3, fsw::kRequired,                                           \
      "waypoints taken per vantage point (decorrelates the mean)")                                                \
  F(top, vantage_sample_spacing_s, "s", 0, 10, 0.0, fsw::kTunable,                                                \
      "refinement: waypoints taken from one vantage leg at least this far apart in exposure time (frames closer " \
      "share their error whatever the vision rate; 0 = consecutive frames)")                                      \
  F(top, refinement_timeout_s, "s", 1, 600, 60, fsw::kRequired, "refinement phase timeout (-> abort)")            \
  F(top, vision_loss_timeout_s, "s", 0.5, 60, 5, fsw::kRequired,                                                  \
      "no waypoint in refinement: return over the mean, then abort")                                              \
  F(top, waypoint_max_age_s, "s", 0.05, 10, 1.0, fsw::kRequired, "older waypoints are ignored")                   \
  I(top, rng_seed, std::uint64_t, "", 0, 2147483647, 1, fsw::kRequired, "seed of the vantage-point generator")    \
  F(top, v_des_mps, "m/s", 0.05, 1, 0.3, fsw::kRequired, "descent rate in approach")                              \
  F(top, abort_climb_m, "m", 0, 5, 0.5, fsw::kRequired, "abort climbs this much (at least to safe_alt_m)")        \
  F(top, safe_alt_m, "m", 0.3, 10, 1.0, fsw::kRequired, "minimum altitude after an abort")                        \
  F(top, abort_timeout_s, "s", 1, 120, 15, fsw::kRequired, "abort climb timeout (-> hold where it is)")           \
  F(top, pose_loss_timeout_s, "s", 0.05, 5, 0.3, fsw::kRequired,                                                  \
      "pose invalid this long while airborne: emergency land")

// Refinement statistics and vantage draws, paper eq. 7-9, used by both missions (root).
#define AUTONOMY_REFINE_PARAMS(F, I, B, S, A, E)                                                                  \
  I(top, n_min, std::uint32_t, "", 2, 1000, 10, fsw::kRequired,                                                   \
      "eq. 7: minimum waypoints before the estimate can be stable")                                               \
  F(top, eps_horz_m, "m", 0.0001, 1, 0.01, fsw::kRequired, "eq. 8: horizontal change of the mean")                \
  F(top, eps_vert_m, "m", 0.0001, 1, 0.02, fsw::kRequired, "eq. 9: vertical change of the mean")                  \
  F(top, cutoff_m, "m", 0.01, 5, 0.5, fsw::kRequired,                                                             \
      "vantage draws farther than this from the mean are discarded")                                              \
  F(top, min_sigma_m, "m", 0, 2, 0.15, fsw::kRequired, "spread floor of the vantage distribution")                \
  F(top, max_sigma_m, "m", 0, 5, 0.5, fsw::kRequired, "spread cap of the vantage distribution")                   \
  F(top, gate_m, "m", 0.01, 10, 0.5, fsw::kRequired, "waypoint farther than this from the mean is an outlier")    \
  I(top, gate_min_n, std::uint32_t, "", 1, 100, 3, fsw::kRequired,                                                \
      "the outlier gate applies from this many waypoints")                                                        \
  I(top, max_draws, std::uint32_t, "", 1, 64, 16, fsw::kRequired, "bounded rejection sampling of vantage points")

// The shell's own keys (root).
#define AUTONOMY_APP_PARAMS(F, I, B, S, A, E)                                                                \
  I(top, hk_period_us, std::uint64_t, "us", 100000, 10000000, 1000000, fsw::kTunable, "housekeeping period")

// [landing]: vantage legs, waypoint gates, the final estimate, approach and drop.
#define AUTONOMY_LANDING_PARAMS(F, I, B, S, A, E)                                                                  \
  F(landing, search_yaw_rad, "rad", -3.1416, 3.1416, 0, fsw::kRequired, "yaw held while landing")                  \
  F(landing, landing_search_speed_mps, "m/s", 0, 2, 1.0, fsw::kTunable,                                            \
      "landing detection: setpoint speed cap along the search line (0 = no cap but the travel per frame)")         \
  F(landing, refine_height_m, "m", 0.3, 5, 1.0, fsw::kRequired,                                                   \
      "landing: vantage height above the estimate (with refine_view_fill: the lowest one)")                        \
  F(landing, refine_view_fill, "", 0, 1, 0.0, fsw::kTunable,                                                       \
      "landing: the vantage height puts the top (its measured size, circumscribed circle) seen from "              \
      "max_view_offset_m aside within this fraction of the camera's narrower half view, and climbs when views "    \
      "show the top cut by the frame (0 = refine_height_m always)")                                                \
  F(landing, refine_max_height_m, "m", 0.3, 10, 3.0, fsw::kTunable,                                                \
      "landing: highest vantage above the estimate the derived height and the climbs on cut views go to")          \
  F(landing, refine_speed_mps, "m/s", 0, 2, 0.0, fsw::kTunable,                                                    \
      "landing: setpoint speed along each leg to the next vantage point (0 = jump; fast hops tilt the views)")     \
  F(landing, max_view_offset_m, "m", 0, 2, 0.0, fsw::kTunable,                                                     \
      "landing: refinement ignores waypoints seen from farther aside (0 = off; views from aside cut the top)")     \
  F(landing, landing_max_dv_mps, "m/s", 0, 1, 0.0, fsw::kTunable,                                                  \
      "landing: use a waypoint only if the velocity at its two exposures agrees within this (0 = off)")            \
  F(landing, landing_max_speed_mps, "m/s", 0, 2, 0.0, fsw::kTunable,                                               \
      "landing refinement: use a waypoint only if the vehicle's speed at both exposures is within this (0 = off)") \
  B(landing, median_xy, false, fsw::kTunable,                                                                      \
      "landing: final lateral estimate = per-axis median of the accepted waypoints (false: their mean)")           \
  F(landing, seed_ring_radius_m, "m", 0, 0.5, 0.0, fsw::kTunable,                                                  \
      "landing: after a vision loss with only the detection seed, fly a ring of this radius around it (0 = off)")  \
  B(landing, align_gear_yaw, false, fsw::kTunable,                                                                 \
      "landing: square the gear to the platform's sides before the drop")                                          \
  B(landing, gear_yaw_robust, false, fsw::kTunable,                                                                \
      "landing: platform yaw = circular medoid of the views' yaws, refined within 10 deg (false: mean)")           \
  F(landing, yaw_tol_rad, "rad", 0.005, 0.5, 0.05, fsw::kTunable,                                                  \
      "landing: the drop waits for the yaw within this of the squared heading")                                    \
  F(landing, radial_tol_m, "m", 0.005, 1, 0.05, fsw::kRequired,                                                    \
      "descend only within this radial offset of the estimate")                                                    \
  F(landing, drop_radial_tol_m, "m", 0.002, 0.2, 0.008, fsw::kTunable,                                             \
      "fast drop only within this radial offset of the estimate")                                                  \
  F(landing, drop_settle_s, "s", 0, 10, 0.5, fsw::kTunable,                                                        \
      "radial offset held inside drop_radial_tol_m this long before the drop")                                     \
  F(landing, drop_relax_after_s, "s", 0, 60, 0.0, fsw::kTunable,                                                   \
      "at the threshold height this long without the strict drop rule: a gust lull will do (0 = never)")           \
  F(landing, drop_gust_tol_m, "m", 0.002, 0.2, 0.015, fsw::kTunable,                                               \
      "gust lull: present and predicted radial offset within this (mean offset over drop_settle_s within "         \
      "drop_radial_tol_m)")                                                                                        \
  F(landing, drop_predict_s, "s", 0, 2, 0.25, fsw::kTunable,                                                       \
      "gust lull: the offset is predicted this far ahead (position + velocity x this)")                            \
  F(landing, threshold_height_m, "m", 0.05, 2, 0.25, fsw::kRequired,                                               \
      "height above the estimate where the fast drop starts")                                                      \
  F(landing, drop_speed_mps, "m/s", 0.05, 5, 1.5, fsw::kRequired, "setpoint speed of the fast final drop")         \
  F(landing, drop_below_m, "m", 0.05, 2, 0.5, fsw::kRequired, "final setpoint below the estimated top")            \
  F(landing, approach_timeout_s, "s", 1, 600, 40, fsw::kRequired, "approach phase timeout (-> abort)")             \
  F(landing, final_descent_timeout_s, "s", 0.5, 60, 5, fsw::kRequired, "no touchdown in this time: abort (climb)") \
  F(landing, max_fragment_bias_m, "m", 0, 0.5, 0.0, fsw::kTunable,                                                 \
      "landing refinement: a view whose footprint may put the aim more than this far off the top's centre (half "  \
      "the shortfall of a side against the size views spread over time agree on) covers only part of the top: "    \
      "not used, and waypoints taken from such views are dropped once the size shows it; on a top wider than the " \
      "gear the limit grows to half the gear's margin to the top's edge (0 = off)")                                 \
  F(landing, gear_width_m, "m", 0.02, 1, 0.15, fsw::kTunable,                                                       \
      "landing: side of the landing gear's square footprint (the margin to the top's edge is measured from it)")    \
  B(landing, choose_target, false, fsw::kTunable,                                                                  \
      "landing detection: fly the whole search pattern once keeping every top seen as a candidate, then fly to "    \
      "the one the gear fits nearest the search pattern's centre; a refused top sends the search on to the next "   \
      "(false: the first waypoint starts refinement)")                                                            \
  F(landing, min_platform_height_m, "m", 0, 2, 0.0, fsw::kTunable,                                                 \
      "landing detection with choose_target: a top lower than this above the floor plane vision fits in the same " \
      "view is floor, not a candidate")                                                                            \
  F(landing, gear_fit_margin_m, "m", 0, 0.2, 0.0, fsw::kTunable,                                                    \
      "landing: at the stable estimate the top must be at least gear_width_m + 2 x this across its shorter side, "  \
      "as its near views agree; else it is refused (with choose_target: the search goes on; 0 = no check)")

// [ingress]: sweep, fit check, alignment and the pass.
#define AUTONOMY_INGRESS_PARAMS(F, I, B, S, A, E)                                                                    \
  F(ingress, ingress_yaw_rad, "rad", -3.1416, 3.1416, 0, fsw::kRequired,                                             \
      "ingress: heading with the camera facing the wall")                                                            \
  F(ingress, wall_standoff_m, "m", 0.4, 10, 1.5, fsw::kRequired,                                                     \
      "ingress: refinement/alignment distance from the wall")                                                        \
  F(ingress, vehicle_width_m, "m", 0.05, 3, 0.50, fsw::kRequired, "ingress: vehicle width incl. rotors")             \
  F(ingress, vehicle_height_m, "m", 0.05, 3, 0.50, fsw::kRequired, "ingress: vehicle height")                        \
  F(ingress, fit_margin_m, "m", 0, 1, 0.02, fsw::kRequired, "ingress: clearance required on each side")              \
  F(ingress, beyond_m, "m", 0.1, 10, 0.45, fsw::kRequired,                                                           \
      "ingress: hold point past the wall plane (at least the vehicle's half size + 0.05 m: the body clear of it)")   \
  F(ingress, transit_speed_mps, "m/s", 0.05, 2, 0.4, fsw::kRequired, "ingress: speed through the opening")           \
  F(ingress, corridor_tol_m, "m", 0.005, 0.5, 0.05, fsw::kRequired,                                                  \
      "ingress: cross-track error allowed while advancing")                                                          \
  F(ingress, ingress_timeout_s, "s", 1, 600, 40, fsw::kRequired, "ingress align/transit timeout (-> hold)")          \
  F(ingress, pass_hold_m, "m", 0, 1, 0.05, fsw::kTunable,                                                            \
      "ingress: the transit waits with the vehicle's front this far before the wall plane for a lull (0 = no gate)") \
  F(ingress, pass_tol_frac, "", 0.05, 1, 0.5, fsw::kTunable,                                                         \
      "ingress: commit when the present and predicted offset are within this fraction of the measured margin")       \
  F(ingress, sweep_min_m, "m", 0, 2, 0.12, fsw::kTunable,                                                            \
      "ingress refinement: least along-wall offset of a vantage point")                                              \
  F(ingress, sweep_max_m, "m", 0, 2, 0.25, fsw::kTunable,                                                            \
      "ingress refinement: largest along-wall offset (opening stays in view)")                                       \
  F(ingress, sweep_speed_mps, "m/s", 0.05, 2, 0.25, fsw::kTunable,                                                   \
      "ingress refinement: setpoint speed along the wall")                                                           \
  F(ingress, search_speed_mps, "m/s", 0, 2, 0.0, fsw::kTunable,                                                      \
      "ingress detection: setpoint speed along the search line (0 = jump to each search point)")                     \
  F(ingress, view_margin_m, "m", 0, 2, 0.20, fsw::kTunable, "ingress: wall kept in view around the opening")         \
  F(ingress, ingress_max_dv_mps, "m/s", 0, 1, 0.0, fsw::kTunable,                                                    \
      "ingress: waypoint used only if the velocity at its two exposures agrees within this (0 = off)")               \
  F(ingress, ingress_max_range_m, "m", 0, 50, 0.0, fsw::kTunable,                                                    \
      "ingress: waypoints farther ahead of the vehicle than this are not on the wall and are dropped (0 = off)")

enum class MissionKind : std::uint8_t { kLanding = 0, kIngress = 1 };

// The table's mission name and search pattern as written (read_params types them).
struct MissionPlanKeys {
  FSW_SECTION_FIELDS(AUTONOMY_PLAN_PARAMS)
};

// Refinement statistics and vantage draws (paper eq. 7-9), shared by both missions.
struct RefineConfig {
  FSW_SECTION_FIELDS(AUTONOMY_REFINE_PARAMS)
};

// Modes, commands, search pattern, refinement loop, timeouts and safe responses.
struct CommonConfig {
  MissionKind mission = MissionKind::kLanding;
  // Search pattern: world-frame points flown in order (and repeated) until a detection.
  std::uint32_t search_count = 0;
  double search_m[kMaxSearchPoints][3] = {};
  RefineConfig refine;
  FSW_SECTION_FIELDS(AUTONOMY_COMMON_PARAMS)
};

// Landing on the platform: vantage legs, waypoint gates, final estimate, approach and drop.
struct LandingConfig {
  FSW_SECTION_FIELDS(AUTONOMY_LANDING_PARAMS)
  // The camera's field of view (as IngressConfig's): from tables/camera.toml at start-up.
  double view_tan_half_w = camera_view(camera::Params{}).tan_half_w;
  double view_tan_half_h = camera_view(camera::Params{}).tan_half_h;
};

// Flying through the opening: sweep, fit check, alignment and the pass.
struct IngressConfig {
  FSW_SECTION_FIELDS(AUTONOMY_INGRESS_PARAMS)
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
  FSW_SECTION_FIELDS(AUTONOMY_APP_PARAMS)
};

}  // namespace autonomy

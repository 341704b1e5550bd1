// Result of one software-in-the-loop run: the report JSON and the human summary.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sil {

struct PhaseMark {
  double t_s = 0;
  std::string mode;    // autonomy mode entered
  // Speed diagnostics: wall time and process CPU time (all threads) since the run started
  // (world and flight-software start-up included) when the mode was entered.
  double wall_s = 0;
  double cpu_s = 0;
};

struct TracePoint {
  double t_s = 0;
  double truth_m[3] = {0, 0, 0};
};

struct WaypointMark {
  double t_s = 0;
  double p_m[3] = {0, 0, 0};
  double width_m = 0;   // ingress
  double height_m = 0;
  // The pair it came from (landing accuracy analysis: vehicle state at both exposures).
  double frame_t_s = 0;    // exposure of the current frame, s (sim clock)
  double ref_t_s = 0;      // exposure of the reference frame
  double baseline_m = 0;   // camera-centre separation of the pair
};

struct EstimateMark {
  double t_s = 0;
  double mean_m[3] = {0, 0, 0};
  std::uint32_t n = 0;
  double width_m = 0;
};

// Everything the report, the summary and the campaign plots need.
struct SilReport {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string mission;                 // "landing" or "ingress"
  std::string outcome = "timeout";     // landed_on_target, landed_off_target, crashed, aborted, timeout,
                                       // no_target, passed_through, refused
  std::string autonomy_outcome;        // the state machine's own verdict
  double touchdown_lateral_err_m = -1;
  bool estimate_valid = false;         // refinement produced a final estimate
  double estimate_lateral_err_m = -1;
  double estimate_vertical_err_m = 0;
  double platform_height_est_m = 0;
  double platform_height_true_m = 0;
  double touchdown_detect_latency_s = -1;  // first contact -> motor cut; -1 if no contact or no cut
  bool touchdown_detected = false;
  bool false_touchdown = false;
  std::uint32_t waypoints = 0;             // accepted into the estimate
  std::uint32_t waypoints_received = 0;
  double sim_time_s = 0;
  double wall_time_s = 0;
  double startup_wall_s = 0;           // world init + tables + executive start, part of wall_time_s
  double cpu_time_s = 0;               // process CPU (all threads) over the run
  double start_monotonic_s = 0;        // CLOCK_MONOTONIC at the run's start (to line up a
                                       // `perf record -k mono` profile with the phases)
  std::string telemetry_sha256;
  std::uint64_t telemetry_packets = 0;
  std::uint32_t telemetry_drops = 0;
  double first_contact_s = -1;
  double motor_cut_s = -1;
  double final_estimate_m[3] = {0, 0, 0};
  double target_center_m[3] = {0, 0, 0};
  double touchdown_pos_m[3] = {0, 0, 0};
  // Ingress.
  double opening_width_est_m = 0;
  double opening_width_true_m = 0;
  double opening_height_est_m = 0;
  double opening_height_true_m = 0;
  double opening_center_err_m = -1;
  bool passed_through = false;
  double min_clearance_m = -1;
  bool collided = false;
  // Where the vehicle's centre crossed the target wall's plane (first crossing): offset from
  // the true opening centre along the wall and in height, and the clearance there (distance
  // to the nearest opening edge in the plane - body radius). This is the contact model's own
  // distance at the plane; min_clearance_m takes the in-plane distance anywhere within a
  // radius of the plane and is stricter. -1: never crossed.
  bool wall_crossed = false;
  double wall_crossing_offset_m[2] = {0, 0};
  double wall_crossing_clearance_m = -1;
  // Timeline and traces (campaign plots; not all written to JSON).
  std::vector<PhaseMark> phases;
  std::vector<TracePoint> trajectory;      // truth at 10 Hz
  std::vector<WaypointMark> raw_waypoints;
  std::vector<EstimateMark> estimates;     // after each accepted waypoint
};

bool write_report_json(const SilReport& r, const std::string& path, bool with_traces);
void print_summary(const SilReport& r);

}  // namespace sil

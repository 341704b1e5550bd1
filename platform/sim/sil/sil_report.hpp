// Result of one software-in-the-loop run: the report JSON and the human summary.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "run_scoring.hpp"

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

// The scenario's [[faults]] and the motor cuts, for the fault campaign (docs/safety.md).
struct SafetyRecord {
  std::uint32_t faults_triggered = 0;  // faults that started
  double first_fault_s = 0;            // start of the first (with faults_triggered > 0)
  std::uint32_t armed_cuts = 0;        // motor cuts of an armed vehicle
  double max_cut_clearance_m = 0;      // largest feet clearance at a cut (NaN: no cut)
  bool armed_at_end = false;
  int final_mode = -1;                 // last AUTONOMY.STATUS mode (-1: none arrived)
  bool pose_valid_at_end = false;      // its pose-valid flag
};

// One parameter a campaign drew for the run (campaign --variant envelope): a number, and for a
// choice the name it stands for (a texture kind, a photograph's file name).
struct DrawnValue {
  std::string key;
  double value = 0;
  std::string text;  // empty: the number is the value
};

// Everything the report, the summary and the campaign plots need: the run's score
// (run_scoring.hpp, the same for SIL and the bench) and the run's own record.
struct SilReport : RunScore {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string autonomy_outcome;        // the state machine's own verdict
  std::uint32_t waypoints = 0;             // accepted into the estimate
  std::uint32_t waypoints_received = 0;
  // VISION.WAYPOINT packets by reject reason (vision::to_string names; "none" = valid).
  std::vector<std::pair<std::string, std::uint32_t>> waypoint_reasons;
  double sim_time_s = 0;
  double wall_time_s = 0;
  double startup_wall_s = 0;           // world init + tables + executive start, part of wall_time_s
  double cpu_time_s = 0;               // process CPU (all threads) over the run
  double start_monotonic_s = 0;        // CLOCK_MONOTONIC at the run's start (to line up a
                                       // `perf record -k mono` profile with the phases)
  std::string telemetry_sha256;        // empty: not hashed, telemetry_sha256_reason says why
  std::string telemetry_sha256_reason = "not recorded";
  std::uint64_t telemetry_packets = 0;
  std::uint32_t telemetry_drops = 0;
  // Timeline and traces (campaign plots; not all written to JSON).
  std::vector<PhaseMark> phases;
  std::vector<TracePoint> trajectory;      // truth at 10 Hz
  std::vector<WaypointMark> raw_waypoints;
  std::string raw_waypoints_reason;        // non-empty: the run does not record them (why)
  std::vector<EstimateMark> estimates;     // after each accepted waypoint
  SafetyRecord safety;
  std::vector<DrawnValue> drawn;           // the campaign's draw for the run (empty: none)
};

// Every Measured figure of a score with its report key and the key of its reason (figures
// that share a cause share a reason key). The report, the campaign's per-run files and its
// CSV all walk this one list.
struct MeasuredField {
  const char* key;
  const char* reason_key;
  bool ingress_only;  // written for ingress runs only
  Measured RunScore::*member;
};
std::size_t measured_field_count();
const MeasuredField& measured_field(std::size_t i);

// "12.3 mm" style text of a figure scaled by scale (e.g. 1000 for mm), or "n/a (reason)".
std::string format_measured(const Measured& m, double scale, const char* fmt);

bool write_report_json(const SilReport& r, const std::string& path, bool with_traces);
void print_summary(const SilReport& r);

}  // namespace sil

// Software-in-the-loop runner: the whole flight software (executive, start-up and schedule
// tables, every app) with the simulated world in lockstep. The world is stepped through the
// scheduler's world hook before every minor frame; the sim devices are handed to the apps
// through the AppContext. Used by `fsw --scenario` (sil_run_mode.cpp) and the campaign tool.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fsw/executive.hpp"
#include "scenario.hpp"
#include "sil_report.hpp"

namespace sil {

struct SilOptions {
  std::string tables_dir = "tables";   // flight tables; the runner copies them and applies
                                       // the scenario's overrides (camera, mission) in a temp dir
  bool realtime = false;               // pace the lockstep run to the wall clock
  bool quiet = true;                   // events not printed on the console
  std::string record_path;             // optional: raw telemetry stream file
  double takeoff_at_s = 1.0;           // operator script: TAKEOFF at this time,
  double start_delay_s = 1.0;          // START this long after the takeoff hold
  double settle_after_end_s = 2.0;     // keep simulating after the end to see the outcome
  bool keep_traces = true;
  // Extra autonomy.toml settings applied last (tests: e.g. a smaller n_min).
  std::vector<std::pair<std::string, std::string>> autonomy_overrides;
  // Extra vision.toml settings applied last (benchmarks: e.g. process_rate_hz = 30).
  std::vector<std::pair<std::string, std::string>> vision_overrides;
  // Operator script: kMission = takeoff, then start; kLandHere = takeoff, then land here
  // (exercises descent, contact and the touchdown monitor without vision).
  enum class Script { kMission, kLandHere } script = Script::kMission;
};

// Runs one scenario to its end (outcome decided, or scenario duration). Returns 0 on a
// completed run (whatever the outcome), 2 if the flight software or world failed to start.
int run_scenario(const sim::Scenario& sc, const SilOptions& opt, SilReport& out);

}  // namespace sil

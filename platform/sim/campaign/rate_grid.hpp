// The vision rate and latency grid (`campaign --variant rategrid`): the same campaign flown
// at each point of kRateGrid with one flight-table set, vision's rate cap and its modelled
// time per frame (vision.toml process_rate_hz, worker_latency_us) the only difference. Each
// point is this program run again into DIR/rate_<Hz>hz_<ms>ms; the grid table (rate_grid.md
// and rate_grid.csv in DIR, and on stdout) is read from the points' summary.json.
#pragma once

#include <cstdint>
#include <string>

namespace campaign {

struct RatePoint {
  double rate_hz;           // vision.toml process_rate_hz (a cap; the camera runs at 30 Hz)
  std::int64_t latency_us;  // vision.toml worker_latency_us: the pipeline's modelled time per frame
  const char* what;         // the board it stands for
};

// The paper's two CPUs (2 and 5 waypoints/s), a board at 3 Hz, and a fast board capped from
// 5 Hz up to every camera frame.
constexpr RatePoint kRateGrid[] = {
    {2.0, 450000, "the paper's Atom (2 waypoints/s)"},
    {3.0, 300000, "a board at 3 frames/s"},
    {5.0, 190000, "the paper's 2.16 GHz Pentium (5 waypoints/s)"},
    {5.0, 30000, "fast board capped at 5 Hz"},
    {10.0, 30000, "fast board capped at 10 Hz"},
    {15.0, 30000, "fast board capped at 15 Hz"},
    {20.0, 30000, "fast board capped at 20 Hz"},
    {30.0, 30000, "every camera frame"},
};

struct RateGridArgs {
  std::string self_exe;  // this program (re-run once per point)
  std::string out;
  std::string tables;
  std::uint64_t seed = 1;
  int runs = 30;
  int ingress_runs = 20;
  int jobs = 2;
};

// The pass rule of one point (issue targets): at most one landing in 30 not on target and
// every other one aborted or holding (none crashed, none off target), touchdown p95 <= 3 cm;
// every fitting opening passed, every too-small one refused, no collision.
struct RatePointResult {
  bool ran = false;
  int landing_runs = 0, on_target = 0, crashed = 0, off_target = 0;
  double td_p95_m = 0, td_max_m = 0, detection_p50_s = 0;
  int ingress_runs = 0, fitting = 0, fitting_passed = 0, too_small = 0, too_small_refused = 0, collided = 0;
  bool pass() const;
};

// Flies every point; returns 0 when every point passes, 3 otherwise, 1 on a tool error.
int run_rate_grid(const RateGridArgs& a);

}  // namespace campaign

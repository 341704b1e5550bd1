// SIM_LockstepLanding_ratio: the whole flight software against the simulated world in
// lockstep (sil::run_scenario, as `fsw --scenario`), on a short fixed run: landing_a cut to its
// first 10 simulated seconds (takeoff, hold, and the start of the search with the camera and
// vision at full rate). Counters: wall_per_sim_s is the speed ratio that issue 5 bounds at
// 0.05 for a landing run; cpu_per_sim_s is the process CPU (all threads) per simulated second,
// which a loaded machine inflates less; same_sha is 1 when every run in this process (both
// variants, every iteration) recorded the telemetry_sha256 of the first run, 0 otherwise
// (determinism, and the helper thread changing nothing). The _1thread variant keeps the
// renderer on the stepping thread: the in-process baseline for the renderer's helper thread.
//
// SIM_LockstepLandingFull_ratio flies landing_a, landing_b and landing_c to their ends (one
// iteration; counters over the three runs, plus each run's outcome code and ratio), with the
// tables as they are: vision uncapped on the modelled board (worker_latency_us), idle outside
// detection and refinement, the camera rendering only frames vision takes.
// SIM_LockstepLandingFull_ratio_every_frame is the same three flights with vision taking every
// 30 Hz frame and never idle: they must land too (outcome codes), and the pair is the
// in-process baseline for the rate and idle design.
#ifdef SIM_BENCH_SIL

#include <sys/resource.h>

#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>

#include "scenario.hpp"
#include "sil_runner.hpp"

namespace {

std::string g_first_sha;  // telemetry hash of the first run in this process

double process_cpu_s() {
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0.0;
  return ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
}

void run_sil(benchmark::State& state, const char* render_threads) {
  sim::Scenario sc;
  if (!sim::load_scenario_file("tables/scenarios/landing_a.toml", sc).ok) {
    state.SkipWithError("tables/scenarios/landing_a.toml not loadable (run from the source root)");
    return;
  }
  sc.duration_s = 10.0;
  sil::SilOptions opt;
  opt.keep_traces = false;
  opt.quiet = true;
  if (setenv("SIM_RENDER_THREADS", render_threads, 1) != 0) {
    state.SkipWithError("setenv failed");
    return;
  }
  double wall_s = 0.0, sim_s = 0.0, cpu_s = 0.0;
  bool same = true;
  for (auto _ : state) {
    sil::SilReport rep;
    const double c0 = process_cpu_s();
    const int rc = sil::run_scenario(sc, opt, rep);
    cpu_s += process_cpu_s() - c0;
    if (rc != 0) {
      state.SkipWithError("sil::run_scenario failed to start");
      break;
    }
    wall_s += rep.wall_time_s;
    sim_s += rep.sim_time_s;
    if (g_first_sha.empty()) g_first_sha = rep.telemetry_sha256;
    same = same && g_first_sha == rep.telemetry_sha256;
  }
  (void)unsetenv("SIM_RENDER_THREADS");
  if (sim_s > 0.0) {
    state.counters["wall_per_sim_s"] = wall_s / sim_s;
    state.counters["cpu_per_sim_s"] = cpu_s / sim_s;
    state.counters["sim_s"] = sim_s;
    state.counters["same_sha"] = same ? 1.0 : 0.0;
  }
}

// landed_on_target 0, landed_off_target 1, crashed 2, aborted 3, no_target 4, timeout 5.
double outcome_code(const std::string& o) {
  static const char* const kNames[] = {"landed_on_target", "landed_off_target", "crashed",       "aborted",
                                       "no_target",        "timeout",           "never_took_off", "no_telemetry"};
  for (int i = 0; i < 8; ++i) {
    if (o == kNames[i]) return i;
  }
  return -1;  // an outcome this list does not know
}

void run_full(benchmark::State& state, bool every_frame) {
  static const char* const kScenarios[] = {"a", "b", "c"};
  sil::SilOptions opt;
  opt.keep_traces = false;
  opt.quiet = true;
  // Every frame: a cap at the camera rate, the pipeline modelled at 30 ms (within one frame),
  // never idle.
  if (every_frame)
    opt.vision_overrides = {{"process_rate_hz", "30.0"}, {"worker_latency_us", "30000"}, {"allow_idle", "false"}};
  double wall_s = 0.0, sim_s = 0.0;
  const double c0 = process_cpu_s();
  for (auto _ : state) {
    for (const char* s : kScenarios) {
      sim::Scenario sc;
      const std::string path = std::string("tables/scenarios/landing_") + s + ".toml";
      if (!sim::load_scenario_file(path, sc).ok) {
        state.SkipWithError("landing scenario not loadable (run from the source root)");
        return;
      }
      sil::SilReport rep;
      if (sil::run_scenario(sc, opt, rep) != 0) {
        state.SkipWithError("sil::run_scenario failed to start");
        return;
      }
      wall_s += rep.wall_time_s;
      sim_s += rep.sim_time_s;
      state.counters[std::string("ratio_") + s] = rep.sim_time_s > 0 ? rep.wall_time_s / rep.sim_time_s : 0.0;
      state.counters[std::string("outcome_") + s] = outcome_code(rep.outcome);
    }
  }
  if (sim_s > 0.0) {
    state.counters["wall_per_sim_s"] = wall_s / sim_s;
    state.counters["cpu_per_sim_s"] = (process_cpu_s() - c0) / sim_s;  // all threads
    state.counters["sim_s"] = sim_s;
  }
}

void SIM_LockstepLandingFull_ratio(benchmark::State& state) { run_full(state, false); }
BENCHMARK(SIM_LockstepLandingFull_ratio)->Unit(benchmark::kSecond)->Iterations(1);

void SIM_LockstepLandingFull_ratio_every_frame(benchmark::State& state) { run_full(state, true); }
BENCHMARK(SIM_LockstepLandingFull_ratio_every_frame)->Unit(benchmark::kSecond)->Iterations(1);

void SIM_LockstepLanding_ratio(benchmark::State& state) { run_sil(state, "2"); }
BENCHMARK(SIM_LockstepLanding_ratio)->Unit(benchmark::kSecond);

void SIM_LockstepLanding_ratio_1thread(benchmark::State& state) { run_sil(state, "1"); }
BENCHMARK(SIM_LockstepLanding_ratio_1thread)->Unit(benchmark::kSecond);

}  // namespace

#endif  // SIM_BENCH_SIL

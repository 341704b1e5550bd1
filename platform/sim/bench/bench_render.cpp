// SIM_Render_640x480: one full camera frame of the landing scene (and the ingress scene) from
// a moving pose, rendered as the simulator does (calling thread plus the renderer's helper
// thread). Target: at most 5 ms per frame. Reports p50_ms as a counter. The *_1thread variants
// are the same frames on the calling thread alone: the in-process baseline for the speed-up
// (on a loaded machine the two-thread figure approaches the one-thread one).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <time.h>

#include <benchmark/benchmark.h>

#include "bench_main.hpp"

#include "renderer.hpp"
#include "scenario.hpp"

namespace {

// Thread CPU time: on a shared machine the wall-clock p50 includes time the core spent on
// other jobs; the CPU figure is what one frame costs on one core.
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

void run(benchmark::State& state, const sim::Scenario& sc, const Eigen::Vector3d& base, int threads) {
  sim::Renderer r;
  r.set_threads(threads);
  std::string err;
  if (!r.init(sc, &err)) {
    state.SkipWithError(err.c_str());
    return;
  }
  std::vector<std::uint8_t> img(r.frame_bytes());
  std::vector<double> ms, cpu;
  ms.reserve(100000);
  cpu.reserve(100000);
  std::uint32_t frame = 0;
  for (auto _ : state) {
    // A slow circle with some tilt, so every frame differs (mip levels, tiles, occlusion).
    const double a = 0.05 * frame;
    const Eigen::Matrix3d R = sim::rotation_from_euler_zyx(0.1 * std::sin(a), 0.1 * std::cos(a), 0.2 * a);
    const Eigen::Vector3d p = base + Eigen::Vector3d(0.3 * std::cos(a), 0.3 * std::sin(a), 0.0);
    const double c0 = thread_cpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = r.render_body(R, p, sc.camera.exposure_us, frame++, img.data(), img.size());
    const auto t1 = std::chrono::steady_clock::now();
    cpu.push_back(thread_cpu_ms() - c0);
    if (!ok) {
      state.SkipWithError("render failed");
      return;
    }
    benchmark::DoNotOptimize(img.data());
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  if (!ms.empty()) {
    std::sort(ms.begin(), ms.end());
    state.counters["p50_ms"] = ms[ms.size() / 2];
    state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
    state.counters["max_ms"] = ms.back();
    std::sort(cpu.begin(), cpu.end());
    state.counters["p50_cpu_ms"] = cpu[cpu.size() / 2];  // calling thread only
    state.counters["threads"] = r.threads();
  }
}

sim::Scenario landing() {
  sim::Scenario sc;
  if (!sim::load_scenario_file("tables/scenarios/landing_a.toml", sc).ok) sc = sim::default_landing_scenario();
  return sc;
}

sim::Scenario ingress() {
  sim::Scenario sc;
  if (!sim::load_scenario_file("tables/scenarios/ingress_60cm.toml", sc).ok) sc = sim::default_ingress_scenario();
  return sc;
}

void SIM_Render_640x480(benchmark::State& state) { run(state, landing(), Eigen::Vector3d(1.4, 0.8, 1.2), 2); }
BENCHMARK(SIM_Render_640x480)->Unit(benchmark::kMillisecond);

void SIM_Render_640x480_1thread(benchmark::State& state) { run(state, landing(), Eigen::Vector3d(1.4, 0.8, 1.2), 1); }
BENCHMARK(SIM_Render_640x480_1thread)->Unit(benchmark::kMillisecond);

void SIM_Render_640x480_Ingress(benchmark::State& state) { run(state, ingress(), Eigen::Vector3d(1.5, 0.0, 1.2), 2); }
BENCHMARK(SIM_Render_640x480_Ingress)->Unit(benchmark::kMillisecond);

void SIM_Render_640x480_Ingress_1thread(benchmark::State& state) {
  run(state, ingress(), Eigen::Vector3d(1.5, 0.0, 1.2), 1);
}
BENCHMARK(SIM_Render_640x480_Ingress_1thread)->Unit(benchmark::kMillisecond);

}  // namespace

// At least 2 s per benchmark: a few hundred frames for the p50/p99 counters.
int main(int argc, char** argv) { return fsw::bench::run_main(argc, argv, "2.0"); }

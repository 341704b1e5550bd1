// Cost of the onboard estimator per sample, against a baseline in the same process.
//   ESTIMATION_BaselineCopyImuSample: a plain copy of one IMU sample into a ring (what the
//     mocap path costs per IMU sample: nothing but moving it)
//   ESTIMATION_PropagatePerImuSample: NavFilter::propagate on one 1 kHz sample (16-state
//     covariance propagation included); reports propagate_cpu_ns and propagate_over_copy
//     (thread CPU time of both, so the ratio holds on a shared machine)
//   ESTIMATION_RangeUpdate, ESTIMATION_BaroUpdate, ESTIMATION_BodyVelocityUpdate: one
//     measurement update each (after a propagation, so the filter time moves on)
// The per-cycle cost of the pose app at 100 Hz is about 10 propagations + 1 range + 1 baro.
#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>

#include "bench_main.hpp"
#include "nav_filter.hpp"

namespace {

constexpr double kG = 9.80665;
double g_copy_ns = -1.0;

// This thread's CPU time: the ratio holds on a machine shared with other work.
double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

fsw::dev::ImuSample hover_sample(std::uint64_t t_us, std::uint64_t k) {
  fsw::dev::ImuSample s;
  s.time_us = t_us;
  s.has_gyro = true;
  // A little deterministic wiggle so nothing is constant-folded.
  const float w = static_cast<float>(1e-3 * std::sin(0.01 * static_cast<double>(k)));
  s.specific_force_mps2[0] = w;
  s.specific_force_mps2[1] = -w;
  s.specific_force_mps2[2] = static_cast<float>(kG) + w;
  s.angular_rate_radps[0] = w;
  s.angular_rate_radps[2] = -w;
  return s;
}

// A filter levelled on the ground, its height measured, its barometer bias set.
estimation::NavFilter ready_filter(std::uint64_t& t_us) {
  estimation::NavFilter f;
  const double start[3] = {0, 0, 0.1};
  f.reset(start, 0.0, 0.0);
  std::uint64_t k = 0;
  for (; k < 400; ++k) (void)f.propagate(hover_sample(t_us += 1000, k));
  fsw::dev::RangeSample r;
  r.time_us = t_us;
  r.in_range = true;
  r.range_m = 0.1f;
  (void)f.update_range(r);
  fsw::dev::BaroSample b;
  b.time_us = t_us;
  b.altitude_m = 100.1f;
  (void)f.update_baro(b);
  return f;
}

void ESTIMATION_BaselineCopyImuSample(benchmark::State& state) {
  fsw::dev::ImuSample ring[128];
  std::uint64_t t = 0, k = 0;
  const double t0 = thread_cpu_ns();
  for (auto _ : state) {
    const fsw::dev::ImuSample s = hover_sample(t += 1000, k);
    ring[k++ % 128] = s;
    benchmark::DoNotOptimize(ring);
  }
  g_copy_ns = (thread_cpu_ns() - t0) / static_cast<double>(state.iterations());
}
BENCHMARK(ESTIMATION_BaselineCopyImuSample);

void ESTIMATION_PropagatePerImuSample(benchmark::State& state) {
  std::uint64_t t = 0, k = 0;
  estimation::NavFilter f = ready_filter(t);
  const double t0 = thread_cpu_ns();
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.propagate(hover_sample(t += 1000, k++)));
  }
  const double ns = (thread_cpu_ns() - t0) / static_cast<double>(state.iterations());
  state.counters["propagate_cpu_ns"] = ns;
  if (g_copy_ns > 0.0) state.counters["propagate_over_copy"] = ns / g_copy_ns;
}
BENCHMARK(ESTIMATION_PropagatePerImuSample);

template <class Update>
void run_update(benchmark::State& state, Update update) {
  std::uint64_t t = 0, k = 0;
  estimation::NavFilter f = ready_filter(t);
  for (auto _ : state) {
    (void)f.propagate(hover_sample(t += 1000, k++));
    benchmark::DoNotOptimize(update(f, t));
  }
}

void ESTIMATION_RangeUpdate(benchmark::State& state) {
  run_update(state, [](estimation::NavFilter& f, std::uint64_t t) {
    fsw::dev::RangeSample r;
    r.time_us = t;
    r.in_range = true;
    r.range_m = 0.1f;
    return f.update_range(r);
  });
}
BENCHMARK(ESTIMATION_RangeUpdate);

void ESTIMATION_BaroUpdate(benchmark::State& state) {
  run_update(state, [](estimation::NavFilter& f, std::uint64_t t) {
    fsw::dev::BaroSample b;
    b.time_us = t;
    b.altitude_m = 100.1f;
    return f.update_baro(b);
  });
}
BENCHMARK(ESTIMATION_BaroUpdate);

void ESTIMATION_BodyVelocityUpdate(benchmark::State& state) {
  run_update(state, [](estimation::NavFilter& f, std::uint64_t t) {
    estimation::BodyVelocitySample v;
    v.time_us = t;
    v.covariance_m2ps2[0] = v.covariance_m2ps2[4] = v.covariance_m2ps2[8] = 0.0025;
    return f.update_body_velocity(v);
  });
}
BENCHMARK(ESTIMATION_BodyVelocityUpdate);

}  // namespace

int main(int argc, char** argv) { return fsw::bench::run_main(argc, argv, "0.3"); }

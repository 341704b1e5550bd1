#include "bench_main.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <vector>

namespace fsw::bench {

int run_main(int argc, char** argv, const char* default_min_time_s) {
  bool has_min_time = false;
  for (int i = 1; i < argc; ++i) {
    has_min_time = has_min_time || std::strncmp(argv[i], "--benchmark_min_time", 20) == 0;
  }
  static char min_time[64];
  std::snprintf(min_time, sizeof min_time, "--benchmark_min_time=%s", default_min_time_s);
  std::vector<char*> args(argv, argv + argc);
  if (!has_min_time) args.insert(args.begin() + 1, min_time);
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace fsw::bench

// Shared main for the Google Benchmark executables. Each binary sets its own default
// --benchmark_min_time (still overridable on the command line) instead of Iterations() or
// MinTime() on a benchmark, because those change the reported name ("NAME/iterations:240")
// and other checks read the names from build/bench/*.json.
#pragma once

namespace fsw::bench {

// default_min_time_s: e.g. "0.05" (one run of a 10-s benchmark) or "2.0".
int run_main(int argc, char** argv, const char* default_min_time_s);

}  // namespace fsw::bench

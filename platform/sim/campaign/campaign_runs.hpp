// The campaign's runs (platform/sim/campaign): what is drawn for a run, its result, the compact
// report a child process hands back (runs/NAME.txt), the summary over a set of runs, and the
// shards of one campaign merged into that summary.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenario.hpp"
#include "sil_report.hpp"

namespace campaign {

struct RunSpec {
  int index = 0;
  std::string kind;  // "a", "b", "c", "ingress"
  sim::Scenario sc;
};

struct Result {
  RunSpec spec;
  sil::SilReport rep;
  bool ok = false;
};

// Compact text dump of a report (child -> parent), plus the traces for the plots. A scored
// figure is "m KEY VALUE", or "m KEY null REASON" when it does not apply to the run.
void write_dump(const sil::SilReport& r, const std::string& path);
// False if the file is missing or a line is unreadable.
bool read_dump(const std::string& path, sil::SilReport& r);

// The campaign's summary (summary.json, summary.csv, plots, console) over the runs flown or
// merged; 0 when every run flew, 3 when some failed to (campaign_main.cpp).
int summarize(const std::vector<Result>& res, const std::string& out, const std::string& variant, std::uint64_t seed,
              double total_wall);

// "I/N" (1 <= I <= N): the shard that flies the run indexes i with i % N == I - 1.
bool parse_shard(const std::string& text, int& index, int& count);
// `campaign merge --out DIR SHARD_DIR...` (argv[0] is "merge"): the summary the whole campaign
// would have given, from the runs/NAME.txt reports of its shards.
int merge_shards(int argc, char** argv);

}  // namespace campaign

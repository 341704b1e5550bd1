// The campaign's runs (platform/sim/campaign): what is drawn for a run, its result, the compact
// report a child process hands back (runs/NAME.txt), the summary over a set of runs, and the
// shards of one campaign merged into that summary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scenario.hpp"
#include "sil_report.hpp"

namespace campaign {

struct RunSpec {
  int index = 0;
  std::string kind;  // "a", "b", "c", "ingress"; "env": an envelope platform
  sim::Scenario sc;
  std::vector<sil::DrawnValue> drawn;  // what the envelope variant drew (empty: other variants)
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

// Flies n runs in forked child processes, at most `jobs` at a time. child(i) runs in the child
// and returns its exit code; done(i, ok) runs in the parent as each child ends (in the order
// they end), ok when it exited with 0. False if a fork failed (the children started are
// waited for first).
bool run_in_children(std::size_t n, int jobs, const std::function<int(std::size_t)>& child,
                     const std::function<void(std::size_t, bool)>& done);

// A field of DIR/summary.json as written ("key": "value" gives value, "key": 12.5 gives 12.5),
// empty if the file or the key is missing.
std::string summary_field(const std::string& dir, const char* key);

// "I/N" (1 <= I <= N): the shard that flies the run indexes i with i % N == I - 1.
bool parse_shard(const std::string& text, int& index, int& count);
// `campaign merge --out DIR SHARD_DIR...` (argv[0] is "merge"): the summary the whole campaign
// would have given, from the runs/NAME.txt reports of its shards.
int merge_shards(int argc, char** argv);

}  // namespace campaign

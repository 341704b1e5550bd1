// `fsw --scenario FILE [--seed N] [--report R.json] [--realtime] [--summary] [--record F]`:
// the software-in-the-loop run mode of the flight executable (registered with run_mode.hpp;
// linked into build/bin/fsw only when the simulator is part of the build).
#include <cstdio>
#include <string>

#include "run_mode.hpp"
#include "scenario.hpp"
#include "sil_runner.hpp"

namespace {

class SilMode final : public fsw::exec::RunMode {
 public:
  const char* name() const override { return "sil"; }
  void add_options(CLI::App& cli) override {
    cli.add_option("--scenario", scenario_, "software-in-the-loop: run this scenario (tables/scenarios/*.toml)");
    cli.add_option("--seed", seed_, "SIL: override the scenario seed");
    cli.add_option("--report", report_, "SIL: write the run report JSON here");
    cli.add_flag("--realtime", realtime_, "SIL: pace the lockstep run to the wall clock");
    cli.add_flag("--summary", summary_, "SIL: print a human summary at the end");
    cli.add_option("--record", record_, "SIL: write the recorded telemetry stream here");
    cli.add_flag("--land-here", land_here_, "SIL: after takeoff command LAND_HERE instead of START");
  }
  bool selected() const override { return !scenario_.empty(); }
  int run(const fsw::AppRegistry&, fsw::ExecOptions& opt) override {
    sim::Scenario sc;
    const sim::ScenarioError e = sim::load_scenario_file(scenario_, sc);
    if (!e.ok) {
      std::fprintf(stderr, "fsw: scenario %s rejected: %s\n", scenario_.c_str(), e.text().c_str());
      return 2;
    }
    if (seed_ >= 0) sc.seed = static_cast<std::uint64_t>(seed_);
    sil::SilOptions so;
    so.tables_dir = opt.tables_dir;
    so.realtime = realtime_;
    so.quiet = !opt.events.console;
    so.record_path = record_;
    so.keep_traces = !report_.empty();
    if (land_here_) so.script = sil::SilOptions::Script::kLandHere;
    sil::SilReport rep;
    const int rc = sil::run_scenario(sc, so, rep);
    if (rc != 0) return rc;
    if (!report_.empty() && !sil::write_report_json(rep, report_, true)) {
      std::fprintf(stderr, "fsw: cannot write %s\n", report_.c_str());
      return 2;
    }
    if (summary_) sil::print_summary(rep);
    return 0;
  }

 private:
  std::string scenario_, report_, record_;
  long long seed_ = -1;
  bool realtime_ = false;
  bool summary_ = false;
  bool land_here_ = false;
};

SilMode g_mode;
const bool g_registered = fsw::exec::register_run_mode(&g_mode);

}  // namespace

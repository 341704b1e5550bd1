// build/bin/fsw: the flight executable.
//   fsw                          start-up table apps on the real clock until SIGINT/SIGTERM
//   fsw --lockstep-seconds 5     same apps on the lockstep clock, 5 simulated s, flat out
//   fsw --quiet                  no console events (they are still published on the bus)
//   fsw --rt-priority 50         real clock, scheduler thread SCHED_FIFO 50 (flight setting)
//   fsw --version                version, target CPU and configuration, then exit
// Further run modes register themselves (see run_mode.hpp).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <string>

#include "app_registry.hpp"
#include "run_mode.hpp"

int main(int argc, char** argv) {
  CLI::App cli{"quadfsw flight software executive"};
  std::string tables_dir = "tables";
  std::string startup = "startup.toml";
  std::string schedule = "schedule.toml";
  std::string staging_dir = "staging";
  std::string dump_dir = "dump";
  double lockstep_s = -1;
  bool quiet = false;
  int rt_priority = 0;
  cli.add_option("--tables", tables_dir, "directory holding the TOML tables")->capture_default_str();
  cli.add_option("--startup", startup, "start-up table, relative to --tables")->capture_default_str();
  cli.add_option("--schedule", schedule, "schedule table, relative to --tables")->capture_default_str();
  cli.add_option("--table-staging-dir", staging_dir, "EXEC.TABLE_LOAD file=staging/NAME.toml reads this directory")
      ->capture_default_str();
  cli.add_option("--table-dump-dir", dump_dir, "EXEC.TABLE_DUMP writes into this directory (created if missing)")
      ->capture_default_str();
  cli.add_option("--lockstep-seconds", lockstep_s, "run on the lockstep clock for N simulated seconds")
      ->check(CLI::Range(0.0, 86400.0));
  cli.add_flag("--quiet", quiet, "do not print events on the console");
  cli.add_option("--rt-priority", rt_priority, "real clock: run the scheduler SCHED_FIFO at this priority (0 = normal)")
      ->check(CLI::Range(0, 99));
  // "quadfsw 0.1.0 aarch64 flight": the project version, the CPU it was built for and whether
  // this is the flight configuration (no simulator) or the full one (fsw/CMakeLists.txt).
  cli.set_version_flag("--version", "quadfsw " FSW_VERSION " " FSW_TARGET_PROCESSOR " " FSW_CONFIGURATION);
  for (std::size_t i = 0; i < fsw::exec::run_mode_count(); ++i) fsw::exec::run_mode_at(i)->add_options(cli);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }

  fsw::AppRegistry registry;
  register_all_apps(registry);
  fsw::ExecOptions opt;
  opt.tables_dir = tables_dir.c_str();
  opt.startup_file = startup.c_str();
  opt.schedule_file = schedule.c_str();
  opt.staging_dir = staging_dir.c_str();
  opt.dump_dir = dump_dir.c_str();
  opt.events.console = !quiet;
  opt.sched.rt_priority = rt_priority;

  for (std::size_t i = 0; i < fsw::exec::run_mode_count(); ++i) {
    fsw::exec::RunMode* m = fsw::exec::run_mode_at(i);
    if (m->selected()) return m->run(registry, opt);
  }
  if (lockstep_s >= 0) {
    const auto us = static_cast<std::uint64_t>(std::llround(lockstep_s * 1e6));
    return fsw::exec::run_lockstep(registry, opt, us);
  }
  return fsw::exec::run_real(registry, opt);
}

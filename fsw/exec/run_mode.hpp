// Run modes of the flight executable (build/bin/fsw).
//
// main.cpp owns the common options (--tables, --startup, --schedule, --quiet,
// --lockstep-seconds) and the two built-in modes (real clock, lockstep for N seconds).
// Another component adds a mode without touching main.cpp:
//
//   // platform/sim/sil_run_mode.cpp, added with target_sources(fsw PRIVATE ...)
//   class SilMode : public fsw::exec::RunMode {
//     std::string scenario_;
//     const char* name() const override { return "sil"; }
//     void add_options(CLI::App& cli) override { cli.add_option("--scenario", scenario_, "..."); }
//     bool selected() const override { return !scenario_.empty(); }
//     int run(const fsw::AppRegistry& reg, fsw::ExecOptions& opt) override { ... }
//   };
//   static SilMode g_mode;
//   static const bool g_registered = fsw::exec::register_run_mode(&g_mode);
//
// The first selected mode runs; run() returns the process exit code. Helpers below do the
// common parts (build the executive, run lockstep, print a summary).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>

#include "fsw/executive.hpp"

namespace fsw::exec {

class RunMode {
 public:
  virtual ~RunMode() = default;
  virtual const char* name() const = 0;
  virtual void add_options(CLI::App& cli) = 0;
  virtual bool selected() const = 0;
  virtual int run(const AppRegistry& registry, ExecOptions& opt) = 0;
};

// Call from a static initializer. False if the mode table (8 entries) is full.
bool register_run_mode(RunMode* mode);
std::size_t run_mode_count();
RunMode* run_mode_at(std::size_t i);

// Start an executive on the lockstep clock, optionally with a world, and run it for
// duration_us of simulated time (or until stop). Returns 0 on success, 2 if start failed.
int run_lockstep(const AppRegistry& registry, ExecOptions& opt, std::uint64_t duration_us,
                 LockstepWorld* world = nullptr, const DeviceSet* devices = nullptr,
                 Scheduler::StopPredicate stop = nullptr, void* user = nullptr);
// Real clock until SIGINT/SIGTERM. Returns 0 on clean shutdown, 2 if start failed.
int run_real(const AppRegistry& registry, ExecOptions& opt, const DeviceSet* devices = nullptr);

}  // namespace fsw::exec

#include "run_mode.hpp"

#include <cstdio>

namespace fsw::exec {

namespace {
constexpr std::size_t kMaxModes = 8;
// Function-local statics: safe to use from other translation units' static initializers.
RunMode** modes() {
  static RunMode* table[kMaxModes] = {nullptr};
  return table;
}
std::size_t& mode_count() {
  static std::size_t n = 0;
  return n;
}
}  // namespace

bool register_run_mode(RunMode* mode) {
  if (mode == nullptr || mode_count() >= kMaxModes) return false;
  modes()[mode_count()++] = mode;
  return true;
}
std::size_t run_mode_count() { return mode_count(); }
RunMode* run_mode_at(std::size_t i) { return i < mode_count() ? modes()[i] : nullptr; }

int run_lockstep(const AppRegistry& registry, ExecOptions& opt, std::uint64_t duration_us, LockstepWorld* world,
                 const DeviceSet* devices, Scheduler::StopPredicate stop, void* user) {
  opt.lockstep = true;
  Executive exec(registry, opt);
  if (devices) exec.set_devices(*devices);
  exec.set_world(world);
  if (exec.start() != Status::kOk) {
    std::fprintf(stderr, "fsw: start-up failed (see events above)\n");
    return 2;
  }
  const std::uint64_t frames = exec.run_lockstep(duration_us, stop, user);
  exec.shutdown();
  std::printf("fsw: lockstep run complete: %llu minor frames, %.3f s simulated, %zu app(s) running, %zu failed\n",
              static_cast<unsigned long long>(frames), static_cast<double>(exec.clock().now_us()) / 1e6,
              exec.apps_started(), exec.apps_failed());
  return 0;
}

int run_real(const AppRegistry& registry, ExecOptions& opt, const DeviceSet* devices) {
  opt.lockstep = false;
  Executive::install_signal_handlers();
  Executive exec(registry, opt);
  if (devices) exec.set_devices(*devices);
  if (exec.start() != Status::kOk) {
    std::fprintf(stderr, "fsw: start-up failed (see events above)\n");
    return 2;
  }
  exec.run_real(&Executive::signal_stop_flag());
  exec.shutdown();
  std::printf("fsw: clean shutdown\n");
  return 0;
}

}  // namespace fsw::exec

// Run modes of build/bin/fsw that use the real drivers (see fsw/exec/run_mode.hpp):
//   fsw --hil tables/hil/bench.toml      bench: loopback links to build/bin/bench_sim
//   fsw --flight tables/hil/board.toml   aircraft: SocketCAN, libgpiod, V4L2, mocap UDP
//   fsw --flight FILE --preflight        open everything, check it is alive, exit 0/1
// The --hil mode is compiled out of the flight build (FSW_FLIGHT), so a board can never
// start with a simulated kill line.
#include <unistd.h>

#include <cstdio>
#include <string>

#include "driver_set.hpp"
#include "fsw/executive.hpp"
#include "fsw/scheduler.hpp"
#include "plat/thread_acct.hpp"
#include "run_mode.hpp"

namespace plat {
namespace {

void print_summary(DriverSet& d) {
  if (d.can_bus() != nullptr) {
    const CanBusCounters& c = d.can_bus()->counters();
    std::printf("can: state %s, rx %u tx %u, bad %u, error frames %u, bus-off %u, silent %u, imu gaps %u\n",
                to_string(d.can_bus()->state()), c.rx_frames, c.tx_frames, c.rx_bad_frames, c.error_frames,
                c.bus_off_events, c.silent_events, c.imu_seq_gaps);
  }
  if (d.pose() != nullptr) {
    const PoseUdpCounters& p = d.pose()->counters();
    std::printf("pose: accepted %u, lost %u, reordered %u, stale events %u, rejected %u\n", p.accepted, p.lost,
                p.reordered, p.stale_events, p.rejected_size + p.rejected_magic + p.rejected_crc + p.rejected_value);
  }
  if (d.motor() != nullptr) {
    const MotorSwitchCounters& m = d.motor()->counters();
    std::printf("motor: armed %d, arms %u, refused %u (last: %s), cuts %u\n", d.motor()->armed() ? 1 : 0,
                m.arm_accepted, m.arm_refused, to_string(d.motor()->last_refusal()), m.cuts);
  }
}

// The scheduler's view of the run: whether every rate group kept its rate (slips are frames
// the scheduler had to skip because a frame ran past the next one's start).
void print_sched_summary(fsw::Executive& exec) {
  fsw::Scheduler* s = exec.scheduler();
  if (s == nullptr) return;
  fsw::SchedHkPacket hk{};
  s->fill_hk(hk);
  std::printf("sched: minor frames %u, slips %u, overruns %u, frame start latency max %u us p99 %u us\n",
              hk.minor_cycles, hk.slips, hk.overruns, hk.max_latency_us, hk.p99_latency_us);
  for (std::size_t g = 0; g < hk.group_count && g < fsw::kSchedMaxGroups; ++g) {
    std::printf("sched: %.1f Hz group: cycles %u, slips %u, latency max %u us p99 %u us\n",
                hk.group_rate_mhz[g] * 1e-3, hk.group_cycles[g], hk.group_slips[g], hk.group_max_latency_us[g],
                hk.group_p99_latency_us[g]);
  }
}

int run_with_drivers(const fsw::AppRegistry& reg, fsw::ExecOptions& opt, const std::string& path,
                     DriverProfile profile) {
  DriverConfig cfg;
  std::string err;
  if (!load_driver_config(path.c_str(), cfg, err)) {
    std::fprintf(stderr, "fsw: drivers table rejected: %s\n", err.c_str());
    return 2;
  }
  opt.lockstep = false;
  fsw::Executive::install_signal_handlers();
  fsw::Executive exec(reg, opt);
  FswClockAdapter clock(exec.clock());
  DriverSet drivers(clock, profile);
  if (!drivers.open(cfg)) {
    std::fprintf(stderr, "fsw: the flight configuration needs gpio = \"libgpiod\" (refusing a simulated kill line)\n");
    return 2;
  }
  std::printf("%s", drivers.describe().c_str());
  exec.set_devices(drivers.devices());
  if (exec.start() != fsw::Status::kOk) {
    std::fprintf(stderr, "fsw: start-up failed (see events above)\n");
    return 2;
  }
  // The scheduler runs in this thread: watch its run delay from a normal-priority sampler so a
  // frame-start stall can be told apart as "runnable but not run" (docs/operations.md).
  SchedWatch watch;
  const bool watching = watch.start(static_cast<int>(gettid()));
  exec.run_real(&fsw::Executive::signal_stop_flag());
  watch.stop();
  print_sched_summary(exec);
  if (watching) {
    std::printf("sched watch: scheduler thread's largest runnable-waiting in one 10 ms sample %.1f ms at %.1f s "
                "(samples over 10 ms: %u; sampler's own largest gap %.1f ms)\n",
                watch.max_wait_step_ns() * 1e-6, watch.max_wait_step_at_us() * 1e-6, watch.steps_over_10ms(),
                watch.max_sample_gap_us() * 1e-3);
    std::printf("sched watch: scheduler thread's largest CPU time in one sample %.1f ms at %.1f s\n",
                watch.max_cpu_step_ns() * 1e-6, watch.max_cpu_step_at_us() * 1e-6);
  }
  print_threads("thread:");
  exec.shutdown();
  print_summary(drivers);
  std::printf("fsw: clean shutdown\n");
  return 0;
}

// Pre-flight check: every device opens and the live ones talk within a second.
int preflight(const std::string& path) {
  DriverConfig cfg;
  std::string err;
  if (!load_driver_config(path.c_str(), cfg, err)) {
    std::fprintf(stderr, "preflight: drivers table rejected: %s\n", err.c_str());
    return 1;
  }
  MonotonicClock clock;
  DriverSet d(clock, DriverProfile::kFlight);
  if (!d.open(cfg)) {
    std::fprintf(stderr, "preflight: flight needs gpio = \"libgpiod\"\n");
    return 1;
  }
  std::printf("%s", d.describe().c_str());
  bool pose_seen = false;
  fsw::dev::ImuSample imu[64];
  std::size_t imu_seen = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s at 10 ms
    fsw::dev::PoseSample p;
    if (d.pose() != nullptr && d.pose()->poll(p) == fsw::dev::DevStatus::kOk) pose_seen = true;
    imu_seen += d.can_bus()->drain(imu, 64);
    usleep(10000);
  }
  const DriverReport& r = d.report();
  const bool can_alive = d.can_bus()->state() == CanBusState::kOk;
  std::printf("preflight: pose stream %s, IMU on CAN %s (%zu samples, bus %s), ESC status %s\n",
              pose_seen ? "OK" : "MISSING", can_alive ? "OK" : "MISSING", imu_seen,
              to_string(d.can_bus()->state()), d.can_bus()->esc_status().valid ? "OK" : "MISSING");
  const bool ok = r.pose_ok && r.can_ok && r.camera_ok && r.kill_line_ok && pose_seen && can_alive &&
                  (!cfg.require_arm_switch || r.arm_switch_ok);
  std::printf("preflight: %s\n", ok ? "GO" : "NO-GO");
  return ok ? 0 : 1;
}

class FlightMode final : public fsw::exec::RunMode {
 public:
  const char* name() const override { return "flight"; }
  void add_options(CLI::App& cli) override {
    cli.add_option("--flight", path_, "fly with the real drivers described by this table (tables/hil/board.toml)");
    cli.add_flag("--preflight", preflight_, "with --flight: open and check every device, print GO/NO-GO, exit");
  }
  bool selected() const override { return !path_.empty(); }
  int run(const fsw::AppRegistry& reg, fsw::ExecOptions& opt) override {
    if (preflight_) return preflight(path_);
    return run_with_drivers(reg, opt, path_, DriverProfile::kFlight);
  }

 private:
  std::string path_;
  bool preflight_ = false;
};

FlightMode g_flight;
const bool g_flight_registered = fsw::exec::register_run_mode(&g_flight);

#ifndef FSW_FLIGHT_BUILD
class HilMode final : public fsw::exec::RunMode {
 public:
  const char* name() const override { return "hil"; }
  void add_options(CLI::App& cli) override {
    cli.add_option("--hil", path_, "bench run: real-time, links to bench_sim per this table (tables/hil/bench.toml)");
  }
  bool selected() const override { return !path_.empty(); }
  int run(const fsw::AppRegistry& reg, fsw::ExecOptions& opt) override {
    return run_with_drivers(reg, opt, path_, DriverProfile::kBench);
  }

 private:
  std::string path_;
};

HilMode g_hil;
const bool g_hil_registered = fsw::exec::register_run_mode(&g_hil);
#endif

}  // namespace
}  // namespace plat

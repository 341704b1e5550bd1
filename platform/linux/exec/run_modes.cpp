// Run modes of build/bin/fsw that use the real drivers (see fsw/exec/run_mode.hpp):
//   fsw --hil tables/hil/bench.toml      bench: loopback links to build/bin/bench_sim
//   fsw --flight tables/hil/board.toml   aircraft: SocketCAN, libgpiod, V4L2, mocap UDP
//   fsw --flight FILE --preflight        check the board (preflight.hpp), GO/NO-GO per item, exit 0/1
// The --hil mode is compiled out of the flight build (FSW_FLIGHT), so a board can never
// start with a simulated kill line.
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "driver_set.hpp"
#include "logger_table.hpp"
#include "plat/cpu_affinity.hpp"
#include "preflight.hpp"
#include "fsw/executive.hpp"
#include "fsw/scheduler.hpp"
#include "plat/thread_acct.hpp"
#include "run_mode.hpp"

namespace plat {
namespace {

void print_summary(DriverSet& d) {
  if (d.can_bus() != nullptr) {
    const CanBusCounters& c = d.can_bus()->counters();
    std::printf("can: state %s, rx %u tx %u, bad %u, error frames %u, bus-off %u, silent %u, imu gaps %u, "
                "esc silent %u, esc faults %u, commands refused %u\n",
                to_string(d.can_bus()->state()), c.rx_frames, c.tx_frames, c.rx_bad_frames, c.error_frames,
                c.bus_off_events, c.silent_events, c.imu_seq_gaps, c.esc_silent_events, c.esc_fault_events,
                c.commands_refused);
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

// Where the threads run (cpu_affinity.hpp); empty sets leave the kernel's placement.
struct ThreadPlacement {
  CpuSet sched;
  CpuSet workers;
};

void apply_placement(const ThreadPlacement& place) {
  if (place.sched.empty() && place.workers.empty()) return;
  const PlacementResult r = place_threads(static_cast<int>(gettid()), place.sched, place.workers);
  std::printf("cpu placement: scheduler thread %s, %u other threads pinned, %u failed (errno %d)\n",
              r.sched_pinned ? "pinned" : "NOT pinned", r.workers_pinned, r.workers_failed, r.first_errno);
}

int run_with_drivers(const fsw::AppRegistry& reg, fsw::ExecOptions& opt, const std::string& path,
                     DriverProfile profile, const ThreadPlacement& place = {}) {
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
  apply_placement(place);  // after every worker (and the watch's sampler) exists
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

// Pre-flight check (docs/operations.md, "Pre-flight check"): the process's real-time rights,
// the CPU governor, the table manifest and the log disk, then every device opened and listened
// to for one second. One GO/NO-GO line per item (preflight.hpp); exit 0 only when all are GO.
constexpr int kPreflightWindowTicks = 100;           // 1 s listening window ...
constexpr useconds_t kPreflightTickUs = 10000;       // ... in 10 ms steps
constexpr int kDefaultFlightRtPriority = 50;         // the service's --rt-priority

void preflight_logger_disk(const fsw::ExecOptions& opt, PreflightReport& report) {
  char path[512];
  std::snprintf(path, sizeof(path), "%s/%s", opt.tables_dir, logger::kTableSchema.file);
  fsw::Table t(logger::kTableSchema);
  logger::Params lp;
  if (t.load(path) != fsw::TableStatus::kOk || !t.activate() || !logger::read_params(t.active(), lp)) {
    report.set(PreflightItem::kLogDisk, false, "%s rejected: %s", path, t.last_error());
    return;
  }
  check_log_disk(probe_log_disk(lp.root_dir, static_cast<std::uint64_t>(lp.max_total_mb) * 1024u * 1024u), report);
}

int preflight(const std::string& path, const fsw::ExecOptions& opt) {
  DriverConfig cfg;
  std::string err;
  if (!load_driver_config(path.c_str(), cfg, err)) {
    std::fprintf(stderr, "preflight: drivers table rejected: %s\n", err.c_str());
    return 1;
  }
  PreflightLimits lim;
  lim.rt_priority = opt.sched.rt_priority > 0 ? opt.sched.rt_priority : kDefaultFlightRtPriority;
  lim.pose_max_age_us = cfg.pose_stale_after_us;
  PreflightReport report;
  check_rt_priority(probe_rt_priority(lim.rt_priority), lim, report);
  check_memlock(probe_memlock(), lim, report);
  check_cpu_governor(probe_cpu_governor("/sys/devices/system/cpu"), report);
  char manifest[512];
  std::snprintf(manifest, sizeof(manifest), "%s/%s", opt.tables_dir, kTableManifestName);
  check_table_crcs(probe_table_crcs(opt.tables_dir, manifest), report);
  preflight_logger_disk(opt, report);

  MonotonicClock clock;
  DriverSet d(clock, DriverProfile::kFlight);
  if (!d.open(cfg)) {
    std::fprintf(stderr, "preflight: flight needs gpio = \"libgpiod\"\n");
    return 1;
  }
  std::printf("%s", d.describe().c_str());
  const DriverReport& dr = d.report();
  fsw::DeviceSet dev = d.devices();
  CameraFacts cam;
  cam.open = dev.down_camera != nullptr;
  cam.configured_rate_hz = cfg.camera_rate_hz;
  std::vector<std::uint8_t> pixels;  // start-up only: one frame buffer for the grabs
  if (cam.open) pixels.resize(static_cast<std::size_t>(dev.down_camera->width()) * dev.down_camera->height());
  PoseFacts pose;
  pose.open = dr.pose_ok;
  CanFacts can;
  can.open = dr.can_ok;
  can.open_errno = dr.can_errno;
  fsw::dev::ImuSample imu[64];
  for (int i = 0; i < kPreflightWindowTicks; ++i) {
    if (d.pose() != nullptr) poll_pose(*d.pose(), pose);
    d.can_bus()->service();
    can.imu_samples += d.can_bus()->drain(imu, 64);
    fsw::dev::CameraFrameMeta meta;
    if (cam.open && dev.down_camera->grab(pixels.data(), pixels.size(), meta) == fsw::dev::DevStatus::kOk) {
      cam.meter.add(meta);
    }
    usleep(kPreflightTickUs);
  }
  pose.now_us = clock.now_us();
  can.now_us = pose.now_us;
  can.state = d.can_bus()->state();
  can.esc = d.can_bus()->esc_status();
  check_camera(cam, lim, report);
  check_can(can, lim, report);
  check_kill_line(read_kill_line(d.kill_line(), cfg.kill_line_offset >= 0, dr.gpio_errno), report);
  check_pose_link(pose, lim, report);
  report.print(stdout);
  return report.all_go() ? 0 : 1;
}

class FlightMode final : public fsw::exec::RunMode {
 public:
  const char* name() const override { return "flight"; }
  void add_options(CLI::App& cli) override {
    cli.add_option("--flight", path_, "fly with the real drivers described by this table (tables/hil/board.toml)");
    cli.add_flag("--preflight", preflight_,
                 "check the board and print GO/NO-GO per item, exit 0 only if all GO "
                 "(drivers table: --flight FILE, default <tables>/hil/board.toml)");
    cli.add_option("--sched-cpu", sched_cpus_, "with --flight: pin the scheduler thread to these CPUs (e.g. 1)");
    cli.add_option("--worker-cpus", worker_cpus_, "with --flight: pin every other thread (vision, logger) to these CPUs (e.g. 2-3)");
  }
  bool selected() const override { return !path_.empty() || preflight_; }
  int run(const fsw::AppRegistry& reg, fsw::ExecOptions& opt) override {
    if (preflight_) {
      const std::string table = path_.empty() ? std::string(opt.tables_dir) + "/hil/board.toml" : path_;
      return preflight(table, opt);
    }
    ThreadPlacement place;
    if (!parse_placement(sched_cpus_, place.sched) || !parse_placement(worker_cpus_, place.workers)) return 2;
    return run_with_drivers(reg, opt, path_, DriverProfile::kFlight, place);
  }

 private:
  static bool parse_placement(const std::string& text, CpuSet& out) {
    if (text.empty()) return true;
    if (parse_cpu_list(text.c_str(), out)) return true;
    std::fprintf(stderr, "fsw: '%s' is not a CPU list (e.g. 1, 2-3, 0,2)\n", text.c_str());
    return false;
  }
  std::string path_;
  std::string sched_cpus_;
  std::string worker_cpus_;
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

// Pre-flight go/no-go (fsw --preflight): what is checked and the rule for each line.
//
// Each check is a plain function from measured facts (structs below) to one report line, so
// every rule is tested without a board. The probes that measure the facts on the board (rlimits,
// sysfs, statvfs, the table manifest, the devices of a DriverSet) are in preflight_probe.cpp;
// the ones that read files take their root directory as a parameter for the same reason.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "fsw/devices.hpp"
#include "plat/can_bus.hpp"
#include "plat/gpio.hpp"

namespace plat {

// The approved tables: "<crc32 hex> <path relative to the tables directory>" per line, written
// by packaging/approve_tables.sh (docs/operations.md), read from the --tables directory.
constexpr const char* kTableManifestName = "tables.crc";

enum class PreflightItem : std::uint8_t {
  kRtPriority = 0,
  kMemlock,
  kCpuGovernor,
  kCamera,
  kCanLink,
  kMotorHeartbeat,
  kKillLine,
  kPoseLink,
  kTableCrc,
  kLogDisk,
  kCount,
};
const char* to_string(PreflightItem item);

struct PreflightLine {
  PreflightItem item = PreflightItem::kCount;
  bool go = false;
  char detail[160] = {0};
};

// One line per item, in a fixed array (no heap). GO only when every item was checked and is GO.
class PreflightReport {
 public:
  static constexpr std::size_t kCapacity = static_cast<std::size_t>(PreflightItem::kCount);
  // Records item's verdict; a second line for the same item replaces the first.
  void set(PreflightItem item, bool go, const char* fmt, ...) __attribute__((format(printf, 4, 5)));
  std::size_t size() const { return count_; }
  const PreflightLine& line(std::size_t i) const { return lines_[i]; }
  const PreflightLine* find(PreflightItem item) const;
  bool all_go() const;
  // "preflight: <item> GO|NO-GO: <detail>" per line, then "preflight: GO" or "preflight: NO-GO".
  void print(std::FILE* out) const;

 private:
  PreflightLine lines_[kCapacity];
  std::size_t count_ = 0;
};

// What the checks require. Defaults are the flight settings (docs/operations.md, "Pre-flight check").
struct PreflightLimits {
  int rt_priority = 50;                        // the scheduler's SCHED_FIFO priority (--rt-priority)
  std::uint64_t memlock_min_bytes = 64ull << 20;  // RLIMIT_MEMLOCK at least this (or unlimited)
  double camera_rate_min_fraction = 0.9;       // measured frame rate / configured rate
  std::uint32_t camera_min_frames = 5;         // frames needed to measure a rate at all
  std::uint32_t esc_status_max_age_us = 500000;  // motor controller heartbeat (ESC_STATUS) age
  std::uint32_t pose_max_age_us = 50000;       // newest pose's age (the table's pose_stale_after_us)
};

struct RtFacts {
  bool limit_known = false;
  std::uint64_t rtprio_limit = 0;  // RLIMIT_RTPRIO soft limit
  bool unlimited = false;          // RLIM_INFINITY
  bool fifo_probe_ok = false;      // SCHED_FIFO at the wanted priority was granted (and undone)
  int fifo_errno = 0;
};
void check_rt_priority(const RtFacts& f, const PreflightLimits& lim, PreflightReport& r);

struct MemlockFacts {
  bool limit_known = false;
  std::uint64_t limit_bytes = 0;  // RLIMIT_MEMLOCK soft limit
  bool unlimited = false;
  bool lock_probe_ok = false;     // mlockall(MCL_CURRENT) succeeded (and was undone)
  int lock_errno = 0;
};
void check_memlock(const MemlockFacts& f, const PreflightLimits& lim, PreflightReport& r);

struct GovernorFacts {
  std::uint32_t cpus = 0;               // cpuN directories seen
  std::uint32_t cpus_with_cpufreq = 0;  // of those, with a readable scaling_governor
  std::uint32_t cpus_not_performance = 0;
  int first_bad_cpu = -1;
  char first_bad_governor[32] = {0};
};
void check_cpu_governor(const GovernorFacts& f, PreflightReport& r);

// Frame-rate meter fed with every frame grab() returned during the listening window.
class CameraRateMeter {
 public:
  void add(const fsw::dev::CameraFrameMeta& m);
  std::uint32_t frames() const { return frames_; }
  std::uint32_t sequence_gaps() const { return gaps_; }
  // Frames per second between the first and the newest frame's mid-exposure time (0 if < 2).
  double rate_hz() const;

 private:
  std::uint32_t frames_ = 0;
  std::uint32_t gaps_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t first_us_ = 0;
  std::uint64_t last_us_ = 0;
};
struct CameraFacts {
  bool open = false;
  double configured_rate_hz = 0;
  CameraRateMeter meter;
};
void check_camera(const CameraFacts& f, const PreflightLimits& lim, PreflightReport& r);

struct CanFacts {
  bool open = false;
  int open_errno = 0;
  CanBusState state = CanBusState::kChannelDown;
  std::size_t imu_samples = 0;  // IMU samples drained during the listening window
  EscStatus esc{};              // newest ESC_STATUS heard
  std::uint64_t now_us = 0;     // when the window ended, same clock as esc.time_us
};
// The CAN link line (bus state, IMU heard) and the motor-controller heartbeat line.
void check_can(const CanFacts& f, const PreflightLimits& lim, PreflightReport& r);

struct KillLineFacts {
  bool configured = false;  // a libgpiod kill line offset in the drivers table
  bool open = false;
  int open_errno = 0;
  bool read_ok = false;
  bool asserted = false;    // read back: asserted = motors killed
};
// Reads the kill line back through the GpioLine seam (a closed line gives read_ok = false).
KillLineFacts read_kill_line(GpioLine* line, bool configured, int open_errno);
void check_kill_line(const KillLineFacts& f, PreflightReport& r);

struct PoseFacts {
  bool open = false;
  std::uint32_t samples = 0;
  std::uint64_t newest_time_us = 0;  // newest sample's time of validity
  std::uint64_t now_us = 0;
};
// Drains a pose source once; keeps the newest sample's time.
void poll_pose(fsw::dev::PoseSource& src, PoseFacts& f);
void check_pose_link(const PoseFacts& f, const PreflightLimits& lim, PreflightReport& r);

struct TableCrcFacts {
  bool manifest_found = false;
  bool manifest_malformed = false;
  std::uint32_t files = 0;       // entries in the manifest
  std::uint32_t mismatches = 0;  // file present, CRC differs
  std::uint32_t missing = 0;     // file not readable
  char first_bad[96] = {0};
};
void check_table_crcs(const TableCrcFacts& f, PreflightReport& r);

struct DiskFacts {
  bool known = false;
  int err = 0;
  std::uint64_t free_bytes = 0;    // available to an unprivileged writer
  std::uint64_t needed_bytes = 0;  // the logger store's cap (max_total_mb)
  char path[96] = {0};
};
void check_log_disk(const DiskFacts& f, PreflightReport& r);

// ---- probes (preflight_probe.cpp) ----
RtFacts probe_rt_priority(int priority);
MemlockFacts probe_memlock();
// Reads <cpu_dir>/cpuN/cpufreq/scaling_governor for N = 0.. (at most 256 CPUs).
GovernorFacts probe_cpu_governor(const char* cpu_dir);
// The manifest lists "<crc32 hex> <path relative to tables_dir>" per line, '#' comments; every
// file's CRC-32 (IEEE, as fsw::crc32 and gzip) must match. At most 128 entries.
TableCrcFacts probe_table_crcs(const char* tables_dir, const char* manifest_path);
// statvfs of the first existing directory on the way up from path (the log root need not exist).
DiskFacts probe_log_disk(const char* path, std::uint64_t needed_bytes);

}  // namespace plat

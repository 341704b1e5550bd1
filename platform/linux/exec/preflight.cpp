#include "preflight.hpp"

#include <cstdarg>
#include <cstring>

namespace plat {

const char* to_string(PreflightItem item) {
  switch (item) {
    case PreflightItem::kRtPriority: return "rt-priority";
    case PreflightItem::kMemlock: return "memlock";
    case PreflightItem::kCpuGovernor: return "cpu-governor";
    case PreflightItem::kCamera: return "camera";
    case PreflightItem::kCanLink: return "can-link";
    case PreflightItem::kMotorHeartbeat: return "motor-heartbeat";
    case PreflightItem::kKillLine: return "kill-line";
    case PreflightItem::kPoseLink: return "pose-link";
    case PreflightItem::kTableCrc: return "table-crc";
    case PreflightItem::kLogDisk: return "log-disk";
    case PreflightItem::kCount: break;
  }
  return "?";
}

void PreflightReport::set(PreflightItem item, bool go, const char* fmt, ...) {
  PreflightLine* l = nullptr;
  for (std::size_t i = 0; i < count_; ++i) {
    if (lines_[i].item == item) l = &lines_[i];
  }
  if (l == nullptr) {
    if (count_ >= kCapacity || item == PreflightItem::kCount) return;
    l = &lines_[count_++];
  }
  l->item = item;
  l->go = go;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(l->detail, sizeof(l->detail), fmt, ap);
  va_end(ap);
}

const PreflightLine* PreflightReport::find(PreflightItem item) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (lines_[i].item == item) return &lines_[i];
  }
  return nullptr;
}

bool PreflightReport::all_go() const {
  if (count_ != kCapacity) return false;  // an item not checked is not a GO
  for (std::size_t i = 0; i < count_; ++i) {
    if (!lines_[i].go) return false;
  }
  return true;
}

void PreflightReport::print(std::FILE* out) const {
  for (std::size_t i = 0; i < count_; ++i) {
    std::fprintf(out, "preflight: %-15s %-5s %s\n", to_string(lines_[i].item), lines_[i].go ? "GO" : "NO-GO",
                 lines_[i].detail);
  }
  for (std::size_t k = 0; k < kCapacity; ++k) {
    const auto item = static_cast<PreflightItem>(k);
    if (find(item) == nullptr) std::fprintf(out, "preflight: %-15s NO-GO not checked\n", to_string(item));
  }
  std::fprintf(out, "preflight: %s\n", all_go() ? "GO" : "NO-GO");
}

void check_rt_priority(const RtFacts& f, const PreflightLimits& lim, PreflightReport& r) {
  if (f.fifo_probe_ok) {
    r.set(PreflightItem::kRtPriority, true, "SCHED_FIFO %d granted", lim.rt_priority);
    return;
  }
  if (!f.limit_known) {
    r.set(PreflightItem::kRtPriority, false, "RLIMIT_RTPRIO unreadable, SCHED_FIFO %d refused (errno %d)",
          lim.rt_priority, f.fifo_errno);
    return;
  }
  r.set(PreflightItem::kRtPriority, false, "SCHED_FIFO %d refused (errno %d), RLIMIT_RTPRIO %s%llu (LimitRTPRIO=)",
        lim.rt_priority, f.fifo_errno, f.unlimited ? "unlimited " : "",
        static_cast<unsigned long long>(f.unlimited ? 0 : f.rtprio_limit));
}

void check_memlock(const MemlockFacts& f, const PreflightLimits& lim, PreflightReport& r) {
  const unsigned long long mib = f.limit_bytes >> 20;
  const unsigned long long need_mib = lim.memlock_min_bytes >> 20;
  if (!f.limit_known) {
    r.set(PreflightItem::kMemlock, false, "RLIMIT_MEMLOCK unreadable");
    return;
  }
  const bool limit_ok = f.unlimited || f.limit_bytes >= lim.memlock_min_bytes;
  if (!limit_ok) {
    r.set(PreflightItem::kMemlock, false, "RLIMIT_MEMLOCK %llu MiB < %llu MiB (LimitMEMLOCK=)", mib, need_mib);
    return;
  }
  if (!f.lock_probe_ok) {
    r.set(PreflightItem::kMemlock, false, "mlockall refused (errno %d)", f.lock_errno);
    return;
  }
  if (f.unlimited) {
    r.set(PreflightItem::kMemlock, true, "RLIMIT_MEMLOCK unlimited, mlockall ok");
  } else {
    r.set(PreflightItem::kMemlock, true, "RLIMIT_MEMLOCK %llu MiB >= %llu MiB, mlockall ok", mib, need_mib);
  }
}

void check_cpu_governor(const GovernorFacts& f, PreflightReport& r) {
  if (f.cpus == 0) {
    r.set(PreflightItem::kCpuGovernor, false, "no CPU found under sysfs");
    return;
  }
  if (f.cpus_with_cpufreq == 0) {
    // No frequency scaling at all: the clock cannot be lowered under the flight software.
    r.set(PreflightItem::kCpuGovernor, true, "%u CPUs, no cpufreq (fixed clock)", f.cpus);
    return;
  }
  if (f.cpus_not_performance > 0) {
    r.set(PreflightItem::kCpuGovernor, false, "%u of %u CPUs not 'performance' (cpu%d: %s)", f.cpus_not_performance,
          f.cpus_with_cpufreq, f.first_bad_cpu, f.first_bad_governor);
    return;
  }
  r.set(PreflightItem::kCpuGovernor, true, "%u CPUs 'performance'", f.cpus_with_cpufreq);
}

void CameraRateMeter::add(const fsw::dev::CameraFrameMeta& m) {
  if (frames_ == 0) {
    first_us_ = m.exposure_mid_us;
  } else if (m.sequence != last_sequence_ + 1u) {
    ++gaps_;
  }
  last_sequence_ = m.sequence;
  last_us_ = m.exposure_mid_us;
  ++frames_;
}

double CameraRateMeter::rate_hz() const {
  if (frames_ < 2 || last_us_ <= first_us_) return 0.0;
  return static_cast<double>(frames_ - 1) * 1e6 / static_cast<double>(last_us_ - first_us_);
}

void check_camera(const CameraFacts& f, const PreflightLimits& lim, PreflightReport& r) {
  if (!f.open) {
    r.set(PreflightItem::kCamera, false, "not open");
    return;
  }
  const double rate = f.meter.rate_hz();
  const double need = f.configured_rate_hz * lim.camera_rate_min_fraction;
  if (f.meter.frames() < lim.camera_min_frames) {
    r.set(PreflightItem::kCamera, false, "open, %u frames in the window (need %u)", f.meter.frames(),
          lim.camera_min_frames);
    return;
  }
  r.set(PreflightItem::kCamera, rate >= need, "%.1f Hz measured, need %.1f Hz (%u frames, %u sequence gaps)", rate,
        need, f.meter.frames(), f.meter.sequence_gaps());
}

void check_can(const CanFacts& f, const PreflightLimits& lim, PreflightReport& r) {
  if (!f.open) {
    r.set(PreflightItem::kCanLink, false, "socket not open (errno %d)", f.open_errno);
  } else {
    const bool ok = f.state == CanBusState::kOk && f.imu_samples > 0;
    r.set(PreflightItem::kCanLink, ok, "bus %s, %zu IMU samples", to_string(f.state), f.imu_samples);
  }
  if (!f.esc.valid) {
    r.set(PreflightItem::kMotorHeartbeat, false, "no ESC_STATUS heard");
    return;
  }
  const std::uint64_t age = f.now_us >= f.esc.time_us ? f.now_us - f.esc.time_us : 0;
  const bool fresh = age <= lim.esc_status_max_age_us;
  const bool ok = fresh && !f.esc.fault && !f.esc.armed;
  r.set(PreflightItem::kMotorHeartbeat, ok, "ESC_STATUS %.0f ms old (max %.0f), %s, %s, %.1f V", age * 1e-3,
        lim.esc_status_max_age_us * 1e-3, f.esc.fault ? "FAULT" : "no fault", f.esc.armed ? "ARMED" : "disarmed",
        static_cast<double>(f.esc.bus_voltage_v));
}

KillLineFacts read_kill_line(GpioLine* line, bool configured, int open_errno) {
  KillLineFacts f;
  f.configured = configured;
  f.open_errno = open_errno;
  if (line == nullptr || !line->is_open()) return f;
  f.open = true;
  bool asserted = false;
  f.read_ok = line->get(asserted) == fsw::dev::DevStatus::kOk;
  f.asserted = f.read_ok && asserted;
  return f;
}

void check_kill_line(const KillLineFacts& f, PreflightReport& r) {
  if (!f.configured) {
    r.set(PreflightItem::kKillLine, false, "no kill line in the drivers table");
  } else if (!f.open) {
    r.set(PreflightItem::kKillLine, false, "not open (errno %d): arming refused", f.open_errno);
  } else if (!f.read_ok) {
    r.set(PreflightItem::kKillLine, false, "open, read back failed");
  } else {
    r.set(PreflightItem::kKillLine, f.asserted, "open, reads %s", f.asserted ? "asserted (motors killed)" : "RELEASED");
  }
}

void poll_pose(fsw::dev::PoseSource& src, PoseFacts& f) {
  fsw::dev::PoseSample p;
  if (src.poll(p) == fsw::dev::DevStatus::kOk) {
    ++f.samples;
    if (p.time_us > f.newest_time_us) f.newest_time_us = p.time_us;
  }
}

void check_pose_link(const PoseFacts& f, const PreflightLimits& lim, PreflightReport& r) {
  if (!f.open) {
    r.set(PreflightItem::kPoseLink, false, "socket not open");
    return;
  }
  if (f.samples == 0) {
    r.set(PreflightItem::kPoseLink, false, "no pose received");
    return;
  }
  const std::uint64_t age = f.now_us >= f.newest_time_us ? f.now_us - f.newest_time_us : 0;
  r.set(PreflightItem::kPoseLink, age <= lim.pose_max_age_us, "newest pose %.1f ms old (max %.1f), %u samples",
        age * 1e-3, lim.pose_max_age_us * 1e-3, f.samples);
}

void check_table_crcs(const TableCrcFacts& f, PreflightReport& r) {
  if (!f.manifest_found) {
    r.set(PreflightItem::kTableCrc, false, "no table manifest");
  } else if (f.manifest_malformed) {
    r.set(PreflightItem::kTableCrc, false, "manifest malformed near '%s'", f.first_bad);
  } else if (f.files == 0) {
    r.set(PreflightItem::kTableCrc, false, "manifest lists no table");
  } else if (f.mismatches > 0 || f.missing > 0) {
    r.set(PreflightItem::kTableCrc, false, "%u of %u differ, %u missing (first: %s)", f.mismatches, f.files,
          f.missing, f.first_bad);
  } else {
    r.set(PreflightItem::kTableCrc, true, "%u tables match the manifest", f.files);
  }
}

void check_log_disk(const DiskFacts& f, PreflightReport& r) {
  if (!f.known) {
    r.set(PreflightItem::kLogDisk, false, "%s: statvfs failed (errno %d)", f.path, f.err);
    return;
  }
  r.set(PreflightItem::kLogDisk, f.free_bytes >= f.needed_bytes, "%s: %llu MiB free, log cap %llu MiB", f.path,
        static_cast<unsigned long long>(f.free_bytes >> 20), static_cast<unsigned long long>(f.needed_bytes >> 20));
}

}  // namespace plat

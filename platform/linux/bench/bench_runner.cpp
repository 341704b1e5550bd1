#include "bench_runner.hpp"

#include <time.h>

#include <cerrno>

#include "plat/bench_can.hpp"
#include "plat/pose_udp.hpp"

namespace plat {

using fsw::dev::DevStatus;

BenchRunner::BenchRunner(BenchWorld& world, const BenchLinkConfig& cfg) : world_(world), cfg_(cfg) {}

bool BenchRunner::open() {
  if (pose_sock_.open(Endpoint::loopback(0)) != NetStatus::kOk) return false;
  if (cfg_.socketcan) {
    std::unique_ptr<FdCanChannel> c(new FdCanChannel);
    if (c->open_socketcan(cfg_.can_interface.c_str()) != CanIo::kOk) return false;
    can_ = std::move(c);
  } else {
    std::unique_ptr<UdpCanChannel> c(new UdpCanChannel);
    if (c->open(Endpoint::loopback(cfg_.bench_can_port), cfg_.fsw_can) != CanIo::kOk) return false;
    can_ = std::move(c);
  }
  if (cam_tx_.open(Endpoint::loopback(0), cfg_.fsw_camera) != NetStatus::kOk) return false;
  fsw::dev::CameraSource* cam = world_.camera();
  if (cam != nullptr) frame_.assign(static_cast<std::size_t>(cam->width()) * cam->height(), 0);
  return true;
}

void BenchRunner::send_pose() {
  // A late step may have produced several pose samples: send each (bounded), like the mocap.
  for (int i = 0; i < 16; ++i) {
    fsw::dev::PoseSample s;
    if (world_.pose().poll(s) != DevStatus::kOk) return;  // sim dropouts are the world's business
    if (cut_.pose) {
      ++counters_.pose_withheld;
      continue;
    }
    PosePacket p;
    p.frame_number = s.frame_number;
    p.source_time_us = s.time_us;
    for (int k = 0; k < 3; ++k) p.position_m[k] = s.position_m[k];
    for (int k = 0; k < 4; ++k) p.quat_wxyz[k] = s.quat_wxyz[k];
    std::uint8_t buf[kPosePacketBytes];
    encode_pose_packet(p, buf);
    if (pose_sock_.send_to(cfg_.fsw_pose, buf, sizeof buf) == NetStatus::kOk) {
      ++counters_.pose_sent;
    } else {
      ++counters_.send_errors;
    }
  }
}

void BenchRunner::send_imu() {
  const std::size_t n = world_.imu().drain(imu_buf_, sizeof imu_buf_ / sizeof imu_buf_[0]);
  if (cut_.imu) {
    counters_.imu_samples_withheld += static_cast<std::uint32_t>(n);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    can_frame fr[2];
    const int k = can::make_imu_frames(imu_buf_[i], imu_counter_++, fr);
    for (int j = 0; j < k; ++j) {
      if (can_->write(fr[j]) == CanIo::kOk) {
        ++counters_.imu_frames_sent;
      } else {
        ++counters_.send_errors;
      }
    }
  }
}

void BenchRunner::send_camera(std::uint64_t t_us) {
  fsw::dev::CameraSource* cam = world_.camera();
  if (cam == nullptr || frame_.empty()) return;
  fsw::dev::CameraFrameMeta meta{};
  if (cam->grab(frame_.data(), frame_.size(), meta) != DevStatus::kOk) return;
  if (cut_.camera) {
    ++counters_.camera_frames_withheld;
    return;
  }
  if (cam_tx_.send_frame(frame_.data(), cam->width(), cam->height(), meta, t_us) == NetStatus::kOk) {
    ++counters_.camera_frames_sent;
  } else {
    ++counters_.send_errors;
  }
}

void BenchRunner::set_link_cut(const BenchLinkCut& cut) {
  if (cut.any() && !cut_.any()) ++counters_.link_cuts;
  if (!cut.any() && cut_.any()) ++counters_.link_restores;
  cut_ = cut;
}

void BenchRunner::service_fsw_frames(std::uint64_t t_us) {
  for (int i = 0; i < 64; ++i) {
    can_frame f{};
    const CanIo r = can_->read(f);
    if (r == CanIo::kNoFrame || r == CanIo::kError || r == CanIo::kNotOpen) break;
    if (r == CanIo::kBadFrame) {
      ++counters_.malformed_from_fsw;
      continue;
    }
    fsw::dev::AttitudeCommand cmd{};
    switch (can::decode_fsw_frame(f, cmd)) {
      case can::FswFrame::kAttCmd:
        cmd.time_us = t_us;
        (void)world_.attitude().send(cmd);
        ++counters_.att_cmds;
        if (counters_.first_att_cmd_us == 0) counters_.first_att_cmd_us = t_us;
        counters_.last_att_cmd_us = t_us;
        break;
      case can::FswFrame::kEscKill:
        (void)world_.motor().cut();
        ++counters_.kills;
        break;
      case can::FswFrame::kEscArm:
        (void)world_.motor().arm();
        ++counters_.arms;
        break;
      case can::FswFrame::kMalformed:
        ++counters_.malformed_from_fsw;
        break;
      case can::FswFrame::kOther:
        break;
    }
  }
}

void BenchRunner::step(std::uint64_t t_us) {
  for (std::uint64_t& v : stage_us_) v = 0;
  std::uint64_t& t_fsw = stage_us_[static_cast<int>(LoopStage::kFswFrames)];
  std::uint64_t& t_world = stage_us_[static_cast<int>(LoopStage::kWorld)];
  std::uint64_t& t_links = stage_us_[static_cast<int>(LoopStage::kLinks)];
  std::uint64_t m0 = MonotonicClock::raw_us();
  service_fsw_frames(t_us);
  std::uint64_t m1 = MonotonicClock::raw_us();
  t_fsw += m1 - m0;
  // After a late step (a camera render), walk the world up to now in step_us increments so
  // every pose and IMU sample of the gap still goes out, stamped with its own time. Bounded:
  // a gap beyond 100 steps is integrated in one advance (the world steps at 1 kHz inside).
  std::uint64_t tt = last_t_us_;
  for (int i = 0; i < 100 && tt + cfg_.step_us < t_us; ++i) {
    tt += cfg_.step_us;
    m0 = m1;
    world_.advance_to(tt);
    m1 = MonotonicClock::raw_us();
    t_world += m1 - m0;
    send_pose();
    send_imu();
    m0 = m1;
    m1 = MonotonicClock::raw_us();
    t_links += m1 - m0;
  }
  m0 = m1;
  world_.advance_to(t_us);
  m1 = MonotonicClock::raw_us();
  t_world += m1 - m0;
  last_t_us_ = t_us;
  send_pose();
  send_imu();
  send_camera(t_us);
  if (t_us >= next_esc_us_) {
    const bool armed = world_.motor().armed();
    if (can_->write(can::make_esc_status(armed, false, esc_counter_++, 16.8)) != CanIo::kOk) ++counters_.send_errors;
    next_esc_us_ = t_us + cfg_.esc_status_period_us;
  }
  t_links += MonotonicClock::raw_us() - m1;
  ++counters_.steps;
}

void BenchRunner::run(const std::atomic<bool>* stop, StepHook hook, void* user) {
  MonotonicClock clock;
  const std::uint64_t epoch_us = MonotonicClock::raw_us() - clock.now_us();
  // In this (the stepping) thread: the counters are per thread.
  probe_ok_ = probe_.open();
  ThreadCounters before = probe_.read();
  std::uint64_t t = 0;
  std::uint64_t oversleep_us = 0;
  while (t <= cfg_.max_duration_us && !(stop != nullptr && stop->load()) && !world_.finished(t)) {
    const std::uint64_t step_t = t;
    step(t);
    const std::uint64_t h0 = MonotonicClock::raw_us();
    const bool done = hook != nullptr && hook(user, t);
    stage_us_[static_cast<int>(LoopStage::kHook)] = MonotonicClock::raw_us() - h0;
    t += cfg_.step_us;
    const std::uint64_t now = clock.now_us();
    LoopSample ls;
    ls.t_us = step_t;
    ls.late_us = now > t ? now - t : 0;
    ls.oversleep_us = oversleep_us;
    for (int i = 0; i < static_cast<int>(LoopStage::kCount); ++i) ls.stage_us[i] = stage_us_[i];
    const ThreadCounters after = probe_.read();
    ThreadProbe::delta(before, after, ls);
    before = after;
    stalls_.record(ls);
    if (done) break;
    if (now > t) {
      ++counters_.overruns;  // late: the world integrates up to now; no catch-up burst of steps
      const std::uint64_t late = now - t;
      if (late > counters_.max_late_us) counters_.max_late_us = late;
      if (late > cfg_.pose_deadline_us) ++counters_.pose_deadline_misses;
      // Still sleep a little before the next step: a SCHED_FIFO thread that never sleeps while
      // late uses its CPU up to the kernel's RT limit (950 ms/s), and then RT throttling stalls
      // every real-time thread on that CPU -- fsw's scheduler included -- for tens of ms.
      t = now + cfg_.min_sleep_after_overrun_us;
    }
    const std::uint64_t wake = epoch_us + t;  // absolute: the probe's reads above do not shift it
    timespec ts{static_cast<time_t>(wake / 1000000u), static_cast<long>((wake % 1000000u) * 1000u)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      if (stop != nullptr && stop->load()) break;
    }
    const std::uint64_t woke = MonotonicClock::raw_us();
    oversleep_us = woke > wake ? woke - wake : 0;
  }
}

}  // namespace plat

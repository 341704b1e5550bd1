#include "sim_bench_world.hpp"

#include <cmath>
#include <cstring>

namespace plat {

using fsw::dev::DevStatus;

BenchCamera::~BenchCamera() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool BenchCamera::init(const sim::Scenario& sc, std::string* err) {
  if (!renderer_.init(sc, err)) return false;
  w_ = static_cast<std::uint16_t>(renderer_.width());
  h_ = static_cast<std::uint16_t>(renderer_.height());
  work_.assign(renderer_.frame_bytes(), 0);
  ready_.assign(renderer_.frame_bytes(), 0);
  thread_ = std::thread(&BenchCamera::loop, this);
  return true;
}

void BenchCamera::post(const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& p_wb, double exposure_us,
                       std::uint32_t seq, std::uint64_t mid_us) {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (job_pending_) ++skipped_;  // the renderer is behind: the newest exposure wins
    job_ = Job{R_wb, p_wb, exposure_us, seq, mid_us};
    job_pending_ = true;
  }
  cv_.notify_one();
}

void BenchCamera::loop() {
  for (;;) {
    Job j;
    {
      std::unique_lock<std::mutex> lk(mu_);
      cv_.wait(lk, [&] { return job_pending_ || stop_; });
      if (stop_) return;
      j = job_;
      job_pending_ = false;
    }
    if (!renderer_.render_body(j.R, j.p, j.exposure_us, j.seq, work_.data(), work_.size())) continue;
    std::lock_guard<std::mutex> lk(mu_);
    ready_.swap(work_);
    ready_valid_ = true;
    ready_meta_.exposure_mid_us = j.mid_us;
    ready_meta_.exposure_us = static_cast<std::uint32_t>(std::llround(j.exposure_us));
    ready_meta_.sequence = j.seq;
    ready_meta_.width = w_;
    ready_meta_.height = h_;
  }
}

DevStatus BenchCamera::grab(std::uint8_t* pixels, std::size_t capacity, fsw::dev::CameraFrameMeta& meta) {
  std::lock_guard<std::mutex> lk(mu_);
  if (pixels == nullptr || capacity < ready_.size()) return DevStatus::kError;
  if (!ready_valid_) return DevStatus::kNoData;
  std::memcpy(pixels, ready_.data(), ready_.size());
  meta = ready_meta_;
  ready_valid_ = false;
  return DevStatus::kOk;
}

std::uint32_t BenchCamera::frames_skipped() const {
  std::lock_guard<std::mutex> lk(mu_);
  return skipped_;
}

bool SimBenchWorld::init(const sim::Scenario& sc, std::string* err) {
  // The world's own renderer stays off: the bench camera renders on its thread (see header).
  if (!world_.init(sc, err, false)) return false;
  has_camera_ = sc.camera.present;
  camera_rate_hz_ = sc.camera.rate_hz > 0 ? sc.camera.rate_hz : 30.0;
  if (has_camera_ && !camera_.init(sc, err)) return false;
  pose_.reset(new sim::SimPoseSource(world_));
  imu_.reset(new sim::SimImuSource(world_));
  att_.reset(new sim::SimAttitudeSink(world_));
  motor_.reset(new sim::SimMotorSwitch(world_));
  return true;
}

void SimBenchWorld::advance_to(std::uint64_t t_us) {
  world_.advance_to(t_us);
  if (!has_camera_ || world_.now_us() < next_frame_us_) return;
  ++cam_k_;
  next_frame_us_ = static_cast<std::uint64_t>(std::llround(static_cast<double>(cam_k_) * 1e6 / camera_rate_hz_));
  const sim::VehicleState& v = world_.truth();
  camera_.post(v.q_wb.toRotationMatrix(), v.p_w, world_.exposure_us_at(world_.now_us()),
               static_cast<std::uint32_t>(cam_k_), world_.now_us());
}

}  // namespace plat

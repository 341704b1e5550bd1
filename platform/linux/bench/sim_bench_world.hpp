// BenchWorld over the sim engineer's world (platform/sim), stepped by BenchRunner in real time.
// Only bench_sim links this; the flight build never does.
//
// The camera is rendered on its own thread with a private sim::Renderer: rendering a 640x480
// frame takes tens of milliseconds, and doing it inside the 1 kHz step would hold back the
// pose and IMU streams long enough for the flight software to (rightly) call the pose stale.
// Frames are taken at the scenario's camera rate from the true pose at mid-exposure, exactly
// what the world's own camera does; the newest frame wins if rendering falls behind (counted).
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench_runner.hpp"
#include "renderer.hpp"
#include "scenario.hpp"
#include "sim_devices.hpp"
#include "world.hpp"

namespace plat {

class BenchCamera final : public fsw::dev::CameraSource {
 public:
  ~BenchCamera() override;
  bool init(const sim::Scenario& sc, std::string* err);
  // Main thread: a frame was exposed now (mid-exposure) at this body pose.
  void post(const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& p_wb, double exposure_us, std::uint32_t seq,
            std::uint64_t mid_us);
  std::uint16_t width() const override { return w_; }
  std::uint16_t height() const override { return h_; }
  fsw::dev::DevStatus grab(std::uint8_t* pixels, std::size_t capacity, fsw::dev::CameraFrameMeta& meta) override;
  std::uint32_t frames_skipped() const;

 private:
  void loop();
  struct Job {
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    double exposure_us;
    std::uint32_t seq;
    std::uint64_t mid_us;
  };
  sim::Renderer renderer_;
  std::uint16_t w_ = 0, h_ = 0;
  std::vector<std::uint8_t> work_, ready_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool job_pending_ = false, stop_ = false, ready_valid_ = false;
  Job job_{};
  fsw::dev::CameraFrameMeta ready_meta_{};
  std::uint32_t skipped_ = 0;
  std::thread thread_;
};

class SimBenchWorld final : public BenchWorld {
 public:
  bool init(const sim::Scenario& sc, std::string* err);
  void advance_to(std::uint64_t t_us) override;
  fsw::dev::PoseSource& pose() override { return *pose_; }
  fsw::dev::ImuSource& imu() override { return *imu_; }
  fsw::dev::CameraSource* camera() override { return has_camera_ ? &camera_ : nullptr; }
  fsw::dev::AttitudeSink& attitude() override { return *att_; }
  fsw::dev::MotorSwitch& motor() override { return *motor_; }
  bool finished(std::uint64_t) override { return false; }  // the bench's ground script decides
  sim::World& world() { return world_; }
  std::uint32_t camera_frames_skipped() const { return camera_.frames_skipped(); }

 private:
  sim::World world_;
  BenchCamera camera_;
  bool has_camera_ = false;
  double camera_rate_hz_ = 30.0;
  std::uint64_t cam_k_ = 0;
  std::uint64_t next_frame_us_ = 0;
  std::unique_ptr<sim::SimPoseSource> pose_;
  std::unique_ptr<sim::SimImuSource> imu_;
  std::unique_ptr<sim::SimAttitudeSink> att_;
  std::unique_ptr<sim::SimMotorSwitch> motor_;
};

}  // namespace plat

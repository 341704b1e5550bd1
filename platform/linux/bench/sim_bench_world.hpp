// BenchWorld over the sim engineer's world (platform/sim): the world and its fsw::dev shells,
// stepped by BenchRunner in real time. Only bench_sim links this; the flight build never does.
#pragma once

#include <memory>
#include <string>

#include "bench_runner.hpp"
#include "scenario.hpp"
#include "sim_devices.hpp"
#include "world.hpp"

namespace plat {

class SimBenchWorld final : public BenchWorld {
 public:
  bool init(const sim::Scenario& sc, std::string* err);
  void advance_to(std::uint64_t t_us) override { world_.advance_to(t_us); }
  fsw::dev::PoseSource& pose() override { return *pose_; }
  fsw::dev::ImuSource& imu() override { return *imu_; }
  fsw::dev::CameraSource* camera() override { return world_.camera_present() ? cam_.get() : nullptr; }
  fsw::dev::AttitudeSink& attitude() override { return *att_; }
  fsw::dev::MotorSwitch& motor() override { return *motor_; }
  bool finished(std::uint64_t) override { return false; }  // the bench's ground script decides
  sim::World& world() { return world_; }

 private:
  sim::World world_;
  std::unique_ptr<sim::SimPoseSource> pose_;
  std::unique_ptr<sim::SimImuSource> imu_;
  std::unique_ptr<sim::SimCamera> cam_;
  std::unique_ptr<sim::SimAttitudeSink> att_;
  std::unique_ptr<sim::SimMotorSwitch> motor_;
};

}  // namespace plat

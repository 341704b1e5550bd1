// fsw::dev implementations over the simulated world for the SIL runner: each forwards to the
// sim::World accessor of the same name (the world owns noise, latency and queues).
#pragma once

#include "fsw/app.hpp"
#include "plat/udp_socket.hpp"
#include "sim_devices.hpp"
#include "world.hpp"

namespace sil {

class SimPose final : public fsw::dev::PoseSource {
 public:
  explicit SimPose(sim::World& w) : w_(w) {}
  fsw::dev::DevStatus poll(fsw::dev::PoseSample& out) override { return w_.poll_pose(out); }
 private:
  sim::World& w_;
};

class SimImu final : public fsw::dev::ImuSource {
 public:
  explicit SimImu(sim::World& w) : w_(w) {}
  std::size_t drain(fsw::dev::ImuSample* out, std::size_t cap) override { return w_.drain_imu(out, cap); }
  std::uint32_t dropped_count() const override { return w_.imu_dropped(); }
 private:
  sim::World& w_;
};

class SimAttitude final : public fsw::dev::AttitudeSink {
 public:
  explicit SimAttitude(sim::World& w) : w_(w) {}
  fsw::dev::DevStatus send(const fsw::dev::AttitudeCommand& c) override { return w_.command_attitude(c); }
 private:
  sim::World& w_;
};

class SimMotor final : public fsw::dev::MotorSwitch {
 public:
  explicit SimMotor(sim::World& w) : w_(w) {}
  fsw::dev::DevStatus arm() override { return w_.arm(); }
  fsw::dev::DevStatus cut() override { return w_.cut(); }
  bool armed() const override { return w_.armed(); }
 private:
  sim::World& w_;
};

class SimCamera final : public fsw::dev::CameraSource {
 public:
  explicit SimCamera(sim::World& w) : w_(w) {}
  std::uint16_t width() const override { return w_.camera_width(); }
  std::uint16_t height() const override { return w_.camera_height(); }
  fsw::dev::DevStatus grab(std::uint8_t* px, std::size_t cap, fsw::dev::CameraFrameMeta& meta) override {
    return w_.grab_frame(px, cap, meta);
  }
 private:
  sim::World& w_;
};

// The vision worker's fault seam over the world's [[faults]] (vision_hang, vision_throw).
// Called on the worker's thread: reads only the schedule's atomic state.
class SimVisionWorkerFault final : public fsw::dev::WorkerFaultSeam {
 public:
  explicit SimVisionWorkerFault(sim::World& w) : w_(w) {}
  fsw::dev::WorkerFault at_run(std::uint64_t, std::uint64_t& hang_until_us) override {
    const sim::FaultSchedule& f = w_.faults();
    if (f.active(sim::FaultKind::kVisionHang)) {
      hang_until_us = f.vision_hang_end_us();
      return fsw::dev::WorkerFault::kHang;
    }
    return f.active(sim::FaultKind::kVisionThrow) ? fsw::dev::WorkerFault::kThrow : fsw::dev::WorkerFault::kNone;
  }
 private:
  sim::World& w_;
};

class SimDevices {
 public:
  explicit SimDevices(sim::World& w)
      : pose_(w), imu_(w), nav_imu_(w), range_(w), baro_(w), att_(w), motor_(w), cam_(w), vision_fault_(w), w_(w) {}
  fsw::DeviceSet device_set() {
    fsw::DeviceSet d;
    d.pose = &pose_;
    d.imu = &imu_;
    d.nav_imu = &nav_imu_;
    d.range = &range_;
    d.baro = &baro_;
    d.attitude = &att_;
    d.motor = &motor_;
    // The ground links of a --realtime run (lockstep runs do not start ci and to).
    d.command_uplink = &uplink_;
    d.telemetry_downlink = &downlink_;
    d.vision_worker_fault = &vision_fault_;
    if (w_.camera_present()) {
      if (w_.scenario().camera.mount == sim::MountKind::kForward) {
        d.forward_camera = &cam_;
      } else {
        d.down_camera = &cam_;
      }
    }
    return d;
  }

 private:
  SimPose pose_;
  SimImu imu_;
  sim::SimNavImuSource nav_imu_;
  sim::SimRangeSource range_;
  sim::SimBaroSource baro_;
  SimAttitude att_;
  SimMotor motor_;
  SimCamera cam_;
  SimVisionWorkerFault vision_fault_;
  plat::UdpDatagramPort uplink_;
  plat::UdpDatagramPort downlink_;
  sim::World& w_;
};

}  // namespace sil

// fsw::dev implementations backed by the simulated world. Thin shells: all behaviour (noise,
// latency, dropouts, rendering, the inner loop, the kill line) lives in World. None of these
// allocate or throw after construction.
#pragma once

#include <fsw/devices.hpp>

#include "world.hpp"

namespace sim {

// Motion-capture stand-in: pose at the scenario's rate with noise, latency and dropouts.
class SimPoseSource final : public fsw::dev::PoseSource {
 public:
  explicit SimPoseSource(World& w) : w_(w) {}
  fsw::dev::DevStatus poll(fsw::dev::PoseSample& out) override;

 private:
  World& w_;
};

// Accelerometer (+ optional gyro) at 500 or 1000 Hz with noise, bias, vibration and contacts.
class SimImuSource final : public fsw::dev::ImuSource {
 public:
  explicit SimImuSource(World& w) : w_(w) {}
  std::size_t drain(fsw::dev::ImuSample* out, std::size_t capacity) override;
  std::uint32_t dropped_count() const override;

 private:
  World& w_;
};

// The estimator's reader of the same IMU stream (its own queue in the world).
class SimNavImuSource final : public fsw::dev::ImuSource {
 public:
  explicit SimNavImuSource(World& w) : w_(w) {}
  std::size_t drain(fsw::dev::ImuSample* out, std::size_t capacity) override { return w_.drain_nav_imu(out, capacity); }
  std::uint32_t dropped_count() const override { return w_.nav_imu_dropped(); }

 private:
  World& w_;
};

// Downward range sensor: ray cast along -z body against floor and boxes, with noise, window
// and dropouts. kNotOpen if the scenario has none (range.present = false).
class SimRangeSource final : public fsw::dev::RangeSource {
 public:
  explicit SimRangeSource(World& w) : w_(w) {}
  fsw::dev::DevStatus poll(fsw::dev::RangeSample& out) override { return w_.poll_range(out); }

 private:
  World& w_;
};

// Barometric altimeter with offset, drift, noise and dropouts (baro.present = false: kNotOpen).
class SimBaroSource final : public fsw::dev::BaroSource {
 public:
  explicit SimBaroSource(World& w) : w_(w) {}
  fsw::dev::DevStatus poll(fsw::dev::BaroSample& out) override { return w_.poll_baro(out); }

 private:
  World& w_;
};

// Camera: renders the vehicle's pose at each frame's mid-exposure time through the mount.
// kNotOpen if the scenario has no camera (camera.present = false).
class SimCamera final : public fsw::dev::CameraSource {
 public:
  explicit SimCamera(World& w) : w_(w) {}
  std::uint16_t width() const override { return w_.camera_width(); }
  std::uint16_t height() const override { return w_.camera_height(); }
  fsw::dev::DevStatus grab(std::uint8_t* pixels, std::size_t capacity_bytes, fsw::dev::CameraFrameMeta& meta) override;

 private:
  World& w_;
};

// Setpoints into the aircraft's inner attitude loop. Non-finite fields: kError, counted, and
// the inner loop keeps its last good setpoint. Out-of-range values are clamped and counted.
class SimAttitudeSink final : public fsw::dev::AttitudeSink {
 public:
  explicit SimAttitudeSink(World& w) : w_(w) {}
  fsw::dev::DevStatus send(const fsw::dev::AttitudeCommand& cmd) override;

 private:
  World& w_;
};

// Kill line. cut() always works and latches; the rotors spin down with their lag.
class SimMotorSwitch final : public fsw::dev::MotorSwitch {
 public:
  explicit SimMotorSwitch(World& w) : w_(w) {}
  fsw::dev::DevStatus arm() override;
  fsw::dev::DevStatus cut() override;
  bool armed() const override;

 private:
  World& w_;
};

}  // namespace sim

#include "sim_devices.hpp"

namespace sim {

fsw::dev::DevStatus SimPoseSource::poll(fsw::dev::PoseSample& out) { return w_.poll_pose(out); }

std::size_t SimImuSource::drain(fsw::dev::ImuSample* out, std::size_t capacity) { return w_.drain_imu(out, capacity); }
std::uint32_t SimImuSource::dropped_count() const { return w_.imu_dropped(); }

fsw::dev::DevStatus SimCamera::grab(std::uint8_t* pixels, std::size_t capacity_bytes, fsw::dev::CameraFrameMeta& meta) {
  return w_.grab_frame(pixels, capacity_bytes, meta);
}

fsw::dev::DevStatus SimAttitudeSink::send(const fsw::dev::AttitudeCommand& cmd) { return w_.command_attitude(cmd); }

fsw::dev::DevStatus SimMotorSwitch::arm() { return w_.arm(); }
fsw::dev::DevStatus SimMotorSwitch::cut() { return w_.cut(); }
bool SimMotorSwitch::armed() const { return w_.armed(); }

}  // namespace sim

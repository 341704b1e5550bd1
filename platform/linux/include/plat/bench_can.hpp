// The other end of the quadrotor CAN bus: what the IMU and ESCs put on it and how the
// inner loop reads the flight software's commands. Used by the bench simulator and by tests;
// the layouts come from the same tables as plat::CanBus (quadfsw.dbc).
#pragma once

#include <linux/can.h>

#include <cstdint>

#include "fsw/devices.hpp"

namespace plat::can {

// IMU_GYRO (when has_gyro) then IMU_ACCEL, the order the real IMU uses. Returns frame count.
int make_imu_frames(const fsw::dev::ImuSample& s, std::uint8_t counter, can_frame out[2]);
can_frame make_esc_status(bool armed, bool fault, std::uint8_t counter, double bus_voltage_v);

enum class FswFrame : std::uint8_t { kOther = 0, kAttCmd, kEscArm, kEscKill, kMalformed };
// Classifies a frame sent by the flight software and decodes ATT_CMD into cmd.
FswFrame decode_fsw_frame(const can_frame& f, fsw::dev::AttitudeCommand& cmd);

}  // namespace plat::can

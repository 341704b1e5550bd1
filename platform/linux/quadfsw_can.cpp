#include "plat/quadfsw_can.hpp"

namespace plat::can {

namespace {
constexpr Signal kEscKillSigs[] = {
    {"kill_magic", 0, 8, false, 1.0, 0.0, 0.0, 255.0},
    {"kill_counter", 8, 8, false, 1.0, 0.0, 0.0, 255.0},
};
constexpr Signal kEscArmSigs[] = {
    {"arm_magic", 0, 8, false, 1.0, 0.0, 0.0, 255.0},
    {"arm_counter", 8, 8, false, 1.0, 0.0, 0.0, 255.0},
};
constexpr Signal kImuAccelSigs[] = {
    {"accel_x_mps2", 0, 16, true, 0.002, 0.0, -65.536, 65.534},
    {"accel_y_mps2", 16, 16, true, 0.002, 0.0, -65.536, 65.534},
    {"accel_z_mps2", 32, 16, true, 0.002, 0.0, -65.536, 65.534},
    {"imu_counter", 48, 8, false, 1.0, 0.0, 0.0, 255.0},
    {"imu_status", 56, 8, false, 1.0, 0.0, 0.0, 255.0},
};
constexpr Signal kImuGyroSigs[] = {
    {"gyro_x_radps", 0, 16, true, 0.001, 0.0, -32.768, 32.767},
    {"gyro_y_radps", 16, 16, true, 0.001, 0.0, -32.768, 32.767},
    {"gyro_z_radps", 32, 16, true, 0.001, 0.0, -32.768, 32.767},
    {"gyro_counter", 48, 8, false, 1.0, 0.0, 0.0, 255.0},
};
constexpr Signal kAttCmdSigs[] = {
    {"roll_cmd_rad", 0, 16, true, 0.0001, 0.0, -3.2768, 3.2767},
    {"pitch_cmd_rad", 16, 16, true, 0.0001, 0.0, -3.2768, 3.2767},
    {"yaw_cmd", 32, 16, true, 0.0001, 0.0, -3.2768, 3.2767},
    {"thrust_cmd_n", 48, 12, false, 0.05, 0.0, 0.0, 204.75},
    {"yaw_rate_mode", 60, 1, false, 1.0, 0.0, 0.0, 1.0},
    {"att_counter", 61, 3, false, 1.0, 0.0, 0.0, 7.0},
};
constexpr Signal kEscStatusSigs[] = {
    {"esc_armed", 0, 1, false, 1.0, 0.0, 0.0, 1.0},
    {"esc_fault", 1, 1, false, 1.0, 0.0, 0.0, 1.0},
    {"esc_counter", 8, 8, false, 1.0, 0.0, 0.0, 255.0},
    {"esc_bus_voltage_v", 16, 16, false, 0.01, 0.0, 0.0, 655.35},
};
template <typename T, unsigned N>
constexpr std::uint8_t count(const T (&)[N]) { return static_cast<std::uint8_t>(N); }
}  // namespace

const Message kMsgEscKill{"ESC_KILL", kIdEscKill, 2, kEscKillSigs, count(kEscKillSigs)};
const Message kMsgEscArm{"ESC_ARM", kIdEscArm, 2, kEscArmSigs, count(kEscArmSigs)};
const Message kMsgImuAccel{"IMU_ACCEL", kIdImuAccel, 8, kImuAccelSigs, count(kImuAccelSigs)};
const Message kMsgImuGyro{"IMU_GYRO", kIdImuGyro, 8, kImuGyroSigs, count(kImuGyroSigs)};
const Message kMsgAttCmd{"ATT_CMD", kIdAttCmd, 8, kAttCmdSigs, count(kAttCmdSigs)};
const Message kMsgEscStatus{"ESC_STATUS", kIdEscStatus, 4, kEscStatusSigs, count(kEscStatusSigs)};

const Message* const kAllMessages[] = {&kMsgEscKill, &kMsgEscArm, &kMsgImuAccel,
                                       &kMsgImuGyro, &kMsgAttCmd, &kMsgEscStatus};
const std::uint8_t kMessageCount = 6;

const Message* find_message(std::uint32_t id) {
  for (std::uint8_t i = 0; i < kMessageCount; ++i) {
    if (kAllMessages[i]->id == id) return kAllMessages[i];
  }
  return nullptr;
}

}  // namespace plat::can

// The quadrotor CAN message map in code. platform/linux/can/quadfsw.dbc is the source of
// truth; unit_tests/platform/linux/test_can_dbc.cpp parses that file and fails if any id,
// length, bit position, scale, offset or range here disagrees with it.
#pragma once

#include <cstdint>

#include "plat/can_signal.hpp"

namespace plat::can {

constexpr std::uint32_t kIdEscKill = 0x010;
constexpr std::uint32_t kIdEscArm = 0x020;
constexpr std::uint32_t kIdImuAccel = 0x100;
constexpr std::uint32_t kIdImuGyro = 0x101;
constexpr std::uint32_t kIdAttCmd = 0x200;
constexpr std::uint32_t kIdEscStatus = 0x300;

constexpr std::uint8_t kKillMagic = 0x5A;
constexpr std::uint8_t kArmMagic = 0xA5;

// Signal index inside each message's table (order matches the DBC).
namespace sig {
enum EscKill : std::uint8_t { kKillMagicSig = 0, kKillCounter };
enum EscArm : std::uint8_t { kArmMagicSig = 0, kArmCounter };
enum ImuAccel : std::uint8_t { kAccelX = 0, kAccelY, kAccelZ, kImuCounter, kImuStatus };
enum ImuGyro : std::uint8_t { kGyroX = 0, kGyroY, kGyroZ, kGyroCounter };
enum AttCmd : std::uint8_t { kRoll = 0, kPitch, kYaw, kThrust, kYawRateMode, kAttCounter };
enum EscStatus : std::uint8_t { kEscArmed = 0, kEscFault, kEscCounter, kEscBusVoltage };
}  // namespace sig

extern const Message kMsgEscKill;
extern const Message kMsgEscArm;
extern const Message kMsgImuAccel;
extern const Message kMsgImuGyro;
extern const Message kMsgAttCmd;
extern const Message kMsgEscStatus;

// Every message of the map, for tools and the DBC agreement test.
extern const Message* const kAllMessages[];
extern const std::uint8_t kMessageCount;

const Message* find_message(std::uint32_t id);

}  // namespace plat::can

// Real-driver health on the bus: the "drivers" app publishes DRIVERS.HK (0x08B0) with the CAN
// bus state and counters, the pose link's loss/reorder/stale counters and the motor switch's
// arm/refusal counters, and raises an event when the CAN state changes, a pose stale episode
// starts or an arm is refused, so the ground sees what used to be printed only at shutdown.
//
// The drivers are found through the executive's device set (dynamic_cast once, in init): in
// fsw --hil / --flight they are plat::CanBus / UdpPoseSource / GpioMotorSwitch; in SIL they
// are simulated devices, the casts give null and the app stays idle (no packet at all).
// Block 0x18B0 / 0x08B0 (docs/conventions.md). All reads happen on the scheduler thread, the
// same thread that services the drivers, so no locking.
#pragma once

#include <cstdint>
#include <memory>

#include "fsw/app.hpp"
#include "fsw/msg.hpp"
#include "plat/can_bus.hpp"
#include "plat/motor_switch.hpp"
#include "plat/pose_udp.hpp"

namespace plat {

constexpr std::uint16_t kDriversApid = 0x0B0;
constexpr fsw::MsgId kDriversCmdMid = fsw::make_cmd_mid(kDriversApid);  // 0x18B0
constexpr fsw::MsgId kDriversHkMid = fsw::make_tlm_mid(kDriversApid);   // 0x08B0

#define DRIVERS_HK_PACKET(F, A, R, P, M, D) \
  M(fsw::AppHkCommon, common) /* no table: table_crc stays 0 and is not described */ \
  D(common.cmd_count, "", "commands accepted") \
  D(common.cmd_error_count, "", "commands rejected") \
  F(std::uint8_t, present, "", "bit 0 CAN, bit 1 pose link, bit 2 motor switch") \
  F(std::uint8_t, can_state, "", "0 ok, 1 silent, 2 error-passive, 3 bus-off, 4 channel down") /* plat::CanBusState */ \
  F(std::uint8_t, motor_armed, "", "1 while armed") \
  F(std::uint8_t, motor_last_refusal, "", "last arm refusal: 0 none, 1 kill line not open, 2 arm switch off, 3 switch unreadable, 4 kill write failed, 5 ESC arm failed") /* plat::ArmRefusal */ \
  P(std::uint8_t, spare, 4) \
  F(std::uint32_t, can_rx_frames, "", "CAN frames received") \
  F(std::uint32_t, can_tx_frames, "", "CAN frames sent") \
  F(std::uint32_t, can_tx_errors, "", "CAN send failures") \
  F(std::uint32_t, can_rx_bad_frames, "", "malformed CAN frames") \
  F(std::uint32_t, can_error_frames, "", "CAN error frames") \
  F(std::uint32_t, can_bus_off_events, "", "bus-off episodes") \
  F(std::uint32_t, can_error_passive_events, "", "error-passive episodes") \
  F(std::uint32_t, can_silent_events, "", "silent-bus episodes (no IMU)") \
  F(std::uint32_t, can_imu_seq_gaps, "", "IMU frames lost on the bus") \
  F(std::uint32_t, can_imu_overflow_drops, "", "IMU samples dropped (drain too late)") \
  F(std::uint32_t, pose_accepted, "", "pose packets accepted") \
  F(std::uint32_t, pose_lost, "", "pose frames lost (frame-number gaps)") \
  F(std::uint32_t, pose_reordered, "", "pose frames out of order, discarded") \
  F(std::uint32_t, pose_duplicates, "", "duplicate pose frames") \
  F(std::uint32_t, pose_stale_events, "", "stale-pose episodes") \
  F(std::uint32_t, pose_rejected, "", "pose packets rejected (size, magic, CRC, value)") \
  F(std::uint32_t, motor_arm_accepted, "", "arms accepted") \
  F(std::uint32_t, motor_arm_refused, "", "arms refused") \
  F(std::uint32_t, motor_cuts, "", "motor cuts") \
  F(std::uint32_t, motor_cut_failures, "", "cuts whose GPIO or CAN path failed")
FSW_TLM_PACKET(DriversHkPacket, DRIVERS_HK_PACKET);

enum DriversEventId : std::uint16_t {
  kEvtDriversInit = 10,
  kEvtDriversCanState = 11,    // CAN bus state changed (ERROR when it leaves ok)
  kEvtDriversPoseStale = 12,   // a new pose stale episode
  kEvtDriversArmRefused = 13,  // a new arm refusal, with its reason
};

// What the app watches; any pointer may be null (not present in this configuration).
struct DriverHealthSources {
  const CanBus* can = nullptr;
  const UdpPoseSource* pose = nullptr;
  const GpioMotorSwitch* motor = nullptr;
};

// Plain logic (no bus): fills the packet body and reports what changed since the last call.
class DriverHealthMonitor {
 public:
  struct Changes {
    bool can_state_changed = false;
    CanBusState can_from = CanBusState::kOk, can_to = CanBusState::kOk;
    std::uint32_t new_stale_episodes = 0;
    std::uint32_t new_arm_refusals = 0;
    ArmRefusal refusal = ArmRefusal::kNone;
  };
  explicit DriverHealthMonitor(const DriverHealthSources& s) : src_(s) {}
  bool any_present() const { return src_.can != nullptr || src_.pose != nullptr || src_.motor != nullptr; }
  // Fills every health field of out (not the header or the common part).
  void fill(DriversHkPacket& out) const;
  // Differences since the previous call (the first call compares with the start-up state:
  // CAN state ok and zero counters).
  Changes poll_changes();
  // After the drivers' counters were reset: forget the old counts.
  void rebase();

 private:
  DriverHealthSources src_;
  CanBusState last_can_ = CanBusState::kOk;
  std::uint32_t last_stale_ = 0;
  std::uint32_t last_refused_ = 0;
};

// The "drivers" app shell (registered as "drivers" in apps/registry).
class DriversApp final : public fsw::App {
 public:
  DriversApp() : fsw::App("drivers"), mon_(DriverHealthSources{}) {}
  void register_messages(fsw::MessageDictionary& dict) const override;
  fsw::Status init(fsw::AppContext& ctx) override;
  void cycle(std::uint64_t now_us) override;
  bool active() const { return active_; }

 protected:
  void on_reset_counters() override;

 private:
  // Drivers are not const for reset-counters only.
  CanBus* can_ = nullptr;
  UdpPoseSource* pose_ = nullptr;
  GpioMotorSwitch* motor_ = nullptr;
  DriverHealthMonitor mon_;
  bool active_ = false;
  fsw::PipeId cmd_pipe_ = fsw::kInvalidPipe;
  DriversHkPacket hk_{};
};

void register_drivers_messages(fsw::MessageDictionary& dict);
std::unique_ptr<fsw::App> make_drivers_app();

}  // namespace plat

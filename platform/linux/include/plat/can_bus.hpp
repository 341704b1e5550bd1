// The flight software's node on the quadrotor CAN bus (map: platform/linux/can/quadfsw.dbc).
//
// In:  IMU_GYRO + IMU_ACCEL -> fsw::dev::ImuSource samples; ESC_STATUS; error frames.
// Out: ATT_CMD (fsw::dev::AttitudeSink), ESC_ARM, ESC_KILL.
// Health: bus-off and error-passive from error frames, a silent bus (no IMU frame within
// silent_timeout_us), sequence gaps, bad frames -- all counted and visible in health().
// The motor controllers: once an ESC_STATUS has been heard, none for esc_silent_timeout_us
// (the ESCs send at 20 Hz) is a silent ESC link, and an ESC_STATUS with the fault bit a
// motor controller fault. Either way the inner loop behind the bus cannot be trusted to fly
// the commands, so send() refuses them (kError, counted) and control cuts the motors after
// its sink_error_cut_cycles (docs/safety.md); the kill still goes out.
//
// service() drains the channel (bounded per call) and must be called from the owning app's
// cycle; drain() calls it too so an ImuSource user needs nothing else. Single-threaded.
#pragma once

#include <linux/can.h>

#include <cstddef>
#include <cstdint>

#include "fsw/devices.hpp"
#include "plat/can_channel.hpp"
#include "plat/clock.hpp"
#include "plat/motor_switch.hpp"

namespace plat {

struct CanBusConfig {
  std::uint32_t silent_timeout_us = 50000;  // no IMU frame for this long = silent bus
  std::uint16_t max_frames_per_service = 64;  // bounds one service() call
  std::uint32_t esc_silent_timeout_us = 250000;  // no ESC_STATUS (20 Hz) for this long = ESCs gone
};

enum class CanBusState : std::uint8_t {
  kOk = 0,
  kSilent = 1,        // nothing heard from the IMU within silent_timeout_us (or ever)
  kErrorPassive = 2,  // controller reported error-passive / warning
  kBusOff = 3,        // controller is bus-off: nothing we send reaches the bus
  kChannelDown = 4,   // the channel itself failed (read error, peer gone, not open)
  kEscSilent = 5,     // IMU heard, but the ESCs' status stopped (after it was heard)
  kEscFault = 6,      // the ESCs report a fault
};

const char* to_string(CanBusState s);

struct CanBusCounters {
  std::uint32_t rx_frames = 0;
  std::uint32_t tx_frames = 0;
  std::uint32_t tx_errors = 0;
  std::uint32_t rx_bad_frames = 0;     // wrong size, wrong dlc for a known id
  std::uint32_t rx_unknown_id = 0;
  std::uint32_t error_frames = 0;
  std::uint32_t bus_off_events = 0;
  std::uint32_t error_passive_events = 0;
  std::uint32_t silent_events = 0;      // transitions into silent
  std::uint32_t imu_seq_gaps = 0;       // IMU frames lost on the bus (counter gaps)
  std::uint32_t imu_overflow_drops = 0;  // samples lost because drain() was too late
  std::uint32_t saturated_commands = 0;  // ATT_CMD fields clamped to the DBC range
  std::uint32_t esc_silent_events = 0;   // transitions into a silent ESC link
  std::uint32_t esc_fault_events = 0;    // ESC_STATUS fault bit rising edges
  std::uint32_t commands_refused = 0;    // ATT_CMD refused: ESC link silent or faulted
};

struct EscStatus {
  bool valid = false;
  bool armed = false;
  bool fault = false;
  float bus_voltage_v = 0;
  std::uint64_t time_us = 0;
};

class CanBus final : public fsw::dev::ImuSource, public fsw::dev::AttitudeSink, public EscCommander {
 public:
  static constexpr std::size_t kImuRing = 256;

  CanBus(CanChannel& channel, const TimeSource& clock, const CanBusConfig& cfg = {});

  // Reads every pending frame (up to max_frames_per_service) and updates the health state.
  void service();

  // fsw::dev::ImuSource
  std::size_t drain(fsw::dev::ImuSample* out, std::size_t capacity) override;
  std::uint32_t dropped_count() const override {
    return counters_.imu_overflow_drops + counters_.imu_seq_gaps;
  }

  // fsw::dev::AttitudeSink: one ATT_CMD frame. kError on bus-off or channel failure.
  fsw::dev::DevStatus send(const fsw::dev::AttitudeCommand& cmd) override;

  // ESC_KILL is sent even on bus-off (the controller may recover); the result says if it left.
  fsw::dev::DevStatus esc_kill() override;
  fsw::dev::DevStatus esc_arm() override;

  CanBusState state() const { return state_; }
  const CanBusCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = CanBusCounters{}; }
  const EscStatus& esc_status() const { return esc_; }
  std::uint64_t last_imu_rx_us() const { return last_imu_us_; }
  // The ESC link as of the last service(): true when commands are refused (see above).
  bool esc_link_lost() const { return esc_silent_ || esc_.fault; }

 private:
  void handle_frame(const can_frame& f, std::uint64_t now_us);
  void handle_error_frame(const can_frame& f);
  void handle_gyro(const can_frame& f);
  void handle_accel(const can_frame& f, std::uint64_t now_us);
  void handle_esc_status(const can_frame& f, std::uint64_t now_us);
  void update_state(std::uint64_t now_us);
  fsw::dev::DevStatus transmit(const can_frame& f, bool even_if_bus_off);

  CanChannel& ch_;
  const TimeSource& clock_;
  CanBusConfig cfg_;
  CanBusState state_ = CanBusState::kSilent;
  bool bus_off_ = false;
  bool error_passive_ = false;
  bool channel_failed_ = false;
  bool heard_imu_ = false;
  bool silent_reported_ = true;  // starts silent: the first silent period is not an "event"
  bool esc_silent_ = false;
  std::uint64_t last_imu_us_ = 0;
  CanBusCounters counters_{};
  EscStatus esc_{};

  // Gyro waiting for the accel frame with the same counter.
  bool gyro_pending_ = false;
  std::uint8_t gyro_counter_ = 0;
  float gyro_radps_[3] = {0, 0, 0};
  bool have_imu_counter_ = false;
  std::uint8_t last_imu_counter_ = 0;

  fsw::dev::ImuSample ring_[kImuRing];
  std::size_t head_ = 0;  // next write
  std::size_t count_ = 0;

  std::uint8_t att_counter_ = 0;
  std::uint8_t kill_counter_ = 0;
  std::uint8_t arm_counter_ = 0;
};

}  // namespace plat

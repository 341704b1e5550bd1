#include "plat/can_bus.hpp"

#include <linux/can/error.h>

#include <cstring>

#include "plat/quadfsw_can.hpp"

namespace plat {

using fsw::dev::DevStatus;

const char* to_string(CanBusState s) {
  switch (s) {
    case CanBusState::kOk: return "ok";
    case CanBusState::kSilent: return "silent";
    case CanBusState::kErrorPassive: return "error_passive";
    case CanBusState::kBusOff: return "bus_off";
    case CanBusState::kChannelDown: return "channel_down";
    case CanBusState::kEscSilent: return "esc_silent";
    case CanBusState::kEscFault: return "esc_fault";
  }
  return "unknown";
}

CanBus::CanBus(CanChannel& channel, const TimeSource& clock, const CanBusConfig& cfg)
    : ch_(channel), clock_(clock), cfg_(cfg) {}

void CanBus::service() {
  const std::uint64_t now = clock_.now_us();
  for (std::uint16_t i = 0; i < cfg_.max_frames_per_service; ++i) {
    can_frame f{};
    const CanIo r = ch_.read(f);
    if (r == CanIo::kNoFrame) break;
    if (r == CanIo::kBadFrame) {
      ++counters_.rx_bad_frames;
      continue;
    }
    if (r != CanIo::kOk) {
      channel_failed_ = true;
      break;
    }
    channel_failed_ = false;
    ++counters_.rx_frames;
    handle_frame(f, now);
  }
  update_state(now);
}

void CanBus::handle_frame(const can_frame& f, std::uint64_t now_us) {
  if ((f.can_id & CAN_ERR_FLAG) != 0) {
    handle_error_frame(f);
    return;
  }
  if ((f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) {
    ++counters_.rx_unknown_id;  // the map uses only 11-bit data frames
    return;
  }
  const std::uint32_t id = f.can_id & CAN_SFF_MASK;
  const can::Message* m = can::find_message(id);
  if (m == nullptr) {
    ++counters_.rx_unknown_id;
    return;
  }
  if (f.can_dlc != m->dlc) {
    ++counters_.rx_bad_frames;
    return;
  }
  if (id == can::kIdImuGyro) {
    handle_gyro(f);
  } else if (id == can::kIdImuAccel) {
    handle_accel(f, now_us);
  } else if (id == can::kIdEscStatus) {
    handle_esc_status(f, now_us);
  } else {
    // Our own outbound ids echoed back (loopback on a real bus): nothing to do.
  }
}

void CanBus::handle_error_frame(const can_frame& f) {
  ++counters_.error_frames;
  const canid_t cls = f.can_id & CAN_ERR_MASK;
  if ((cls & CAN_ERR_BUSOFF) != 0) {
    if (!bus_off_) ++counters_.bus_off_events;
    bus_off_ = true;
  }
  if ((cls & CAN_ERR_RESTARTED) != 0) {
    bus_off_ = false;  // controller came back after a bus-off restart
    error_passive_ = false;
  }
  if ((cls & CAN_ERR_CRTL) != 0) {
    const std::uint8_t c = f.data[1];
    if ((c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      if (!error_passive_) ++counters_.error_passive_events;
      error_passive_ = true;
    }
#ifdef CAN_ERR_CRTL_ACTIVE
    if ((c & CAN_ERR_CRTL_ACTIVE) != 0) error_passive_ = false;
#endif
  }
}

void CanBus::handle_gyro(const can_frame& f) {
  gyro_radps_[0] = static_cast<float>(can::decode(f.data, can::kMsgImuGyro.signals[can::sig::kGyroX]));
  gyro_radps_[1] = static_cast<float>(can::decode(f.data, can::kMsgImuGyro.signals[can::sig::kGyroY]));
  gyro_radps_[2] = static_cast<float>(can::decode(f.data, can::kMsgImuGyro.signals[can::sig::kGyroZ]));
  gyro_counter_ = static_cast<std::uint8_t>(can::get_raw(f.data, can::kMsgImuGyro.signals[can::sig::kGyroCounter]));
  gyro_pending_ = true;
}

void CanBus::handle_accel(const can_frame& f, std::uint64_t now_us) {
  const can::Signal* s = can::kMsgImuAccel.signals;
  const auto counter = static_cast<std::uint8_t>(can::get_raw(f.data, s[can::sig::kImuCounter]));
  if (have_imu_counter_) {
    const auto gap = static_cast<std::uint8_t>(counter - last_imu_counter_ - 1u);
    // A gap above half the counter range is a reorder or restart, not 200 lost frames.
    if (gap != 0 && gap < 128) counters_.imu_seq_gaps += gap;
  }
  have_imu_counter_ = true;
  last_imu_counter_ = counter;

  fsw::dev::ImuSample& out = ring_[head_];
  out = fsw::dev::ImuSample{};
  out.time_us = now_us;
  out.specific_force_mps2[0] = static_cast<float>(can::decode(f.data, s[can::sig::kAccelX]));
  out.specific_force_mps2[1] = static_cast<float>(can::decode(f.data, s[can::sig::kAccelY]));
  out.specific_force_mps2[2] = static_cast<float>(can::decode(f.data, s[can::sig::kAccelZ]));
  if (gyro_pending_ && gyro_counter_ == counter) {
    std::memcpy(out.angular_rate_radps, gyro_radps_, sizeof gyro_radps_);
    out.has_gyro = true;
  }
  gyro_pending_ = false;
  head_ = (head_ + 1) % kImuRing;
  if (count_ == kImuRing) {
    ++counters_.imu_overflow_drops;  // overwrote the oldest undrained sample
  } else {
    ++count_;
  }
  heard_imu_ = true;
  last_imu_us_ = now_us;
}

void CanBus::handle_esc_status(const can_frame& f, std::uint64_t now_us) {
  const can::Signal* s = can::kMsgEscStatus.signals;
  esc_.valid = true;
  esc_.armed = can::get_raw(f.data, s[can::sig::kEscArmed]) != 0;
  const bool fault = can::get_raw(f.data, s[can::sig::kEscFault]) != 0;
  if (fault && !esc_.fault) ++counters_.esc_fault_events;
  esc_.fault = fault;
  esc_.bus_voltage_v = static_cast<float>(can::decode(f.data, s[can::sig::kEscBusVoltage]));
  esc_.time_us = now_us;
}

void CanBus::update_state(std::uint64_t now_us) {
  const bool silent = !heard_imu_ || (now_us - last_imu_us_) > cfg_.silent_timeout_us;
  if (silent && !silent_reported_) ++counters_.silent_events;
  silent_reported_ = silent;
  const bool esc_silent = esc_.valid && now_us > esc_.time_us && now_us - esc_.time_us > cfg_.esc_silent_timeout_us;
  if (esc_silent && !esc_silent_) ++counters_.esc_silent_events;
  esc_silent_ = esc_silent;
  if (channel_failed_ || !ch_.is_open()) {
    state_ = CanBusState::kChannelDown;
  } else if (bus_off_) {
    state_ = CanBusState::kBusOff;
  } else if (silent) {
    state_ = CanBusState::kSilent;
  } else if (esc_.fault) {
    state_ = CanBusState::kEscFault;
  } else if (esc_silent) {
    state_ = CanBusState::kEscSilent;
  } else if (error_passive_) {
    state_ = CanBusState::kErrorPassive;
  } else {
    state_ = CanBusState::kOk;
  }
}

std::size_t CanBus::drain(fsw::dev::ImuSample* out, std::size_t capacity) {
  service();
  if (out == nullptr) return 0;
  std::size_t n = 0;
  const std::size_t tail = (head_ + kImuRing - count_) % kImuRing;
  while (n < capacity && n < count_) {
    out[n] = ring_[(tail + n) % kImuRing];
    ++n;
  }
  // Samples that did not fit are dropped (the interface contract) and counted.
  counters_.imu_overflow_drops += static_cast<std::uint32_t>(count_ - n);
  count_ = 0;
  return n;
}

DevStatus CanBus::transmit(const can_frame& f, bool even_if_bus_off) {
  if (!ch_.is_open()) return DevStatus::kNotOpen;
  if (bus_off_ && !even_if_bus_off) {
    ++counters_.tx_errors;
    return DevStatus::kError;
  }
  const CanIo r = ch_.write(f);
  if (r != CanIo::kOk) {
    ++counters_.tx_errors;
    if (r == CanIo::kError) channel_failed_ = true;
    return DevStatus::kError;
  }
  ++counters_.tx_frames;
  return bus_off_ ? DevStatus::kError : DevStatus::kOk;
}

DevStatus CanBus::send(const fsw::dev::AttitudeCommand& cmd) {
  can_frame f{};
  f.can_id = can::kIdAttCmd;
  f.can_dlc = can::kMsgAttCmd.dlc;
  const can::Signal* s = can::kMsgAttCmd.signals;
  bool clamped = false;
  clamped |= can::encode(f.data, s[can::sig::kRoll], cmd.roll_rad);
  clamped |= can::encode(f.data, s[can::sig::kPitch], cmd.pitch_rad);
  clamped |= can::encode(f.data, s[can::sig::kYaw], cmd.yaw_rate_mode ? cmd.yaw_rate_radps : cmd.yaw_rad);
  clamped |= can::encode(f.data, s[can::sig::kThrust], cmd.collective_thrust_n);
  can::put_raw(f.data, s[can::sig::kYawRateMode], cmd.yaw_rate_mode ? 1u : 0u);
  can::put_raw(f.data, s[can::sig::kAttCounter], att_counter_);
  att_counter_ = static_cast<std::uint8_t>((att_counter_ + 1u) & 0x7u);
  if (clamped) ++counters_.saturated_commands;
  update_state(clock_.now_us());  // the ESC link's age as of now, not of the last service()
  if (esc_link_lost()) {
    ++counters_.commands_refused;
    return DevStatus::kError;
  }
  return transmit(f, false);
}

DevStatus CanBus::esc_kill() {
  can_frame f{};
  f.can_id = can::kIdEscKill;
  f.can_dlc = can::kMsgEscKill.dlc;
  can::put_raw(f.data, can::kMsgEscKill.signals[can::sig::kKillMagicSig], can::kKillMagic);
  can::put_raw(f.data, can::kMsgEscKill.signals[can::sig::kKillCounter], kill_counter_++);
  return transmit(f, true);
}

DevStatus CanBus::esc_arm() {
  can_frame f{};
  f.can_id = can::kIdEscArm;
  f.can_dlc = can::kMsgEscArm.dlc;
  can::put_raw(f.data, can::kMsgEscArm.signals[can::sig::kArmMagicSig], can::kArmMagic);
  can::put_raw(f.data, can::kMsgEscArm.signals[can::sig::kArmCounter], arm_counter_++);
  return transmit(f, false);
}

}  // namespace plat

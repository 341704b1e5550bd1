#include "driver_health.hpp"

#include "driver_set.hpp"

namespace plat {

void DriverHealthMonitor::fill(DriversHkPacket& o) const {
  o.present = static_cast<std::uint8_t>((src_.can != nullptr ? 1u : 0u) | (src_.pose != nullptr ? 2u : 0u) |
                                        (src_.motor != nullptr ? 4u : 0u));
  if (src_.can != nullptr) {
    const CanBusCounters& c = src_.can->counters();
    o.can_state = static_cast<std::uint8_t>(src_.can->state());
    o.can_rx_frames = c.rx_frames;
    o.can_tx_frames = c.tx_frames;
    o.can_tx_errors = c.tx_errors;
    o.can_rx_bad_frames = c.rx_bad_frames;
    o.can_error_frames = c.error_frames;
    o.can_bus_off_events = c.bus_off_events;
    o.can_error_passive_events = c.error_passive_events;
    o.can_silent_events = c.silent_events;
    o.can_imu_seq_gaps = c.imu_seq_gaps;
    o.can_imu_overflow_drops = c.imu_overflow_drops;
  }
  if (src_.pose != nullptr) {
    const PoseUdpCounters& p = src_.pose->counters();
    o.pose_accepted = p.accepted;
    o.pose_lost = p.lost;
    o.pose_reordered = p.reordered;
    o.pose_duplicates = p.duplicates;
    o.pose_stale_events = p.stale_events;
    o.pose_rejected = p.rejected_size + p.rejected_magic + p.rejected_crc + p.rejected_value;
  }
  if (src_.motor != nullptr) {
    const MotorSwitchCounters& m = src_.motor->counters();
    o.motor_armed = src_.motor->armed() ? 1 : 0;
    o.motor_last_refusal = static_cast<std::uint8_t>(src_.motor->last_refusal());
    o.motor_arm_accepted = m.arm_accepted;
    o.motor_arm_refused = m.arm_refused;
    o.motor_cuts = m.cuts;
    o.motor_cut_failures = m.cut_gpio_failures + m.cut_can_failures;
  }
}

DriverHealthMonitor::Changes DriverHealthMonitor::poll_changes() {
  Changes ch;
  if (src_.can != nullptr && src_.can->state() != last_can_) {
    ch.can_state_changed = true;
    ch.can_from = last_can_;
    ch.can_to = src_.can->state();
    last_can_ = ch.can_to;
  }
  if (src_.pose != nullptr) {
    const std::uint32_t s = src_.pose->counters().stale_events;
    ch.new_stale_episodes = s - last_stale_;  // counters only grow between resets (rebase)
    last_stale_ = s;
  }
  if (src_.motor != nullptr) {
    const std::uint32_t r = src_.motor->counters().arm_refused;
    ch.new_arm_refusals = r - last_refused_;
    ch.refusal = src_.motor->last_refusal();
    last_refused_ = r;
  }
  return ch;
}

void DriverHealthMonitor::rebase() {
  last_stale_ = src_.pose != nullptr ? src_.pose->counters().stale_events : 0;
  last_refused_ = src_.motor != nullptr ? src_.motor->counters().arm_refused : 0;
}

void register_drivers_messages(fsw::MessageDictionary& dict) {
  // Refused descriptions are counted by the dictionary; the executive then does not start us.
  fsw::add_tlm<DriversHkPacket>(dict, "DRIVERS.HK", kDriversHkMid,
                                "Real-driver health: CAN bus state, pose link counters, motor switch (bench and flight only)");
  fsw::add_common_commands(dict, "drivers", kDriversCmdMid, "Reset command counters and the drivers' counters");
}

void DriversApp::register_messages(fsw::MessageDictionary& dict) const { register_drivers_messages(dict); }

fsw::Status DriversApp::init(fsw::AppContext& ctx) {
  set_command_mid(kDriversCmdMid);
  if (ctx.sb->create_pipe("DRV_CMD", 4, cmd_pipe_) != fsw::SbStatus::kOk ||
      ctx.sb->subscribe(cmd_pipe_, kDriversCmdMid, 4) != fsw::SbStatus::kOk) {
    return fsw::Status::kError;
  }
  // One cast each at start-up: the device set holds interfaces; only the real drivers count.
  can_ = dynamic_cast<CanBus*>(ctx.devices.imu);
  pose_ = dynamic_cast<UdpPoseSource*>(ctx.devices.pose);
  motor_ = dynamic_cast<GpioMotorSwitch*>(ctx.devices.motor);
  mon_ = DriverHealthMonitor(DriverHealthSources{can_, pose_, motor_});
  active_ = mon_.any_present();
  event(kEvtDriversInit, fsw::EventType::kInfo, "initialized: CAN %s, pose link %s, motor switch %s%s",
        can_ != nullptr ? "yes" : "no", pose_ != nullptr ? "yes" : "no", motor_ != nullptr ? "yes" : "no",
        active_ ? "" : " (simulated devices: idle)");
  return fsw::Status::kOk;
}

void DriversApp::cycle(std::uint64_t now_us) {
  process_commands(cmd_pipe_);
  if (!active_) return;
  const DriverHealthMonitor::Changes ch = mon_.poll_changes();
  if (ch.can_state_changed) {
    event(kEvtDriversCanState, ch.can_to == CanBusState::kOk ? fsw::EventType::kInfo : fsw::EventType::kError,
          "CAN bus %s -> %s", to_string(ch.can_from), to_string(ch.can_to));
  }
  if (ch.new_stale_episodes > 0) {
    event(kEvtDriversPoseStale, fsw::EventType::kError, "pose link stale (%u new episode(s), %u lost, %u reordered)",
          ch.new_stale_episodes, pose_->counters().lost, pose_->counters().reordered);
  }
  if (ch.new_arm_refusals > 0) {
    event(kEvtDriversArmRefused, fsw::EventType::kError, "arm refused %u time(s): %s", ch.new_arm_refusals,
          to_string(ch.refusal));
  }
  hk_ = DriversHkPacket{};
  fsw::init_tlm(hk_, kDriversHkMid);
  fsw::set_timestamp_us(&hk_, now_us);
  fill_hk_common(hk_.common);
  mon_.fill(hk_);
  (void)ctx_->sb->publish(&hk_, sizeof hk_);
}

void DriversApp::on_reset_counters() {
  if (can_ != nullptr) can_->reset_counters();
  if (pose_ != nullptr) pose_->reset_counters();
  if (motor_ != nullptr) motor_->reset_counters();
  mon_.rebase();
}

std::unique_ptr<fsw::App> make_drivers_app() { return std::make_unique<DriversApp>(); }

}  // namespace plat

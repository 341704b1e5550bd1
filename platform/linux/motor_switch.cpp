#include "plat/motor_switch.hpp"

namespace plat {

using fsw::dev::DevStatus;

const char* to_string(ArmRefusal r) {
  switch (r) {
    case ArmRefusal::kNone: return "none";
    case ArmRefusal::kKillLineNotOpen: return "kill_line_not_open";
    case ArmRefusal::kArmSwitchOff: return "arm_switch_off";
    case ArmRefusal::kArmSwitchUnreadable: return "arm_switch_unreadable";
    case ArmRefusal::kKillLineWriteFailed: return "kill_line_write_failed";
    case ArmRefusal::kEscArmFailed: return "esc_arm_failed";
  }
  return "unknown";
}

GpioMotorSwitch::GpioMotorSwitch(GpioLine& kill_line, GpioLine* arm_switch, GpioLine* led,
                                 EscCommander* esc, const MotorSwitchConfig& cfg)
    : kill_(kill_line), arm_switch_(arm_switch), led_(led), esc_(esc), cfg_(cfg) {}

DevStatus GpioMotorSwitch::refuse(ArmRefusal why, DevStatus st) {
  last_refusal_ = why;
  ++counters_.arm_refused;
  return st;
}

void GpioMotorSwitch::set_led(bool on) {
  if (led_ != nullptr && led_->is_open()) {
    (void)led_->set(on);  // the LED is advisory: a failed write must not change arm/cut
  }
}

DevStatus GpioMotorSwitch::arm() {
  if (!kill_.is_open()) return refuse(ArmRefusal::kKillLineNotOpen, DevStatus::kNotOpen);
  if (cfg_.require_arm_switch) {
    if (arm_switch_ == nullptr || !arm_switch_->is_open()) {
      return refuse(ArmRefusal::kArmSwitchUnreadable, DevStatus::kNotOpen);
    }
    bool on = false;
    if (arm_switch_->get(on) != DevStatus::kOk) {
      return refuse(ArmRefusal::kArmSwitchUnreadable, DevStatus::kError);
    }
    if (!on) return refuse(ArmRefusal::kArmSwitchOff, DevStatus::kError);
  }
  if (kill_.set(false) != DevStatus::kOk) {
    (void)kill_.set(true);  // leave the line in the safe state if it half-worked
    return refuse(ArmRefusal::kKillLineWriteFailed, DevStatus::kError);
  }
  if (esc_ != nullptr && esc_->esc_arm() != DevStatus::kOk) {
    (void)kill_.set(true);
    return refuse(ArmRefusal::kEscArmFailed, DevStatus::kError);
  }
  armed_ = true;
  last_refusal_ = ArmRefusal::kNone;
  ++counters_.arm_accepted;
  set_led(true);
  return DevStatus::kOk;
}

DevStatus GpioMotorSwitch::cut() {
  // Latch first: whatever the hardware says, software must never believe it is still armed.
  armed_ = false;
  ++counters_.cuts;
  bool ok = true;
  if (kill_.set(true) != DevStatus::kOk) {
    ++counters_.cut_gpio_failures;
    ok = false;
  }
  if (esc_ != nullptr && esc_->esc_kill() != DevStatus::kOk) {
    ++counters_.cut_can_failures;
    ok = false;
  }
  set_led(false);
  return ok ? DevStatus::kOk : DevStatus::kError;
}

}  // namespace plat

// fsw::dev::MotorSwitch over a GPIO kill line, with an optional arm switch input, status LED
// and ESC arm/kill over CAN.
//
// Kill line: asserted = motors killed. It is requested asserted at open, so a fresh boot is
// safe. Wire it so that an unpowered board also kills (see docs/operations.md).
// arm() refuses (kNotOpen) when the kill line could not be opened -- the flight build never
// arms blind -- and (kError) when a required arm switch is off or a write fails.
// cut() always asserts the kill line and sends the CAN kill; the cut is latched until arm().
#pragma once

#include <cstdint>

#include "fsw/devices.hpp"
#include "plat/gpio.hpp"

namespace plat {

// What the motor switch needs from the ESC link (plat::CanBus implements it via an adapter).
class EscCommander {
 public:
  virtual ~EscCommander() = default;
  virtual fsw::dev::DevStatus esc_arm() = 0;
  virtual fsw::dev::DevStatus esc_kill() = 0;
};

struct MotorSwitchConfig {
  bool require_arm_switch = true;  // flight: the pilot's arm switch must be on to arm
};

enum class ArmRefusal : std::uint8_t {
  kNone = 0,
  kKillLineNotOpen,
  kArmSwitchOff,
  kArmSwitchUnreadable,
  kKillLineWriteFailed,
  kEscArmFailed,
};

const char* to_string(ArmRefusal r);

struct MotorSwitchCounters {
  std::uint32_t arm_accepted = 0;
  std::uint32_t arm_refused = 0;
  std::uint32_t cuts = 0;
  std::uint32_t cut_gpio_failures = 0;
  std::uint32_t cut_can_failures = 0;
};

class GpioMotorSwitch final : public fsw::dev::MotorSwitch {
 public:
  // arm_switch, led and esc may be null (not fitted). kill_line is required.
  GpioMotorSwitch(GpioLine& kill_line, GpioLine* arm_switch, GpioLine* led, EscCommander* esc,
                  const MotorSwitchConfig& cfg = {});

  fsw::dev::DevStatus arm() override;
  fsw::dev::DevStatus cut() override;
  bool armed() const override { return armed_; }

  ArmRefusal last_refusal() const { return last_refusal_; }
  const MotorSwitchCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = MotorSwitchCounters{}; }

 private:
  fsw::dev::DevStatus refuse(ArmRefusal why, fsw::dev::DevStatus st);
  void set_led(bool on);

  GpioLine& kill_;
  GpioLine* arm_switch_;
  GpioLine* led_;
  EscCommander* esc_;
  MotorSwitchConfig cfg_;
  bool armed_ = false;
  ArmRefusal last_refusal_ = ArmRefusal::kNone;
  MotorSwitchCounters counters_{};
};

}  // namespace plat

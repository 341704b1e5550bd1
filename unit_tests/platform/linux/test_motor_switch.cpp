#include <CppUTest/TestHarness.h>

#include "plat/motor_switch.hpp"

using namespace plat;
using fsw::dev::DevStatus;

namespace {
class FakeEsc : public EscCommander {
 public:
  DevStatus esc_arm() override { ++arms; return arm_result; }
  DevStatus esc_kill() override { ++kills; return kill_result; }
  int arms = 0, kills = 0;
  DevStatus arm_result = DevStatus::kOk, kill_result = DevStatus::kOk;
};
}  // namespace

TEST_GROUP(MotorSwitch) {
  SimGpioLine kill{true, true};     // starts asserted: motors killed
  SimGpioLine arm_sw{true, false};  // pilot switch off
  SimGpioLine led{true, false};
  FakeEsc esc;
};

TEST(MotorSwitch, ArmsOnlyWithTheArmSwitchOn) {
  GpioMotorSwitch ms(kill, &arm_sw, &led, &esc);
  CHECK(ms.arm() == DevStatus::kError);
  CHECK(ms.last_refusal() == ArmRefusal::kArmSwitchOff);
  CHECK_FALSE(ms.armed());
  CHECK(kill.value());  // still killed
  CHECK_EQUAL(0, esc.arms);
  arm_sw.drive_input(true);
  CHECK(ms.arm() == DevStatus::kOk);
  CHECK(ms.armed());
  CHECK_FALSE(kill.value());
  CHECK(led.value());
  CHECK_EQUAL(1, esc.arms);
  CHECK_EQUAL(1u, ms.counters().arm_refused);
  CHECK_EQUAL(1u, ms.counters().arm_accepted);
}

TEST(MotorSwitch, RefusesToArmWhenKillLineCannotBeOpened) {
  SimGpioLine dead{false, false};
  arm_sw.drive_input(true);
  GpioMotorSwitch ms(dead, &arm_sw, &led, &esc);
  CHECK(ms.arm() == DevStatus::kNotOpen);
  CHECK(ms.last_refusal() == ArmRefusal::kKillLineNotOpen);
  CHECK_FALSE(ms.armed());
  CHECK_EQUAL(0, esc.arms);
}

TEST(MotorSwitch, RealLibgpiodLineMissingChipRefusesArm) {
  // This kernel has no GPIO chip: the real driver path must fail cleanly and arming refuse.
  LibgpiodLine line;
  GpioLineConfig cfg;
  cfg.chip = "/dev/gpiochip-does-not-exist";
  cfg.offset = 17;
  cfg.initial_asserted = true;
  CHECK(line.open(cfg) == DevStatus::kNotOpen);
  CHECK_FALSE(line.is_open());
  CHECK(line.set(false) == DevStatus::kNotOpen);
  GpioMotorSwitch ms(line, nullptr, nullptr, nullptr, MotorSwitchConfig{false});
  CHECK(ms.arm() == DevStatus::kNotOpen);
  CHECK_FALSE(ms.armed());
}

TEST(MotorSwitch, CutAssertsKillSendsCanKillAndLatches) {
  arm_sw.drive_input(true);
  GpioMotorSwitch ms(kill, &arm_sw, &led, &esc);
  CHECK(ms.arm() == DevStatus::kOk);
  CHECK(ms.cut() == DevStatus::kOk);
  CHECK_FALSE(ms.armed());
  CHECK(kill.value());
  CHECK_FALSE(led.value());
  CHECK_EQUAL(1, esc.kills);
  // Still cut after more cuts, until armed again.
  CHECK(ms.cut() == DevStatus::kOk);
  CHECK_FALSE(ms.armed());
  CHECK(ms.arm() == DevStatus::kOk);
  CHECK(ms.armed());
}

TEST(MotorSwitch, CutWithBrokenGpioStillSendsCanKillAndReportsError) {
  arm_sw.drive_input(true);
  GpioMotorSwitch ms(kill, &arm_sw, &led, &esc);
  CHECK(ms.arm() == DevStatus::kOk);
  kill.fail_writes(true);
  CHECK(ms.cut() == DevStatus::kError);
  CHECK_FALSE(ms.armed());
  CHECK_EQUAL(1, esc.kills);
  CHECK_EQUAL(1u, ms.counters().cut_gpio_failures);
}

TEST(MotorSwitch, EscArmFailureLeavesMotorsKilled) {
  arm_sw.drive_input(true);
  esc.arm_result = DevStatus::kError;
  GpioMotorSwitch ms(kill, &arm_sw, &led, &esc);
  CHECK(ms.arm() == DevStatus::kError);
  CHECK(ms.last_refusal() == ArmRefusal::kEscArmFailed);
  CHECK_FALSE(ms.armed());
  CHECK(kill.value());
}

TEST(MotorSwitch, SimConfigurationArmsWithoutSwitch) {
  GpioMotorSwitch ms(kill, nullptr, nullptr, nullptr, MotorSwitchConfig{false});
  CHECK(ms.arm() == DevStatus::kOk);
  CHECK(ms.armed());
}

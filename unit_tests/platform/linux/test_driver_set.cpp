// Drivers tables and the device sets the --hil and --flight modes hand to the executive.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "driver_set.hpp"
#include "plat/pose_udp.hpp"

using namespace plat;
using fsw::dev::DevStatus;

namespace {
std::string write_table(const std::string& body) {
  char t[] = "/tmp/drivers_ut_XXXXXX";
  const int fd = mkstemp(t);
  CHECK(fd >= 0);
  close(fd);
  std::ofstream(t) << body;
  return t;
}
const char* kBench =
    "pose_port = 0\npose_stale_after_us = 50000\ncan_transport = \"udp\"\ncan_fsw_port = 0\n"
    "can_bench_port = 47999\ncan_silent_timeout_us = 50000\ncamera_port = 0\ngpio = \"sim\"\n";
}  // namespace

TEST_GROUP(DriverTables) {};

TEST(DriverTables, ShippedBenchAndBoardTablesValidate) {
  DriverConfig c;
  std::string err;
  CHECK_TEXT(load_driver_config("tables/hil/bench.toml", c, err), err.c_str());
  CHECK_FALSE(c.can_socketcan);
  CHECK_FALSE(c.gpio_libgpiod);
  CHECK_TEXT(load_driver_config("tables/hil/board.toml", c, err), err.c_str());
  CHECK(c.can_socketcan);
  CHECK(c.gpio_libgpiod);
  CHECK_EQUAL(17, c.kill_line_offset);
  CHECK(c.require_arm_switch);
}

TEST(DriverTables, BadTablesAreRejectedNamingTheRule) {
  DriverConfig c;
  std::string err;
  const std::string a = write_table(std::string(kBench) + "kill_line_offset = 3\n" + "bogus_key = 1\n");
  CHECK_FALSE(load_driver_config(a.c_str(), c, err));
  CHECK(err.find("bogus_key") != std::string::npos);
  const std::string b = write_table(
      "pose_port = 47100\npose_stale_after_us = 50000\ncan_transport = \"socketcan\"\n"
      "can_silent_timeout_us = 50000\ngpio = \"libgpiod\"\n");  // no kill line
  CHECK_FALSE(load_driver_config(b.c_str(), c, err));
  CHECK(err.find("kill_line_offset") != std::string::npos);
  const std::string d = write_table(
      "pose_port = 47100\npose_stale_after_us = 50000\ncan_transport = \"carrier-pigeon\"\n"
      "can_silent_timeout_us = 50000\ngpio = \"sim\"\n");
  CHECK_FALSE(load_driver_config(d.c_str(), c, err));
  CHECK(err.find("can_transport") != std::string::npos);
  unlink(a.c_str());
  unlink(b.c_str());
  unlink(d.c_str());
}

TEST_GROUP(DriverSet) {
  ManualClock clock;
};

TEST(DriverSet, BenchProfileOpensEveryLinkWithASimulatedKillLine) {
  const std::string t = write_table(kBench);
  DriverConfig c;
  std::string err;
  CHECK_TEXT(load_driver_config(t.c_str(), c, err), err.c_str());
  DriverSet d(clock, DriverProfile::kBench);
  CHECK(d.open(c));
  CHECK(d.report().pose_ok);
  CHECK(d.report().can_ok);
  CHECK(d.report().camera_ok);
  CHECK(d.report().kill_line_ok);
  const fsw::DeviceSet ds = d.devices();
  CHECK(ds.pose != nullptr);
  CHECK(ds.imu != nullptr);
  CHECK(ds.attitude != nullptr);
  CHECK(ds.down_camera != nullptr);
  CHECK(ds.motor->arm() == DevStatus::kOk);  // bench: no arm switch required
  CHECK(ds.motor->cut() == DevStatus::kOk);
  CHECK_FALSE(ds.motor->armed());
  unlink(t.c_str());
}

TEST(DriverSet, FlightProfileRefusesASimulatedKillLine) {
  const std::string t = write_table(kBench);
  DriverConfig c;
  std::string err;
  CHECK(load_driver_config(t.c_str(), c, err));
  DriverSet d(clock, DriverProfile::kFlight);
  CHECK_FALSE(d.open(c));
  unlink(t.c_str());
}

TEST(DriverSet, FlightWithoutGpioHardwareStartsButRefusesToArm) {
  const std::string t = write_table(
      "pose_port = 0\npose_stale_after_us = 50000\ncan_transport = \"socketcan\"\ncan_interface = \"can0\"\n"
      "can_silent_timeout_us = 50000\ngpio = \"libgpiod\"\ngpio_chip = \"/dev/gpiochip-none\"\n"
      "kill_line_offset = 17\ncamera_device = \"/dev/video-none\"\n");
  DriverConfig c;
  std::string err;
  CHECK_TEXT(load_driver_config(t.c_str(), c, err), err.c_str());
  DriverSet d(clock, DriverProfile::kFlight);
  CHECK(d.open(c));
  CHECK_FALSE(d.report().kill_line_ok);
  CHECK_FALSE(d.report().can_ok);     // this kernel has no CAN
  CHECK_FALSE(d.report().camera_ok);  // nor a camera
  const fsw::DeviceSet ds = d.devices();
  CHECK(ds.down_camera == nullptr);
  CHECK(ds.motor->arm() == DevStatus::kNotOpen);
  CHECK_FALSE(ds.motor->armed());
  CHECK(d.describe().find("arming refused") != std::string::npos);
  fsw::dev::AttitudeCommand cmd{};
  CHECK(ds.attitude->send(cmd) != DevStatus::kOk);
  unlink(t.c_str());
}

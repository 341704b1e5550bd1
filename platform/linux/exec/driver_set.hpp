// The real-driver configurations of the flight executable: the bench (fsw --hil FILE) and
// the aircraft (fsw --flight FILE). A DriverSet reads one drivers table (tables/hil/*.toml,
// schema kDriversSchema below, validated by fsw::Table before anything opens), opens the
// devices and hands them to the executive as an fsw::DeviceSet.
//
//   bench:  pose UDP, CAN over UDP (or SocketCAN), camera frames over UDP, simulated GPIO.
//   flight: pose UDP, SocketCAN, V4L2 camera, libgpiod kill line / arm switch / LED.
//           A kill line that cannot be opened leaves the motor switch refusing to arm.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "fsw/app.hpp"
#include "fsw/table.hpp"
#include "plat/camera.hpp"
#include "plat/camera_udp.hpp"
#include "plat/can_bus.hpp"
#include "plat/can_channel.hpp"
#include "plat/clock.hpp"
#include "plat/gpio.hpp"
#include "plat/motor_switch.hpp"
#include "plat/pose_udp.hpp"
#include "plat/udp_socket.hpp"

namespace plat {

extern const fsw::TableSchema kDriversSchema;

enum class DriverProfile : std::uint8_t { kBench = 0, kFlight = 1 };

struct DriverConfig {
  std::uint16_t pose_port = 47100;
  std::uint32_t pose_stale_after_us = 50000;
  std::string bench_address = "127.0.0.1";
  bool can_socketcan = false;
  std::string can_interface = "vcan0";
  std::uint16_t can_fsw_port = 47110;
  std::uint16_t can_bench_port = 47111;
  std::uint32_t can_silent_timeout_us = 50000;
  std::uint16_t camera_port = 47120;
  std::uint16_t camera_width = 320;
  std::uint16_t camera_height = 240;
  std::string camera_device = "/dev/video0";
  std::uint32_t camera_exposure_us = 0;
  double camera_rate_hz = 30.0;
  bool gpio_libgpiod = false;
  std::string gpio_chip = "gpiochip0";
  int kill_line_offset = -1;
  bool kill_line_active_low = false;
  int arm_switch_offset = -1;
  bool arm_switch_active_low = false;
  int status_led_offset = -1;
  bool require_arm_switch = false;
};

// Loads and validates a drivers table; false with a reason (file, key, rule) in error.
bool load_driver_config(const char* path, DriverConfig& out, std::string& error,
                        fsw::EventService* events = nullptr);

// What opened and what did not, for the start-up report and the pre-flight check.
struct DriverReport {
  bool pose_ok = false;
  bool can_ok = false;
  bool camera_ok = false;
  bool kill_line_ok = false;
  bool arm_switch_ok = false;
  bool led_ok = false;
  int can_errno = 0;
  int gpio_errno = 0;
};

class DriverSet {
 public:
  DriverSet(const TimeSource& clock, DriverProfile profile) : clock_(clock), profile_(profile) {}
  // Opens every device. Returns false only for bad configuration; a device that fails to
  // open is reported in report() and its interface stays null (or, for the kill line,
  // present but refusing to arm), so the executive can still start and say what is missing.
  bool open(const DriverConfig& cfg);
  fsw::DeviceSet devices();
  const DriverReport& report() const { return report_; }
  // One-line-per-device text for the console and the pre-flight check.
  std::string describe() const;
  CanBus* can_bus() { return can_bus_.get(); }
  UdpPoseSource* pose() { return pose_.get(); }
  GpioMotorSwitch* motor() { return motor_.get(); }
  GpioLine* kill_line() { return kill_.get(); }  // null until open(); for the pre-flight read-back

 private:
  void open_can(const DriverConfig& cfg);
  void open_gpio(const DriverConfig& cfg);
  void open_camera(const DriverConfig& cfg);

  const TimeSource& clock_;
  DriverProfile profile_;
  DriverConfig cfg_{};
  DriverReport report_{};
  std::unique_ptr<UdpPoseSource> pose_;
  std::unique_ptr<FdCanChannel> can_fd_;
  std::unique_ptr<UdpCanChannel> can_udp_;
  std::unique_ptr<CanBus> can_bus_;
  std::unique_ptr<GpioLine> kill_;
  std::unique_ptr<GpioLine> arm_sw_;
  std::unique_ptr<GpioLine> led_;
  std::unique_ptr<GpioMotorSwitch> motor_;
  std::unique_ptr<UdpCameraSource> cam_udp_;
  std::unique_ptr<V4l2Camera> cam_v4l2_;
  UdpDatagramPort uplink_;    // ci opens it on its table's address
  UdpDatagramPort downlink_;  // to opens it on any free port
};

// Adapts the executive's fsw::Clock to the drivers' TimeSource.
class FswClockAdapter final : public TimeSource {
 public:
  explicit FswClockAdapter(const fsw::Clock& c) : c_(c) {}
  std::uint64_t now_us() const override { return c_.now_us(); }

 private:
  const fsw::Clock& c_;
};

}  // namespace plat

#include "driver_set.hpp"

#include <cstdio>
#include <cstring>
#include <iterator>

namespace plat {
namespace {

using fsw::ParamDesc;
using fsw::ParamType;

const ParamDesc kParams[] = {
    {"pose_port", ParamType::kInt, "", 0, 65535, true, "UDP port the motion-capture pose packets arrive on"},
    {"pose_stale_after_us", ParamType::kInt, "us", 1000, 1000000, true, "newest pose older than this = stale"},
    {"pose_rate_hz", ParamType::kFloat, "Hz", 1, 1000, false, "bench only: rate bench_sim sends pose at", 100},
    {"bench_address", ParamType::kString, "", 7, 15, false, "bench only: IPv4 address of bench_sim", 0, "127.0.0.1"},
    {"fsw_address", ParamType::kString, "", 7, 15, false, "bench only: IPv4 address of the flight software", 0,
     "127.0.0.1"},
    {"can_transport", ParamType::kString, "", 3, 9, true, "\"socketcan\" (PF_CAN raw socket) or \"udp\" (bench)"},
    {"can_interface", ParamType::kString, "", 1, 15, false, "SocketCAN interface, e.g. can0 / vcan0", 0, "can0"},
    {"can_fsw_port", ParamType::kInt, "", 0, 65535, false, "udp transport: port the flight software binds", 47110},
    {"can_bench_port", ParamType::kInt, "", 0, 65535, false, "udp transport: port bench_sim binds", 47111},
    {"can_silent_timeout_us", ParamType::kInt, "us", 1000, 1000000, true, "no IMU frame for this long = silent bus"},
    {"camera_port", ParamType::kInt, "", 0, 65535, false, "bench only: UDP port of the camera frame chunks", 47120},
    {"camera_width", ParamType::kInt, "px", 16, 4096, false, "camera image width", 320},
    {"camera_height", ParamType::kInt, "px", 16, 4096, false, "camera image height", 240},
    {"camera_device", ParamType::kString, "", 1, 63, false, "flight only: V4L2 device", 0, "/dev/video0"},
    {"camera_exposure_us", ParamType::kInt, "us", 0, 100000, false, "flight only: 0 = auto exposure", 0},
    {"camera_rate_hz", ParamType::kFloat, "Hz", 1, 120, false, "camera frame rate", 30},
    {"gpio", ParamType::kString, "", 3, 8, true, "\"sim\" (bench) or \"libgpiod\" (aircraft)"},
    {"gpio_chip", ParamType::kString, "", 1, 63, false, "GPIO chip name/path/number", 0, "gpiochip0"},
    {"kill_line_offset", ParamType::kInt, "", -1, 1023, false, "kill line offset on the chip (-1 = none)", -1},
    {"kill_line_active_low", ParamType::kBool, "", 0, 0, false, "kill asserted = low level", 0},
    {"arm_switch_offset", ParamType::kInt, "", -1, 1023, false, "arm switch input offset (-1 = none)", -1},
    {"arm_switch_active_low", ParamType::kBool, "", 0, 0, false, "switch on = low level", 0},
    {"status_led_offset", ParamType::kInt, "", -1, 1023, false, "status LED output offset (-1 = none)", -1},
    {"require_arm_switch", ParamType::kBool, "", 0, 0, false, "arming needs the arm switch on", 0},
};

bool rule_transport(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const char* s = t.get_string("can_transport");
  if (std::strcmp(s, "socketcan") == 0 || std::strcmp(s, "udp") == 0) return true;
  std::snprintf(msg, cap, "can_transport '%s' is not socketcan or udp", s);
  return false;
}

bool rule_gpio(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const char* s = t.get_string("gpio");
  if (std::strcmp(s, "sim") == 0) return true;
  if (std::strcmp(s, "libgpiod") != 0) {
    std::snprintf(msg, cap, "gpio '%s' is not sim or libgpiod", s);
    return false;
  }
  if (t.get_int("kill_line_offset", -1) < 0) {
    std::snprintf(msg, cap, "gpio = libgpiod needs kill_line_offset");
    return false;
  }
  if (t.get_bool("require_arm_switch") && t.get_int("arm_switch_offset", -1) < 0) {
    std::snprintf(msg, cap, "require_arm_switch needs arm_switch_offset");
    return false;
  }
  return true;
}

bool rule_ports_distinct(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const std::int64_t p = t.get_int("pose_port"), a = t.get_int("can_fsw_port", 47110),
                     b = t.get_int("can_bench_port", 47111), c = t.get_int("camera_port", 47120);
  // 0 = kernel-chosen port (tests): never a clash.
  auto clash = [](std::int64_t x, std::int64_t y) { return x != 0 && x == y; };
  if (!clash(p, a) && !clash(p, b) && !clash(p, c) && !clash(a, b) && !clash(a, c) && !clash(b, c)) return true;
  std::snprintf(msg, cap, "pose_port, can_fsw_port, can_bench_port and camera_port must differ");
  return false;
}

const fsw::CrossRule kRules[] = {
    {"can_transport", "can_transport is socketcan or udp", rule_transport},
    {"gpio", "gpio is sim or libgpiod; libgpiod needs the kill line (and the arm switch if required)", rule_gpio},
    {"ports_distinct", "the bench's UDP ports are all different", rule_ports_distinct},
};

}  // namespace

const fsw::TableSchema kDriversSchema = {
    "drivers", "hil/bench.toml", "Real drivers and bench links (fsw --hil / --flight).",
    kParams, std::size(kParams), kRules, std::size(kRules)};

bool load_driver_config(const char* path, DriverConfig& out, std::string& error, fsw::EventService* events) {
  // Table is large (two images of 64 params): keep it off the stack.
  std::unique_ptr<fsw::Table> table(new fsw::Table(kDriversSchema));
  if (table->load(path, events, "DRIVERS") != fsw::TableStatus::kOk || !table->activate()) {
    error = table->last_error();
    return false;
  }
  const fsw::TableImage& t = table->active();
  out.pose_port = static_cast<std::uint16_t>(t.get_int("pose_port"));
  out.pose_stale_after_us = static_cast<std::uint32_t>(t.get_int("pose_stale_after_us"));
  out.bench_address = t.get_string("bench_address");
  out.can_socketcan = std::strcmp(t.get_string("can_transport"), "socketcan") == 0;
  out.can_interface = t.get_string("can_interface");
  out.can_fsw_port = static_cast<std::uint16_t>(t.get_int("can_fsw_port", 47110));
  out.can_bench_port = static_cast<std::uint16_t>(t.get_int("can_bench_port", 47111));
  out.can_silent_timeout_us = static_cast<std::uint32_t>(t.get_int("can_silent_timeout_us"));
  out.camera_port = static_cast<std::uint16_t>(t.get_int("camera_port", 47120));
  out.camera_width = static_cast<std::uint16_t>(t.get_int("camera_width", 320));
  out.camera_height = static_cast<std::uint16_t>(t.get_int("camera_height", 240));
  out.camera_device = t.get_string("camera_device");
  out.camera_exposure_us = static_cast<std::uint32_t>(t.get_int("camera_exposure_us", 0));
  out.camera_rate_hz = t.get_float("camera_rate_hz", 30.0);
  out.gpio_libgpiod = std::strcmp(t.get_string("gpio"), "libgpiod") == 0;
  out.gpio_chip = t.get_string("gpio_chip");
  out.kill_line_offset = static_cast<int>(t.get_int("kill_line_offset", -1));
  out.kill_line_active_low = t.get_bool("kill_line_active_low");
  out.arm_switch_offset = static_cast<int>(t.get_int("arm_switch_offset", -1));
  out.arm_switch_active_low = t.get_bool("arm_switch_active_low");
  out.status_led_offset = static_cast<int>(t.get_int("status_led_offset", -1));
  out.require_arm_switch = t.get_bool("require_arm_switch");
  return true;
}

void DriverSet::open_can(const DriverConfig& cfg) {
  CanChannel* ch = nullptr;
  if (cfg.can_socketcan) {
    can_fd_.reset(new FdCanChannel);
    report_.can_ok = can_fd_->open_socketcan(cfg.can_interface.c_str()) == CanIo::kOk;
    report_.can_errno = can_fd_->last_errno();
    ch = can_fd_.get();
  } else {
    can_udp_.reset(new UdpCanChannel);
    Endpoint bench{};
    if (!Endpoint::parse(cfg.bench_address.c_str(), cfg.can_bench_port, bench)) bench = Endpoint::loopback(cfg.can_bench_port);
    report_.can_ok = can_udp_->open(Endpoint::any(cfg.can_fsw_port), bench) == CanIo::kOk;
    report_.can_errno = can_udp_->last_errno();
    ch = can_udp_.get();
  }
  // The bus object exists even when the channel failed: it reports channel_down and refuses
  // commands, which the apps see as device errors instead of a missing device.
  CanBusConfig bc;
  bc.silent_timeout_us = cfg.can_silent_timeout_us;
  can_bus_.reset(new CanBus(*ch, clock_, bc));
}

void DriverSet::open_gpio(const DriverConfig& cfg) {
  if (!cfg.gpio_libgpiod) {
    // Bench/SIL: a simulated kill line that starts asserted (motors killed).
    kill_.reset(new SimGpioLine(true, true));
    report_.kill_line_ok = true;
    motor_.reset(new GpioMotorSwitch(*kill_, nullptr, nullptr, can_bus_.get(), MotorSwitchConfig{false}));
    return;
  }
  auto open_line = [&](int offset, bool output, bool active_low, bool initial, bool& ok) -> std::unique_ptr<GpioLine> {
    std::unique_ptr<LibgpiodLine> l(new LibgpiodLine);
    ok = false;
    if (offset >= 0) {
      GpioLineConfig lc;
      lc.chip = cfg.gpio_chip.c_str();
      lc.offset = static_cast<unsigned>(offset);
      lc.output = output;
      lc.active_low = active_low;
      lc.initial_asserted = initial;
      ok = l->open(lc) == fsw::dev::DevStatus::kOk;
      if (!ok) report_.gpio_errno = l->last_errno();
    }
    return l;
  };
  kill_ = open_line(cfg.kill_line_offset, true, cfg.kill_line_active_low, true, report_.kill_line_ok);
  arm_sw_ = open_line(cfg.arm_switch_offset, false, cfg.arm_switch_active_low, false, report_.arm_switch_ok);
  led_ = open_line(cfg.status_led_offset, true, false, false, report_.led_ok);
  motor_.reset(new GpioMotorSwitch(*kill_, arm_sw_.get(), led_.get(), can_bus_.get(),
                                   MotorSwitchConfig{cfg.require_arm_switch}));
}

void DriverSet::open_camera(const DriverConfig& cfg) {
  if (profile_ == DriverProfile::kBench) {
    UdpCameraConfig cc;
    cc.port = cfg.camera_port;
    cc.width = cfg.camera_width;
    cc.height = cfg.camera_height;
    cam_udp_.reset(new UdpCameraSource(clock_, cc));
    report_.camera_ok = cam_udp_->open() == NetStatus::kOk;
    return;
  }
  V4l2CameraConfig vc;
  vc.device = cfg.camera_device;
  vc.width = cfg.camera_width;
  vc.height = cfg.camera_height;
  vc.exposure_us = cfg.camera_exposure_us;
  vc.frame_rate_hz = cfg.camera_rate_hz;
  cam_v4l2_.reset(new V4l2Camera(clock_));
  report_.camera_ok = cam_v4l2_->open(vc) == fsw::dev::DevStatus::kOk;
}

bool DriverSet::open(const DriverConfig& cfg) {
  cfg_ = cfg;
  report_ = DriverReport{};
  if (profile_ == DriverProfile::kFlight && !cfg.gpio_libgpiod) return false;  // never fly a simulated kill line
  PoseUdpConfig pc;
  pc.port = cfg.pose_port;
  pc.stale_after_us = cfg.pose_stale_after_us;
  pose_.reset(new UdpPoseSource(clock_, pc));
  report_.pose_ok = pose_->open() == NetStatus::kOk;
  open_can(cfg);
  open_gpio(cfg);
  open_camera(cfg);
  return true;
}

fsw::DeviceSet DriverSet::devices() {
  fsw::DeviceSet d;
  d.pose = report_.pose_ok ? pose_.get() : nullptr;
  d.imu = can_bus_.get();
  d.attitude = can_bus_.get();
  d.motor = motor_.get();
  if (cam_udp_ && report_.camera_ok) d.down_camera = cam_udp_.get();
  if (cam_v4l2_ && report_.camera_ok) d.down_camera = cam_v4l2_.get();
  d.command_uplink = &uplink_;
  d.telemetry_downlink = &downlink_;
  return d;
}

std::string DriverSet::describe() const {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "drivers (%s):\n"
                "  pose      UDP :%u                %s\n"
                "  can       %s %-18s %s (errno %d)\n"
                "  camera    %s %s\n"
                "  kill line %s %s\n"
                "  arm sw    %s\n"
                "  led       %s\n",
                profile_ == DriverProfile::kFlight ? "flight" : "bench", cfg_.pose_port, report_.pose_ok ? "OK" : "FAILED",
                cfg_.can_socketcan ? "socketcan" : "udp", cfg_.can_socketcan ? cfg_.can_interface.c_str() : "",
                report_.can_ok ? "OK" : "FAILED", report_.can_errno,
                profile_ == DriverProfile::kFlight ? cfg_.camera_device.c_str() : "udp",
                report_.camera_ok ? "OK" : "FAILED", cfg_.gpio_libgpiod ? "libgpiod" : "simulated",
                report_.kill_line_ok ? "OK" : "FAILED (arming refused)",
                cfg_.arm_switch_offset < 0 ? "not fitted" : (report_.arm_switch_ok ? "OK" : "FAILED"),
                cfg_.status_led_offset < 0 ? "not fitted" : (report_.led_ok ? "OK" : "FAILED"));
  return buf;
}

}  // namespace plat

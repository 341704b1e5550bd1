// Base of the autonomy app-shell test groups (TEST_GROUP_BASE(Name, AutonomyShellRig)): an
// AutonomyApp on the shipped tables/autonomy.toml over a real bus, fed with POSE.STATE and
// AUTONOMY commands and stepped at its 20 Hz rate; the latest AUTONOMY.STATUS is read back.
#pragma once

#include <cstring>

#include "app_bus_rig.hpp"
#include "msg/camera_msgs.hpp"
#include "msg/control_msgs.hpp"
#include "msg/pose_msgs.hpp"
#include "msg/touchdown_msgs.hpp"
#include "autonomy_app.hpp"
#include "fsw/table.hpp"

namespace test_support {

class AutonomyShellRig : public AppBusRig {
 protected:
  // registry: when given, the app's table is registered in it as the executive would.
  void open_autonomy(fsw::TableRegistry* registry = nullptr, std::uint16_t event_burst = 0) {
    open_bus(event_burst);
    ctx.tables_dir = "tables";
    if (registry != nullptr) {
      fsw::TableRegistrationScope scope(*registry, "autonomy");
      app = new autonomy::AutonomyApp();
    } else {
      app = new autonomy::AutonomyApp();
    }
    ctx.devices.motor = &motor;
    app->attach(ctx);
    CHECK(app->init(ctx) == fsw::Status::kOk);
    publish_readiness();
    CHECK(sb->create_pipe("T_STATUS", 8, status_pipe) == fsw::SbStatus::kOk);
    CHECK(sb->subscribe_latest(status_pipe, autonomy::kAutonomyStatusMid) == fsw::SbStatus::kOk);
  }
  void close_autonomy() {
    delete app;
    app = nullptr;
    close_bus();
  }
  void pose(double x, double y, double z, bool valid = true) {
    pose::VehicleStatePkt p{};
    fsw::init_tlm(p, pose::kPoseStateMid);
    p.position_m[0] = x;
    p.position_m[1] = y;
    p.position_m[2] = z;
    p.quat_wxyz[0] = 1;
    p.flags = valid ? (pose::kFlagValid | pose::kFlagVelocityValid) : pose::kFlagStale;
    sb->publish(&p, sizeof p);
  }
  // The pre-flight gates' inputs as the other apps publish them: touchdown monitor's IMU flag,
  // control's output (inner-loop command status), camera HK. step() publishes them each
  // cycle with these values.
  bool imu_live = true, motor_link = true, camera_present = true;
  control::OutputMode control_mode = control::OutputMode::kOff;
  void publish_readiness() {
    touchdown::TouchdownStatusPkt t{};
    fsw::init_tlm(t, touchdown::kTouchdownStatusMid);
    t.imu_silent = imu_live ? 0 : 1;
    sb->publish(&t, sizeof t);
    control::ControlOutputPkt c{};
    fsw::init_tlm(c, control::kControlOutputMid);
    c.mode = static_cast<std::uint8_t>(control_mode);
    c.sink_status = static_cast<std::uint8_t>(motor_link ? fsw::dev::DevStatus::kOk : fsw::dev::DevStatus::kNotOpen);
    sb->publish(&c, sizeof c);
    camera::HkPkt h{};
    fsw::init_tlm(h, camera::kHkMid);
    h.camera_present = camera_present ? 1 : 0;
    sb->publish(&h, sizeof h);
  }
  void send(std::uint8_t fc) {
    autonomy::AutonomyNoArgCmd c{};
    fsw::init_cmd(c, autonomy::kAutonomyCmdMid, fc);
    sb->publish(&c, sizeof c);
  }
  // One 20 Hz cycle; returns the status it published (zeroed if none).
  autonomy::AutonomyStatusPkt step() {
    publish_readiness();
    t_us += 50000;
    clock.advance_to(t_us);
    app->cycle(t_us);
    autonomy::AutonomyStatusPkt s{};
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    std::size_t len = 0;
    if (sb->receive(status_pipe, buf, sizeof buf, len) == fsw::SbStatus::kOk) std::memcpy(&s, buf, sizeof s);
    return s;
  }

  // The motor switch autonomy checks is attached (it never arms or cuts it: control does).
  class NoMotor final : public fsw::dev::MotorSwitch {
   public:
    fsw::dev::DevStatus arm() override { return fsw::dev::DevStatus::kOk; }
    fsw::dev::DevStatus cut() override { return fsw::dev::DevStatus::kOk; }
    bool armed() const override { return false; }
  } motor;
  autonomy::AutonomyApp* app = nullptr;
  fsw::PipeId status_pipe = fsw::kInvalidPipe;
  std::uint64_t t_us = 0;
};

}  // namespace test_support

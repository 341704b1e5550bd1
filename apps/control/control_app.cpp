#include "control_app.hpp"

#include <cstring>

#include "msg/autonomy_msgs.hpp"
#include "msg/pose_msgs.hpp"

namespace control {

namespace {
}  // namespace

std::unique_ptr<fsw::App> make_control_app() { return std::unique_ptr<fsw::App>(new ControlApp()); }

void ControlApp::register_app_messages(fsw::MessageDictionary& d) const {
  fsw::add_tlm<ControlOutputPkt>(d, "CONTROL.OUTPUT", kControlOutputMid, "Inner-loop command sent, 100 Hz");
  fsw::add_tlm<ControlHkPkt>(d, "CONTROL.HK", kControlHkMid, "control housekeeping");
}

fsw::Status ControlApp::start(fsw::AppContext& ctx) {
  fsw::SoftwareBus& sb = *ctx.sb;
  if (sb.create_pipe("CTL_IN", 4, in_pipe_) != fsw::SbStatus::kOk ||
      sb.subscribe_latest(in_pipe_, pose::kPoseStateMid) != fsw::SbStatus::kOk ||
      sb.subscribe_latest(in_pipe_, autonomy::kAutonomyStatusMid) != fsw::SbStatus::kOk) {
    return fsw::Status::kError;
  }
  fsw::init_tlm(out_, kControlOutputMid);
  fsw::init_tlm(hk_, kControlHkMid);
  if (ctx.devices.attitude == nullptr) {
    event(kEvCtlSink, fsw::EventType::kError, "no attitude sink in this configuration");
  }
  event(kEvCtlStarted, fsw::EventType::kInfo, "control started: hover %.2f N, tilt %.2f rad", pid_.hover_thrust_n(),
        params().max_tilt_rad);
  return fsw::Status::kOk;
}

void ControlApp::on_reset_counters() {
  std::memset(&hk_.commands_sent, 0, sizeof(ControlHkPkt) - offsetof(ControlHkPkt, commands_sent));
}

void ControlApp::read_inputs(std::uint64_t cycle_us) {
  std::size_t len = 0;
  for (int k = 0; k < 4 && ctx_->sb->receive(in_pipe_, rx_, sizeof rx_, len) == fsw::SbStatus::kOk; ++k) {
    const fsw::MsgId mid = fsw::get_msg_id(rx_);
    if (mid == pose::kPoseStateMid && len == sizeof(pose::VehicleStatePkt)) {
      pose::VehicleStatePkt p;
      std::memcpy(&p, rx_, sizeof p);
      have_state_ = true;
      state_valid_ = (p.flags & pose::kFlagValid) != 0 && (p.flags & pose::kFlagVelocityValid) != 0;
      state_.time_us = p.time_us;
      for (int i = 0; i < 3; ++i) {
        state_.position_m[i] = p.position_m[i];
        state_.velocity_mps[i] = p.velocity_mps[i];
      }
      state_.yaw_rad = p.euler_rad[2];
    } else if (mid == autonomy::kAutonomyStatusMid && len == sizeof(autonomy::AutonomyStatusPkt)) {
      autonomy::AutonomyStatusPkt s;
      std::memcpy(&s, rx_, sizeof s);
      have_sp_ = true;
      // The cycle's own time stamp, not a fresh clock read: on the real clock a later read
      // would be newer than now_us in compute() and the unsigned age would wrap.
      sp_rx_us_ = cycle_us;
      sp_flags_ = s.flags;
      for (int i = 0; i < 3; ++i) sp_.position_m[i] = s.setpoint_m[i];
      sp_.yaw_rad = s.yaw_sp_rad;
      sp_.max_speed_z_mps = s.max_speed_z_mps;
      sp_.precise_xy = (s.flags & autonomy::kStPreciseXy) != 0;
    }
  }
}

void ControlApp::drive_motor_switch(bool enable) {
  fsw::dev::MotorSwitch* m = ctx_->devices.motor;
  if (m == nullptr) return;
  // Arm only on autonomy's off -> on edge: a switch cut by the touchdown monitor (or anyone)
  // stays cut while autonomy still says "motors on" in the same phase.
  const bool rising = enable && !last_enable_;
  last_enable_ = enable;
  if (rising && !m->armed()) {
    const fsw::dev::DevStatus st = m->arm();
    if (st == fsw::dev::DevStatus::kOk) {
      ++hk_.motor_arms;
      event(kEvCtlMotor, fsw::EventType::kInfo, "motors armed");
    } else {
      event(kEvCtlMotor, fsw::EventType::kError, "motor arm failed: %s", fsw::dev::to_string(st));
    }
  } else if (!enable && m->armed()) {
    const fsw::dev::DevStatus st = m->cut();
    if (st == fsw::dev::DevStatus::kOk) {
      ++hk_.motor_cuts;
      event(kEvCtlMotor, fsw::EventType::kInfo, "motors cut");
    } else {
      event(kEvCtlMotor, fsw::EventType::kCritical, "motor cut failed: %s", fsw::dev::to_string(st));
    }
  }
}

OutputMode ControlApp::compute(std::uint64_t now_us, fsw::dev::AttitudeCommand& cmd) {
  const bool sp_fresh = have_sp_ && now_us - sp_rx_us_ <= params().setpoint_timeout_us;
  if (have_sp_ && !sp_fresh) ++hk_.stale_inputs;
  const bool motors = sp_fresh ? (sp_flags_ & autonomy::kStMotorsEnabled) != 0 : (last_mode_ != OutputMode::kOff);
  cmd = fsw::dev::AttitudeCommand{};
  cmd.time_us = now_us;
  if (!motors) {
    was_position_ = false;
    return OutputMode::kOff;
  }
  const bool want_position = sp_fresh && (sp_flags_ & autonomy::kStControlActive) != 0 &&
                             (sp_flags_ & autonomy::kStBlindDescent) == 0;
  if (want_position && have_state_ && state_valid_) {
    if (!was_position_) pid_.reset(state_);
    const double dt_s = (last_cycle_us_ != 0 && now_us > last_cycle_us_) ? (now_us - last_cycle_us_) * 1e-6 : 0.01;
    cmd = pid_.step(state_, sp_, dt_s > 0.05 ? 0.05 : dt_s);
    cmd.time_us = now_us;
    was_position_ = true;
    return OutputMode::kPosition;
  }
  // Flying without a usable pose or without a fresh setpoint: level, slightly below hover,
  // so the vehicle settles down instead of drifting off at altitude.
  was_position_ = false;
  cmd = pid_.blind_descent(now_us, state_.yaw_rad, params().blind_hover_fraction);
  ++hk_.blind_cycles;
  return OutputMode::kBlind;
}

void ControlApp::publish(std::uint64_t now_us, OutputMode mode, const fsw::dev::AttitudeCommand& cmd,
                         fsw::dev::DevStatus sink_st) {
  const ControlDiag& d = pid_.diag();
  out_.mode = static_cast<std::uint8_t>(mode);
  out_.tilt_limited = (mode == OutputMode::kPosition && d.tilt_limited) ? 1 : 0;
  out_.thrust_limited = (mode == OutputMode::kPosition && d.thrust_limited) ? 1 : 0;
  out_.sink_status = static_cast<std::uint8_t>(sink_st);
  out_.roll_rad = cmd.roll_rad;
  out_.pitch_rad = cmd.pitch_rad;
  out_.yaw_rad = cmd.yaw_rad;
  out_.thrust_n = cmd.collective_thrust_n;
  for (int i = 0; i < 3; ++i) {
    out_.tracked_setpoint_m[i] = static_cast<float>(d.tracked_setpoint_m[i]);
    out_.accel_demand_mps2[i] = static_cast<float>(d.accel_demand_mps2[i]);
    out_.integrator_mps2[i] = static_cast<float>(d.integrator_mps2[i]);
  }
  hk_.tilt_limited += out_.tilt_limited;
  hk_.thrust_limited += out_.thrust_limited;
  fsw::set_timestamp_us(&out_, now_us);
  ctx_->sb->publish(&out_, sizeof out_);
}

void ControlApp::step(std::uint64_t now_us) {
  read_inputs(now_us);
  fsw::dev::AttitudeCommand cmd;
  const OutputMode mode = compute(now_us, cmd);
  if (mode != last_mode_ && mode == OutputMode::kBlind) {
    event(kEvCtlBlind, fsw::EventType::kError, "flying blind: level at %.0f%% hover thrust",
          params().blind_hover_fraction * 100.0);
  }
  drive_motor_switch(mode != OutputMode::kOff);
  fsw::dev::DevStatus st = fsw::dev::DevStatus::kNotOpen;
  if (ctx_->devices.attitude != nullptr) {
    st = ctx_->devices.attitude->send(cmd);
    if (st == fsw::dev::DevStatus::kOk) {
      ++hk_.commands_sent;
    } else {
      ++hk_.sink_errors;
    }
  }
  publish(now_us, mode, cmd, st);
  last_mode_ = mode;
  last_cycle_us_ = now_us;
}

void ControlApp::publish_hk(std::uint64_t now_us) {
  fill_hk_common(hk_.common, table().crc());
  fsw::set_timestamp_us(&hk_, now_us);
  ctx_->sb->publish(&hk_, sizeof hk_);
}

}  // namespace control

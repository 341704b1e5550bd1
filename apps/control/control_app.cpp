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
  // A clock behind the inputs' arrival has stepped back: their ages count from now, so a step
  // back can keep an old pose or setpoint alive for one timeout at most, never for the step.
  if (cycle_us < pose_rx_us_) pose_rx_us_ = cycle_us;
  if (cycle_us < sp_rx_us_) sp_rx_us_ = cycle_us;
  std::size_t len = 0;
  for (int k = 0; k < 4 && ctx_->sb->receive(in_pipe_, rx_, sizeof rx_, len) == fsw::SbStatus::kOk; ++k) {
    const fsw::MsgId mid = fsw::get_msg_id(rx_);
    if (mid == pose::kPoseStateMid && len == sizeof(pose::VehicleStatePkt)) {
      pose::VehicleStatePkt p;
      std::memcpy(&p, rx_, sizeof p);
      const bool valid = (p.flags & pose::kFlagValid) != 0 && (p.flags & pose::kFlagVelocityValid) != 0;
      // Fresh: valid and not the last one again (a pose app repeating an old sample is not).
      // Not "newer": after a clock step back every new sample is older than the last one.
      if (valid && (!have_state_ || p.time_us != state_.time_us)) pose_rx_us_ = cycle_us;
      have_state_ = true;
      state_valid_ = valid;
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
      blind_.note_takeoff_point(pose_problem(last_cycle_us_) == BlindCause::kNone, state_.position_m[2]);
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

BlindCause ControlApp::pose_problem(std::uint64_t now_us) const {
  if (!have_state_ || !state_valid_) return BlindCause::kPoseInvalid;
  if (now_us > pose_rx_us_ && now_us - pose_rx_us_ > params().pose_timeout_us) return BlindCause::kPoseStale;
  return BlindCause::kNone;
}

OutputMode ControlApp::compute(std::uint64_t now_us, fsw::dev::AttitudeCommand& cmd) {
  const bool sp_fresh = have_sp_ && now_us - sp_rx_us_ <= params().setpoint_timeout_us;
  if (have_sp_ && !sp_fresh) ++hk_.stale_inputs;
  cmd = fsw::dev::AttitudeCommand{};
  cmd.time_us = now_us;
  if (cut_latched_) {
    // Cut at the blind-descent bound: stays cut until autonomy itself turns the motors off.
    if (!(sp_fresh && (sp_flags_ & autonomy::kStMotorsEnabled) == 0)) return OutputMode::kCut;
    cut_latched_ = false;
  }
  const bool motors = sp_fresh ? (sp_flags_ & autonomy::kStMotorsEnabled) != 0 : (last_mode_ != OutputMode::kOff);
  if (!motors) {
    was_position_ = false;
    blind_.end();
    return OutputMode::kOff;
  }
  const BlindCause pose_cause = pose_problem(now_us);
  if (pose_cause == BlindCause::kPoseStale && !pose_stale_reported_) {
    pose_stale_reported_ = true;
    event(kEvCtlStale, fsw::EventType::kError, "pose state %.0f ms old (limit %.0f ms): not flown on",
          static_cast<double>(now_us - pose_rx_us_) * 1e-3, static_cast<double>(params().pose_timeout_us) * 1e-3);
  } else if (pose_cause == BlindCause::kNone) {
    pose_stale_reported_ = false;
  }
  BlindCause cause = pose_cause;
  if (!sp_fresh) {
    cause = BlindCause::kSetpointStale;
  } else if ((sp_flags_ & autonomy::kStControlActive) == 0 || (sp_flags_ & autonomy::kStBlindDescent) != 0) {
    cause = BlindCause::kCommanded;
  }
  if (cause != BlindCause::kNone) {
    was_position_ = false;
    return fly_blind(now_us, cause, cmd);
  }
  if (blind_.active()) end_blind(now_us);
  blind_.note_valid_state(state_.position_m[2], state_.velocity_mps[2]);
  if (!was_position_) pid_.reset(state_);
  const double dt_s = (last_cycle_us_ != 0 && now_us > last_cycle_us_) ? (now_us - last_cycle_us_) * 1e-6 : 0.01;
  cmd = pid_.step(state_, sp_, dt_s > 0.05 ? 0.05 : dt_s);
  cmd.time_us = now_us;
  was_position_ = true;
  return OutputMode::kPosition;
}

// Level, open-loop thrust (BlindDescent), and the motors cut once its bound is reached: an
// aircraft with nothing to steer by comes down and stops its rotors within a known time.
OutputMode ControlApp::fly_blind(std::uint64_t now_us, BlindCause cause, fsw::dev::AttitudeCommand& cmd) {
  if (!blind_.active()) {
    blind_.begin(now_us, cause);
    const BlindDescentConfig& c = blind_.config();
    event(kEvCtlBlind, fsw::EventType::kError,
          "blind descent (%s): cut within %.1f s = %.2f m above take-off / %.2f m/s + entry %.1f s + margin %.1f s",
          to_string(cause), blind_.bound_s(), blind_.height_m(), c.rate_mps, blind_.entry_s(), c.margin_s);
  }
  if (blind_.expired(now_us)) {
    event(kEvCtlBlindCut, fsw::EventType::kCritical, "blind descent bound %.1f s reached (%s): cutting the motors",
          blind_.bound_s(), to_string(blind_.cause()));
    blind_.end();
    cut_latched_ = true;
    return OutputMode::kCut;
  }
  cmd.yaw_rad = static_cast<float>(state_.yaw_rad);
  cmd.collective_thrust_n = static_cast<float>(blind_.thrust_n(now_us));
  ++hk_.blind_cycles;
  return OutputMode::kBlind;
}

void ControlApp::end_blind(std::uint64_t now_us) {
  event(kEvCtlBlindEnd, fsw::EventType::kInfo, "blind descent (%s) ended after %.2f s: pose and setpoint usable",
        to_string(blind_.cause()), blind_.elapsed_s(now_us));
  blind_.end();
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
  drive_motor_switch(mode != OutputMode::kOff && mode != OutputMode::kCut);
  fsw::dev::DevStatus st = fsw::dev::DevStatus::kNotOpen;
  if (ctx_->devices.attitude != nullptr) {
    st = ctx_->devices.attitude->send(cmd);
    if (st == fsw::dev::DevStatus::kOk) {
      ++hk_.commands_sent;
    } else {
      ++hk_.sink_errors;
    }
  }
  check_command_path(mode, st);
  publish(now_us, mode, cmd, st);
  last_mode_ = mode;
  last_cycle_us_ = now_us;
}

// An armed vehicle whose inner loop no longer takes commands flies on its last setpoint with
// nothing steering it: after sink_error_cut_cycles refusals in a row the kill line cuts.
void ControlApp::check_command_path(OutputMode mode, fsw::dev::DevStatus st) {
  const bool flying = mode == OutputMode::kPosition || mode == OutputMode::kBlind || mode == OutputMode::kIdle;
  // No sink at all is the configuration (start-up ERROR event; autonomy's gate refuses TAKEOFF).
  if (st == fsw::dev::DevStatus::kOk || !flying || ctx_->devices.attitude == nullptr) {
    sink_errors_in_row_ = 0;
    return;
  }
  if (++sink_errors_in_row_ < params().sink_error_cut_cycles) return;
  event(kEvCtlLinkCut, fsw::EventType::kCritical, "inner loop refused %u commands in a row (%s): cutting the motors",
        sink_errors_in_row_, fsw::dev::to_string(st));
  sink_errors_in_row_ = 0;
  blind_.end();
  cut_latched_ = true;
  drive_motor_switch(false);
}

void ControlApp::publish_hk(std::uint64_t now_us) {
  fill_hk_common(hk_.common, table().crc());
  fsw::set_timestamp_us(&hk_, now_us);
  ctx_->sb->publish(&hk_, sizeof hk_);
}

}  // namespace control

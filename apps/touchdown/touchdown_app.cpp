#include "touchdown_app.hpp"

#include <cstdio>
#include <cstring>

#include "msg/autonomy_msgs.hpp"
#include "msg/pose_msgs.hpp"

namespace touchdown {

namespace {
const fsw::FieldDesc kStatusFields[] = {
    FSW_FIELD(TouchdownStatusPkt, armed, kU8, "", "monitor armed"),
    FSW_FIELD(TouchdownStatusPkt, fired, kU8, "", "touchdown detected (latched)"),
    FSW_FIELD(TouchdownStatusPkt, motor_cut, kU8, "", "motor switch accepted the cut"),
    FSW_FIELD(TouchdownStatusPkt, imu_silent, kU8, "", "1: no IMU sample for imu_silent_cycles cycles (autonomy's pre-flight gate)"),
    FSW_FIELD(TouchdownStatusPkt, candidates, kU32, "", "impulse candidates since arming"),
    FSW_FIELD(TouchdownStatusPkt, fire_time_us, kU64, "us", "IMU time of the detection"),
    FSW_FIELD(TouchdownStatusPkt, filtered_fz_mps2, kF32, "m/s^2", "median-filtered body-z specific force"),
    FSW_FIELD(TouchdownStatusPkt, baseline_fz_mps2, kF32, "m/s^2", "baseline"),
    FSW_FIELD(TouchdownStatusPkt, peak_rise_mps2, kF32, "m/s^2", "largest rise since arming"),
};
const fsw::FieldDesc kHkFields[] = {
    FSW_FIELD(TouchdownHkPkt, common.cmd_count, kU16, "", "commands accepted"),
    FSW_FIELD(TouchdownHkPkt, common.cmd_error_count, kU16, "", "commands rejected"),
    FSW_FIELD(TouchdownHkPkt, common.table_crc, kU32, "", "CRC-32 of the active touchdown table"),
    FSW_FIELD(TouchdownHkPkt, imu_samples, kU32, "", "IMU samples drained"),
    FSW_FIELD(TouchdownHkPkt, imu_dropped, kU32, "", "IMU samples dropped by the source"),
    FSW_FIELD(TouchdownHkPkt, detections, kU32, "", "touchdowns detected"),
    FSW_FIELD(TouchdownHkPkt, arm_count, kU32, "", "times armed"),
    FSW_FIELD(TouchdownHkPkt, cut_errors, kU32, "", "motor cut failures"),
    FSW_FIELD(TouchdownHkPkt, no_imu_cycles, kU32, "", "armed cycles without an IMU sample"),
};
}  // namespace

std::unique_ptr<fsw::App> make_touchdown_app() { return std::unique_ptr<fsw::App>(new TouchdownApp()); }

void TouchdownApp::register_messages(fsw::MessageDictionary& d) const {
  fsw::add_message(d, "TOUCHDOWN.NOOP", kTouchdownCmdMid, fsw::MsgKind::kCommand, kFcNoop, sizeof(TouchdownNoArgCmd), "No-op");
  fsw::add_message(d, "TOUCHDOWN.RESET_COUNTERS", kTouchdownCmdMid, fsw::MsgKind::kCommand, kFcResetCounters,
          sizeof(TouchdownNoArgCmd), "Zero touchdown counters");
  fsw::add_message(d, "TOUCHDOWN.STATUS", kTouchdownStatusMid, fsw::MsgKind::kTelemetry, 0, sizeof(TouchdownStatusPkt),
          "Touchdown monitor state, 200 Hz", kStatusFields);
  fsw::add_message(d, "TOUCHDOWN.HK", kTouchdownHkMid, fsw::MsgKind::kTelemetry, 0, sizeof(TouchdownHkPkt),
          "touchdown housekeeping", kHkFields);
}

bool TouchdownApp::params_valid(const TouchdownParams& p, char* why, std::size_t cap) const {
  if (TouchdownDetector::config_valid(p)) return true;
  std::snprintf(why, cap, "touchdown detector parameters inconsistent");
  return false;
}

fsw::Status TouchdownApp::start(fsw::AppContext& ctx) {
  fsw::SoftwareBus& sb = *ctx.sb;
  if (sb.create_pipe("TD_IN", 2, in_pipe_) != fsw::SbStatus::kOk ||
      sb.subscribe_latest(in_pipe_, autonomy::kAutonomyStatusMid) != fsw::SbStatus::kOk ||
      sb.subscribe_latest(in_pipe_, pose::kPoseStateMid) != fsw::SbStatus::kOk) {
    return fsw::Status::kError;
  }
  fsw::init_tlm(status_, kTouchdownStatusMid);
  fsw::init_tlm(hk_, kTouchdownHkMid);
  if (ctx.devices.imu == nullptr) {
    event(kEvTdNoImu, fsw::EventType::kError, "no IMU in this configuration: touchdown cannot be detected");
  }
  if (ctx.devices.motor == nullptr) {
    event(kEvTdCutFailed, fsw::EventType::kError, "no motor switch in this configuration");
  }
  event(kEvTdStarted, fsw::EventType::kInfo, "touchdown started: impulse %.1f m/s^2, jerk %.0f m/s^3",
        params().impulse_mps2, params().jerk_mps3);
  return fsw::Status::kOk;
}

void TouchdownApp::on_reset_counters() {
  hk_.imu_samples = 0;
  hk_.detections = 0;
  hk_.arm_count = 0;
  hk_.cut_errors = 0;
  hk_.no_imu_cycles = 0;
}

void TouchdownApp::read_inputs() {
  std::size_t len = 0;
  for (int k = 0; k < 2 && ctx_->sb->receive(in_pipe_, rx_, sizeof rx_, len) == fsw::SbStatus::kOk; ++k) {
    const fsw::MsgId mid = fsw::get_msg_id(rx_);
    if (mid == autonomy::kAutonomyStatusMid && len == sizeof(autonomy::AutonomyStatusPkt)) {
      autonomy::AutonomyStatusPkt s;
      std::memcpy(&s, rx_, sizeof s);
      arm_request_ = (s.flags & autonomy::kStTouchdownArmed) != 0;
      setpoint_z_m_ = s.setpoint_m[2];
    } else if (mid == pose::kPoseStateMid && len == sizeof(pose::VehicleStatePkt)) {
      pose::VehicleStatePkt p;
      std::memcpy(&p, rx_, sizeof p);
      pose_new_ = true;
      pose_valid_ = (p.flags & pose::kFlagValid) != 0;
      pose_time_us_ = p.time_us;
      pose_z_m_ = p.position_m[2];
    }
  }
}

// The accelerometer's backup while armed: a silent IMU cannot see the contact and a saturated
// one can clip the impulse below the detector's rise, the pose still shows a vehicle held up
// although commanded below. Without it such a descent would end with the motors running on
// the ground (or an abort climb). The impulse, when it shows, is seen within milliseconds,
// long before the pose window closes.
void TouchdownApp::check_pose_contact() {
  // Latched like the detector's own verdict: reported as fired until the monitor is disarmed.
  if (!det_.status().armed) pose_contact_.reset();
  const bool use = det_.status().armed && !det_.status().fired && !motor_cut_;
  if (!use || !pose_new_) {
    pose_new_ = false;
    return;
  }
  pose_new_ = false;
  if (!pose_contact_.feed(pose_time_us_, pose_valid_, pose_z_m_, setpoint_z_m_)) return;
  ++hk_.detections;
  cut_motors();
  event(kEvTdPoseContact, fsw::EventType::kInfo,
        "contact seen by pose (%s): still %.1f s at %.3f m, commanded %.2f m below: motors cut",
        status_.imu_silent != 0 ? "IMU silent" : "no impulse seen", params().pose_contact_still_s, pose_z_m_,
        pose_z_m_ - setpoint_z_m_);
}

void TouchdownApp::cut_motors() {
  fsw::dev::MotorSwitch* m = ctx_->devices.motor;
  const fsw::dev::DevStatus st = m != nullptr ? m->cut() : fsw::dev::DevStatus::kNotOpen;
  if (st == fsw::dev::DevStatus::kOk) {
    motor_cut_ = true;
  } else {
    ++hk_.cut_errors;
    event(kEvTdCutFailed, fsw::EventType::kCritical, "motor cut failed: %s", fsw::dev::to_string(st));
  }
}

void TouchdownApp::step(std::uint64_t now_us) {
  read_inputs();
  if (arm_request_ && !det_.status().armed) {
    det_.arm();
    motor_cut_ = false;
    silent_cycles_ = 0;
    ++hk_.arm_count;
    event(kEvTdArmed, fsw::EventType::kInfo, "touchdown monitor armed");
  } else if (!arm_request_ && det_.status().armed) {
    det_.disarm();
    event(kEvTdDisarmed, fsw::EventType::kInfo, "touchdown monitor disarmed");
  }
  // Always drain, armed or not, so an arming edge starts from fresh samples.
  std::size_t n = 0;
  if (ctx_->devices.imu != nullptr) {
    n = ctx_->devices.imu->drain(batch_, kImuBatch);
    hk_.imu_dropped = ctx_->devices.imu->dropped_count();
  }
  hk_.imu_samples += static_cast<std::uint32_t>(n);
  quiet_cycles_ = (n == 0) ? (quiet_cycles_ < params().imu_silent_cycles ? quiet_cycles_ + 1 : quiet_cycles_) : 0;
  status_.imu_silent = (ctx_->devices.imu == nullptr || quiet_cycles_ >= params().imu_silent_cycles) ? 1 : 0;
  if (det_.status().armed) {
    silent_cycles_ = (n == 0) ? silent_cycles_ + 1 : 0;
    if (silent_cycles_ == params().imu_silent_cycles) {
      ++hk_.no_imu_cycles;
      event(kEvTdNoImu, fsw::EventType::kError, "armed but IMU silent for %u cycles", silent_cycles_);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (det_.feed(batch_[i])) {
        ++hk_.detections;
        cut_motors();
        event(kEvTdDetected, fsw::EventType::kInfo, "touchdown at %.3f s (rise %.1f m/s^2): motors cut",
              batch_[i].time_us * 1e-6, det_.status().peak_rise_mps2);
        break;
      }
    }
  }
  check_pose_contact();
  const DetectorStatus& ds = det_.status();
  status_.armed = ds.armed ? 1 : 0;
  status_.fired = (ds.fired || pose_contact_.fired()) ? 1 : 0;
  status_.motor_cut = motor_cut_ ? 1 : 0;
  status_.candidates = ds.candidates;
  status_.fire_time_us = ds.fire_time_us;
  status_.filtered_fz_mps2 = static_cast<float>(ds.filtered_fz_mps2);
  status_.baseline_fz_mps2 = static_cast<float>(ds.baseline_fz_mps2);
  status_.peak_rise_mps2 = static_cast<float>(ds.peak_rise_mps2);
  fsw::set_timestamp_us(&status_, now_us);
  ctx_->sb->publish(&status_, sizeof status_);
}

void TouchdownApp::publish_hk(std::uint64_t now_us) {
  fill_hk_common(hk_.common, table().crc());
  fsw::set_timestamp_us(&hk_, now_us);
  ctx_->sb->publish(&hk_, sizeof hk_);
}

}  // namespace touchdown

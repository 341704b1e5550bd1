#include "touchdown_app.hpp"

#include <cstdio>
#include <cstring>

#include "msg/autonomy_msgs.hpp"
#include "msg/pose_msgs.hpp"

namespace touchdown {

namespace {
}  // namespace

std::unique_ptr<fsw::App> make_touchdown_app() { return std::unique_ptr<fsw::App>(new TouchdownApp()); }

void TouchdownApp::register_app_messages(fsw::MessageDictionary& d) const {
  fsw::add_tlm<TouchdownStatusPkt>(d, "TOUCHDOWN.STATUS", kTouchdownStatusMid, "Touchdown monitor state, 200 Hz");
  fsw::add_tlm<TouchdownHkPkt>(d, "TOUCHDOWN.HK", kTouchdownHkMid, "touchdown housekeeping");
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

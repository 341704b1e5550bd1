#include "pose_app.hpp"

#include <cstddef>

namespace pose {

std::unique_ptr<fsw::App> make_pose_app() { return std::unique_ptr<fsw::App>(new PoseApp()); }

void PoseApp::register_app_messages(fsw::MessageDictionary& d) const {
  fsw::add_tlm<VehicleStatePkt>(d, "POSE.STATE", kPoseStateMid, "Vehicle state at 100 Hz");
  fsw::add_tlm<PoseHkPkt>(d, "POSE.HK", kPoseHkMid, "pose housekeeping");
  fsw::add_tlm<PoseNavPkt>(d, "POSE.NAV", kPoseNavMid, "onboard estimator health (onboard sources only)");
}

fsw::Status PoseApp::start(fsw::AppContext& ctx) {
  fsw::init_tlm(state_pkt_, kPoseStateMid);
  fsw::init_tlm(hk_, kPoseHkMid);
  fsw::init_tlm(nav_, kPoseNavMid);
  if (!parse_source(params().source, source_)) return fsw::Status::kError;  // the table rule refuses it first
  const bool uses_mocap = source_ != PoseSourceKind::kOnboard;
  const bool uses_onboard = source_ != PoseSourceKind::kMocap;
  // A missing device is not fatal: the state stays invalid and autonomy refuses to take off.
  if (uses_mocap && ctx.devices.pose == nullptr) {
    event(kEvPoseSourceError, fsw::EventType::kError, "no pose source in this configuration");
  }
  if (uses_onboard && (ctx.devices.nav_imu == nullptr || ctx.devices.range == nullptr || ctx.devices.baro == nullptr)) {
    event(kEvPoseNavDevice, fsw::EventType::kError, "onboard source without %s%s%s",
          ctx.devices.nav_imu == nullptr ? "IMU reader " : "", ctx.devices.range == nullptr ? "range sensor " : "",
          ctx.devices.baro == nullptr ? "barometer" : "");
  }
  onboard_.restart();
  event(kEvPoseStarted, fsw::EventType::kInfo, "pose started: stale %llu us, jump gate %.1f m/s",
        static_cast<unsigned long long>(params().stale_timeout_us), params().max_speed_mps);
  if (uses_onboard) {
    event(kEvPoseStarted, fsw::EventType::kInfo, "pose source %s: drift bound %.3f m, height bound %.3f m",
          params().source, params().max_horizontal_sigma_m, params().max_vertical_sigma_m);
  }
  return fsw::Status::kOk;
}

void PoseApp::on_reset_counters() {
  monitor_.reset_counters();
  onboard_.reset_counters();
  source_errors_ = 0;
  nav_device_errors_ = 0;
  surface_changes_seen_ = 0;
}

bool PoseApp::poll_source() {
  fsw::dev::PoseSource* src = ctx_->devices.pose;
  if (src == nullptr) return false;
  fsw::dev::PoseSample s;
  const fsw::dev::DevStatus st = src->poll(s);
  if (st == fsw::dev::DevStatus::kNoData) return false;
  if (st != fsw::dev::DevStatus::kOk) {
    ++source_errors_;
    if (st != last_source_status_) {
      event(kEvPoseSourceError, fsw::EventType::kError, "pose source: %s", fsw::dev::to_string(st));
    }
    last_source_status_ = st;
    return false;
  }
  last_source_status_ = st;
  const PoseVerdict v = monitor_.update(s);
  switch (v) {
    case PoseVerdict::kRejectedJump:
      event(kEvPoseJump, fsw::EventType::kError, "pose jump rejected at frame %u", s.frame_number);
      break;
    case PoseVerdict::kRejectedInvalid:
      event(kEvPoseInvalid, fsw::EventType::kError, "invalid pose sample at frame %u", s.frame_number);
      break;
    case PoseVerdict::kReacquired:
      event(kEvPoseReacquired, fsw::EventType::kError, "pose re-acquired at %.3f %.3f %.3f", s.position_m[0],
            s.position_m[1], s.position_m[2]);
      break;
    default: break;
  }
  return v == PoseVerdict::kAccepted || v == PoseVerdict::kReacquired;
}

void PoseApp::note_device(fsw::dev::DevStatus st, fsw::dev::DevStatus& last, const char* what) {
  if (st == fsw::dev::DevStatus::kOk || st == fsw::dev::DevStatus::kNoData) {
    last = st;
    return;
  }
  ++nav_device_errors_;
  if (st != last) event(kEvPoseNavDevice, fsw::EventType::kError, "%s: %s", what, fsw::dev::to_string(st));
  last = st;
}

void PoseApp::step_onboard(std::uint64_t now_us) {
  const fsw::DeviceSet& d = ctx_->devices;
  const std::size_t n = d.nav_imu != nullptr ? d.nav_imu->drain(imu_batch_, kImuBatch) : 0;
  fsw::dev::RangeSample range;
  fsw::dev::BaroSample baro;
  bool have_range = false, have_baro = false;
  if (d.range != nullptr) {
    const fsw::dev::DevStatus st = d.range->poll(range);
    have_range = st == fsw::dev::DevStatus::kOk;
    note_device(st, last_range_status_, "range sensor");
  }
  if (d.baro != nullptr) {
    const fsw::dev::DevStatus st = d.baro->poll(baro);
    have_baro = st == fsw::dev::DevStatus::kOk;
    note_device(st, last_baro_status_, "barometer");
  }
  onboard_.feed(imu_batch_, n, have_range ? &range : nullptr, have_baro ? &baro : nullptr);
  if (onboard_.surface_changes() != surface_changes_seen_) {
    surface_changes_seen_ = onboard_.surface_changes();
    event(kEvPoseSurfaceChange, fsw::EventType::kInfo, "new surface under the range beam at %.3f m",
          onboard_.filter().surface_height_m());
  }
  const bool was_fresh = last_imu_status_ == fsw::dev::DevStatus::kOk;
  const bool fresh = onboard_.imu_fresh(now_us);
  if (was_fresh && !fresh && onboard_.filter().levelled()) {
    event(kEvPoseNavDevice, fsw::EventType::kError, "IMU silent for more than %llu us",
          static_cast<unsigned long long>(params().stale_timeout_us));
  }
  last_imu_status_ = fresh ? fsw::dev::DevStatus::kOk : fsw::dev::DevStatus::kStale;
  if (source_ == PoseSourceKind::kOnboard) {
    const bool held = !onboard_.filter().vertical_valid() || onboard_.filter().horizontal_valid();
    if (drift_bound_held_ && !held) {
      event(kEvPoseDriftBound, fsw::EventType::kError, "horizontal sigma %.3f m beyond %.3f m: state not valid",
            onboard_.filter().horizontal_sigma_m(), params().max_horizontal_sigma_m);
    }
    drift_bound_held_ = held;
  }
}

void PoseApp::feed_mocap_velocity() {
  const VehicleState& m = monitor_.state();
  if (!m.velocity_valid) return;
  // World velocity into the body frame of the mocap attitude (R^T v).
  const Eigen::Quaterniond q(m.quat_wxyz[0], m.quat_wxyz[1], m.quat_wxyz[2], m.quat_wxyz[3]);
  const Eigen::Vector3d v_b = q.conjugate() * Eigen::Vector3d(m.velocity_mps[0], m.velocity_mps[1], m.velocity_mps[2]);
  estimation::BodyVelocitySample s;
  s.time_us = m.time_us;
  const double var = params().mocap_velocity_sigma_mps * params().mocap_velocity_sigma_mps;
  for (int i = 0; i < 3; ++i) {
    s.velocity_b_mps[i] = v_b[i];
    s.covariance_m2ps2[4 * i] = var;
  }
  (void)onboard_.feed_velocity(s);
}

void PoseApp::publish_state(std::uint64_t now_us) {
  VehicleState onboard_state;
  if (source_ != PoseSourceKind::kMocap) onboard_.state(now_us, &monitor_.state(), onboard_state);
  const VehicleState& vs = source_ == PoseSourceKind::kMocap ? monitor_.state() : onboard_state;
  state_pkt_.time_us = vs.time_us;
  for (int i = 0; i < 3; ++i) {
    state_pkt_.position_m[i] = vs.position_m[i];
    state_pkt_.velocity_mps[i] = vs.velocity_mps[i];
    state_pkt_.euler_rad[i] = vs.euler_rad[i];
  }
  for (int i = 0; i < 4; ++i) state_pkt_.quat_wxyz[i] = vs.quat_wxyz[i];
  state_pkt_.frame_number = vs.frame_number;
  std::uint32_t f = 0;
  if (vs.valid) f |= kFlagValid;
  if (vs.stale) f |= kFlagStale;
  if (vs.last_jump) f |= kFlagJump;
  if (vs.velocity_valid) f |= kFlagVelocityValid;
  if (source_ != PoseSourceKind::kMocap) f |= kFlagOnboard;
  if (source_ == PoseSourceKind::kOnboard && onboard_.filter().vertical_valid() && !onboard_.filter().horizontal_valid()) {
    f |= kFlagDriftBound;
  }
  state_pkt_.flags = f;
  fsw::set_timestamp_us(&state_pkt_, ctx_->clock->now_us());
  ctx_->sb->publish(&state_pkt_, sizeof(state_pkt_));  // kNoRoute is fine: nobody listening yet
}

void PoseApp::publish_hk(std::uint64_t now_us) {
  const PoseMonitorCounters& c = monitor_.counters();
  fill_hk_common(hk_.common, table().crc());
  hk_.state_flags = state_pkt_.flags;
  hk_.samples_accepted = c.accepted;
  hk_.samples_rejected_jump = c.rejected_jump;
  hk_.samples_rejected_invalid = c.rejected_invalid;
  hk_.stale_events = c.stale_events;
  hk_.reacquisitions = c.reacquisitions;
  hk_.source_errors = source_errors_;
  fsw::set_timestamp_us(&hk_, now_us);
  ctx_->sb->publish(&hk_, sizeof(hk_));
}

void PoseApp::publish_nav(std::uint64_t now_us) {
  if (last_nav_us_ != 0 && now_us - last_nav_us_ < params().nav_period_us) return;
  last_nav_us_ = now_us;
  onboard_.fill_nav(now_us, source_, nav_);
  nav_.device_errors = nav_device_errors_;
  fsw::set_timestamp_us(&nav_, now_us);
  ctx_->sb->publish(&nav_, sizeof(nav_));  // kNoRoute is fine: nobody listening yet
}

void PoseApp::step(std::uint64_t now_us) {
  const bool was_valid = state_pkt_.flags & kFlagValid;
  // In the onboard mode the pose source is never polled: no mocap sample enters the software.
  const bool new_mocap = source_ != PoseSourceKind::kOnboard && poll_source();
  if (source_ != PoseSourceKind::kOnboard && monitor_.tick(now_us)) {
    event(kEvPoseStale, fsw::EventType::kError, "pose stale: no sample for %llu us",
          static_cast<unsigned long long>(params().stale_timeout_us));
  }
  if (source_ != PoseSourceKind::kMocap) {
    step_onboard(now_us);
    if (new_mocap && source_ == PoseSourceKind::kOnboardHeight) feed_mocap_velocity();
    publish_nav(now_us);
  }
  const bool mocap_seen = monitor_.counters().accepted > 0;
  const bool onboard_seen = onboard_.filter().levelled();
  const bool have_state = source_ == PoseSourceKind::kMocap   ? mocap_seen
                          : source_ == PoseSourceKind::kOnboard ? onboard_seen
                                                                : mocap_seen && onboard_seen;
  if (!have_state) return;
  publish_state(now_us);
  const bool valid = (state_pkt_.flags & kFlagValid) != 0;
  if (!was_valid && valid && have_published_ && ever_valid_) {
    event(kEvPoseRecovered, fsw::EventType::kInfo, "pose valid again");
  }
  ever_valid_ = ever_valid_ || valid;
  have_published_ = true;
}

}  // namespace pose

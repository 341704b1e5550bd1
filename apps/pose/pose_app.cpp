#include "pose_app.hpp"

#include <cstddef>

namespace pose {

namespace {

}  // namespace

std::unique_ptr<fsw::App> make_pose_app() { return std::unique_ptr<fsw::App>(new PoseApp()); }

void PoseApp::register_app_messages(fsw::MessageDictionary& d) const {
  fsw::add_tlm<VehicleStatePkt>(d, "POSE.STATE", kPoseStateMid, "Vehicle state at 100 Hz");
  fsw::add_tlm<PoseHkPkt>(d, "POSE.HK", kPoseHkMid, "pose housekeeping");
}

fsw::Status PoseApp::start(fsw::AppContext& ctx) {
  fsw::init_tlm(state_pkt_, kPoseStateMid);
  fsw::init_tlm(hk_, kPoseHkMid);
  if (ctx.devices.pose == nullptr) {
    // Not fatal: the state stays invalid and autonomy refuses to take off.
    event(kEvPoseSourceError, fsw::EventType::kError, "no pose source in this configuration");
  }
  event(kEvPoseStarted, fsw::EventType::kInfo, "pose started: stale %llu us, jump gate %.1f m/s",
        static_cast<unsigned long long>(params().stale_timeout_us), params().max_speed_mps);
  return fsw::Status::kOk;
}

void PoseApp::on_reset_counters() {
  monitor_.reset_counters();
  source_errors_ = 0;
}

void PoseApp::poll_source() {
  fsw::dev::PoseSource* src = ctx_->devices.pose;
  if (src == nullptr) return;
  fsw::dev::PoseSample s;
  const fsw::dev::DevStatus st = src->poll(s);
  if (st == fsw::dev::DevStatus::kNoData) return;
  if (st != fsw::dev::DevStatus::kOk) {
    ++source_errors_;
    if (st != last_source_status_) {
      event(kEvPoseSourceError, fsw::EventType::kError, "pose source: %s", fsw::dev::to_string(st));
    }
    last_source_status_ = st;
    return;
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
}

void PoseApp::publish_state() {
  const VehicleState& vs = monitor_.state();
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

void PoseApp::step(std::uint64_t now_us) {
  const bool was_valid = monitor_.state().valid;
  poll_source();
  if (monitor_.tick(now_us)) {
    event(kEvPoseStale, fsw::EventType::kError, "pose stale: no sample for %llu us",
          static_cast<unsigned long long>(params().stale_timeout_us));
  } else if (!was_valid && monitor_.state().valid && have_published_) {
    event(kEvPoseRecovered, fsw::EventType::kInfo, "pose valid again");
  }
  if (monitor_.counters().accepted > 0) {
    publish_state();
    have_published_ = true;
  }
}

}  // namespace pose

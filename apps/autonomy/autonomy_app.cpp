#include "autonomy_app.hpp"

#include <cstdio>
#include <cstring>

#include "msg/camera_msgs.hpp"
#include "msg/control_msgs.hpp"
#include "msg/pose_msgs.hpp"
#include "msg/touchdown_msgs.hpp"

namespace autonomy {

namespace {

fsw::EventType severity(std::uint8_t s) {
  switch (s) {
    case 0: return fsw::EventType::kDebug;
    case 1: return fsw::EventType::kInfo;
    case 2: return fsw::EventType::kError;
    default: return fsw::EventType::kCritical;
  }
}
}  // namespace

AutonomyApp::AutonomyApp()
    : ParamApp("autonomy", {kAutonomyTableSchema, kAutonomyCmdMid, "AUT_CMD"}), camera_table_(camera::kTableSchema) {}

std::unique_ptr<fsw::App> make_autonomy_app() { return std::unique_ptr<fsw::App>(new AutonomyApp()); }

void AutonomyApp::register_app_messages(fsw::MessageDictionary& d) const {
  fsw::add_cmd<AutonomyNoArgCmd>(d, "AUTONOMY.TAKEOFF", kAutonomyCmdMid, kFcTakeoff, "Arm motors and climb takeoff_alt_m (idle only, pose valid)");
  fsw::add_cmd<AutonomyNoArgCmd>(d, "AUTONOMY.START", kAutonomyCmdMid, kFcStart, "Start the mission from hold: detection, refinement, approach");
  fsw::add_cmd<AutonomyNoArgCmd>(d, "AUTONOMY.ABORT", kAutonomyCmdMid, kFcAbort, "Abort: climb abort_climb_m (>= safe_alt_m), then hold");
  fsw::add_cmd<AutonomyNoArgCmd>(d, "AUTONOMY.HOLD", kAutonomyCmdMid, kFcHold, "Hold the present position");
  fsw::add_cmd<AutonomyNoArgCmd>(d, "AUTONOMY.LAND_HERE", kAutonomyCmdMid, kFcLandHere, "Descend at v_des here, touchdown monitor armed");
  fsw::add_cmd<SelectTargetCmd>(d, "AUTONOMY.SELECT_TARGET", kAutonomyCmdMid, kFcSelectTarget,
                                "Landing: land on the top nearest x_m, y_m (before refinement; clear = 1: the rule picks)");
  fsw::add_tlm<AutonomyStatusPkt>(d, "AUTONOMY.STATUS", kAutonomyStatusMid, "Mode, setpoint and estimate at 20 Hz (also control's and touchdown's input)");
  fsw::add_tlm<AutonomyHkPkt>(d, "AUTONOMY.HK", kAutonomyHkMid, "autonomy housekeeping");
}

void AutonomyApp::register_tables(fsw::TableCatalog& cat) const { cat.add(&kAutonomyTableSchema); }

bool AutonomyApp::params_valid(const AutonomyParams& p, char* why, std::size_t cap) const {
  const char* reason = nullptr;
  if (MissionCore::config_valid(p.sm, &reason)) return true;
  std::snprintf(why, cap, "%s", reason != nullptr ? reason : "mission configuration inconsistent");
  return false;
}

// At init (previous == nullptr) and at a ground table the policy let through (on the ground):
// the mission core takes the new configuration -- the mission it flies and the vantage
// generator reseeded from rng_seed; its mode and counters stay.
AutonomyConfig AutonomyApp::with_camera(const AutonomyConfig& c) const {
  AutonomyConfig out = c;
  out.ingress.view_tan_half_w = camera_view_.tan_half_w;
  out.ingress.view_tan_half_h = camera_view_.tan_half_h;
  out.landing.view_tan_half_w = camera_view_.tan_half_w;
  out.landing.view_tan_half_h = camera_view_.tan_half_h;
  return out;
}

bool AutonomyApp::load_camera_view(fsw::AppContext& ctx) {
  char path[160];
  camera::Params c;
  if (!table_path(camera::kTableSchema.file, path, sizeof path) ||
      !camera::load_calibration(camera_table_, path, ctx.events, name(), c))
    return false;
  camera_view_ = camera::camera_view(c);
  return true;
}

void AutonomyApp::apply_params(const AutonomyParams& p, const AutonomyParams* previous) {
  sm_.configure(with_camera(p.sm));
  if (previous == nullptr) return;
  event(kEvAutTable, fsw::EventType::kInfo, "table taken in %s: mission %s, n_min %u", to_string(sm_.mode()),
        p.sm.common.mission == MissionKind::kIngress ? "ingress" : "landing", p.sm.common.refine.n_min);
}

// A ground table is taken only with the vehicle on the ground (idle, or motors off after a
// landing): a mission, its search pattern, thresholds and timeouts changing under a flight in
// progress would leave modes judged half by the old table and half by the new. In the air the
// base refuses it whole with an event (the operator activates it again after landing; nothing is
// left pending to surprise a later flight). The base takes it before the cycle's commands, so a
// TAKEOFF in the same cycle already flies the new table.
bool AutonomyApp::on_ground() const {
  const Mode m = sm_.mode();
  return m == Mode::kIdle || m == Mode::kMotorsOff;
}

fsw::Status AutonomyApp::start(fsw::AppContext& ctx) {
  fsw::SoftwareBus& sb = *ctx.sb;
  if (sb.create_pipe("AUT_IN", kInputMids, in_pipe_) != fsw::SbStatus::kOk ||
      sb.subscribe_latest(in_pipe_, pose::kPoseStateMid) != fsw::SbStatus::kOk ||
      sb.subscribe_latest(in_pipe_, touchdown::kTouchdownStatusMid) != fsw::SbStatus::kOk ||
      sb.subscribe_latest(in_pipe_, control::kControlOutputMid) != fsw::SbStatus::kOk ||
      sb.subscribe_latest(in_pipe_, camera::kHkMid) != fsw::SbStatus::kOk ||
      sb.create_pipe("AUT_WP", 16, wp_pipe_) != fsw::SbStatus::kOk ||
      sb.subscribe(wp_pipe_, vision_waypoint_mid(), 16) != fsw::SbStatus::kOk) {
    event(kEvAutTable, fsw::EventType::kError, "autonomy: bus setup failed");
    return fsw::Status::kError;
  }
  if (!load_camera_view(ctx)) {
    event(kEvAutTable, fsw::EventType::kError, "autonomy: camera table %s unreadable: the field of view is unknown",
          camera::kTableSchema.file);
    return fsw::Status::kError;
  }
  sm_.configure(with_camera(params().sm));  // on the ground, before any command
  fsw::init_tlm(status_, kAutonomyStatusMid);
  fsw::init_tlm(hk_, kAutonomyHkMid);
  event(kEvAutStarted, fsw::EventType::kInfo, "autonomy started: mission %s, n_min %u",
        params().sm.common.mission == MissionKind::kIngress ? "ingress" : "landing", params().sm.common.refine.n_min);
  return fsw::Status::kOk;
}

std::size_t AutonomyApp::command_length(std::uint8_t fc) const {
  if (fc == kFcSelectTarget) return sizeof(SelectTargetCmd);
  return (fc >= kFcTakeoff && fc <= kFcLandHere) ? sizeof(AutonomyNoArgCmd) : 0;
}

bool AutonomyApp::handle_command(std::uint8_t fc, const void* pkt, std::size_t len) {
  if (fc == kFcSelectTarget) {
    if (len != sizeof(SelectTargetCmd)) return false;  // the base checked it; never read past it
    SelectTargetCmd c;
    std::memcpy(&c, pkt, sizeof c);
    const double xy_m[2] = {c.x_m, c.y_m};
    const bool ok = sm_.select_target(xy_m, c.clear != 0);
    if (!ok) ++refused_;
    drain_events();
    return ok;
  }
  Command c;
  switch (fc) {
    case kFcTakeoff: c = Command::kTakeoff; break;
    case kFcStart: c = Command::kStart; break;
    case kFcAbort: c = Command::kAbort; break;
    case kFcHold: c = Command::kHold; break;
    case kFcLandHere: c = Command::kLandHere; break;
    default: return false;
  }
  // The command acts on this cycle's pose: the base handles commands before step(), and
  // read_inputs() drains a latest-value pipe, so step()'s own call this cycle finds it empty.
  read_inputs();
  in_.now_us = ctx_->clock->now_us();
  const bool ok = sm_.command(c, in_);
  if (!ok) ++refused_;
  drain_events();
  return ok;
}

void AutonomyApp::on_reset_counters() {
  transitions_ = 0;
  wp_received_ = 0;
  refused_ = 0;
  sm_.reset_counters();
}

void AutonomyApp::read_inputs() {
  std::size_t len = 0;
  for (std::uint32_t k = 0; k < kInputMids && ctx_->sb->receive(in_pipe_, rx_, sizeof rx_, len) == fsw::SbStatus::kOk;
       ++k) {
    const fsw::MsgId mid = fsw::get_msg_id(rx_);
    if (mid == pose::kPoseStateMid && len == sizeof(pose::VehicleStatePkt)) {
      pose::VehicleStatePkt p;
      std::memcpy(&p, rx_, sizeof p);
      in_.pose_valid = (p.flags & pose::kFlagValid) != 0;
      for (int i = 0; i < 3; ++i) in_.position_m[i] = p.position_m[i];
      in_.yaw_rad = p.euler_rad[2];
    } else if (mid == touchdown::kTouchdownStatusMid && len == sizeof(touchdown::TouchdownStatusPkt)) {
      touchdown::TouchdownStatusPkt t;
      std::memcpy(&t, rx_, sizeof t);
      in_.touchdown_detected = t.fired != 0;
      in_.ready.imu_live = t.imu_silent == 0;
    } else if (mid == control::kControlOutputMid && len == sizeof(control::ControlOutputPkt)) {
      control::ControlOutputPkt c;
      std::memcpy(&c, rx_, sizeof c);
      in_.motors_cut_by_control = c.mode == static_cast<std::uint8_t>(control::OutputMode::kCut);
      in_.ready.motor_link = ctx_->devices.motor != nullptr && c.sink_status == static_cast<std::uint8_t>(fsw::dev::DevStatus::kOk);
    } else if (mid == camera::kHkMid && len == sizeof(camera::HkPkt)) {
      camera::HkPkt h;
      std::memcpy(&h, rx_, sizeof h);
      in_.ready.camera = h.camera_present != 0;
    }
  }
}

void AutonomyApp::drain_events() {
  AutonomyEvent e;
  for (std::uint32_t k = 0; k < MissionCore::kEventQueue && sm_.pop_event(e); ++k) {
    if (e.id == kEvTransition) ++transitions_;
    event(e.id, severity(e.severity), "%s", e.text);
  }
}

void AutonomyApp::update_vision_activity() {
  const int want = vision_needed(sm_.mode()) ? 1 : 0;
  if (want == vision_active_sent_) return;
  alignas(8) std::uint8_t buf[64];
  const std::size_t n = build_vision_active_cmd(want == 1, buf, sizeof buf);
  if (n == 0 || ctx_->sb->publish(buf, n) != fsw::SbStatus::kOk) return;  // next cycle tries again
  vision_active_sent_ = want;
  event(kEvAutVision, fsw::EventType::kInfo, "vision %s in %s", want ? "processing" : "idled",
        to_string(sm_.mode()));
}

void AutonomyApp::publish_status(std::uint64_t now_us) {
  const AutonomyOutput& o = sm_.output();
  status_.mode = static_cast<std::uint8_t>(o.mode);
  status_.mission = static_cast<std::uint8_t>(params().sm.common.mission);
  status_.outcome = static_cast<std::uint8_t>(sm_.outcome());
  double fin[3] = {0, 0, 0};
  const bool have_final = sm_.final_estimate(fin);
  status_.flags = (o.motors_enabled ? kStMotorsEnabled : 0) | (o.control_active ? kStControlActive : 0) |
                  (o.blind_descent ? kStBlindDescent : 0) | (o.touchdown_armed ? kStTouchdownArmed : 0) |
                  (have_final ? kStFinalEstimate : 0) | (in_.pose_valid ? kStPoseValid : 0) |
                  (o.precise_xy ? kStPreciseXy : 0);
  status_.waypoints = sm_.stats().n();
  status_.waypoints_rejected = sm_.stats().rejected();
  for (int i = 0; i < 3; ++i) {
    status_.setpoint_m[i] = o.setpoint_m[i];
    status_.estimate_m[i] = sm_.stats().mean()[i];
    status_.final_m[i] = fin[i];
  }
  status_.yaw_sp_rad = o.yaw_rad;
  status_.max_speed_z_mps = o.max_speed_z_mps;
  status_.cov_xy_m2[0] = sm_.stats().cov(0, 0);
  status_.cov_xy_m2[1] = sm_.stats().cov(0, 1);
  status_.cov_xy_m2[2] = sm_.stats().cov(1, 1);
  status_.width_m = sm_.opening_width_m();  // ingress: the median the fit check uses
  status_.height_m = sm_.opening_height_m();
  status_.time_in_mode_s = now_us > sm_.mode_entry_us() ? (now_us - sm_.mode_entry_us()) * 1e-6 : 0.0;
  fsw::set_timestamp_us(&status_, now_us);
  ctx_->sb->publish(&status_, sizeof status_);
}

void AutonomyApp::publish_hk(std::uint64_t now_us) {
  fill_hk_common(hk_.common, table().crc());
  hk_.transitions = transitions_;
  hk_.waypoints_received = wp_received_;
  hk_.waypoints_ignored = sm_.waypoints_ignored();
  hk_.commands_refused = refused_;
  hk_.events_dropped = sm_.events_dropped();
  hk_.mode = static_cast<std::uint8_t>(sm_.mode());
  hk_.outcome = static_cast<std::uint8_t>(sm_.outcome());
  hk_.vision_active = vision_active_sent_ == 1 ? 1 : 0;
  hk_.waypoints_too_old = sm_.waypoints_too_old();
  hk_.waypoints_no_size = sm_.waypoints_no_size();
  hk_.waypoints_out_of_range = sm_.waypoints_out_of_range();
  hk_.waypoints_unsteady = sm_.waypoints_unsteady();
  hk_.waypoints_fast = sm_.waypoints_fast();
  hk_.waypoints_aside = sm_.waypoints_aside();
  hk_.waypoints_vantage_full = sm_.waypoints_vantage_full();
  hk_.waypoints_fragment = sm_.waypoints_fragment();
  fsw::set_timestamp_us(&hk_, now_us);
  ctx_->sb->publish(&hk_, sizeof hk_);
}

void AutonomyApp::step(std::uint64_t now_us) {
  in_.now_us = now_us;
  read_inputs();
  std::size_t len = 0;
  for (int k = 0; k < 16 && ctx_->sb->receive(wp_pipe_, rx_, sizeof rx_, len) == fsw::SbStatus::kOk; ++k) {
    VisionWaypoint w;
    ++wp_received_;
    if (!decode_vision_waypoint(rx_, len, w)) continue;
    sm_.on_vision_frame(w.time_us);
    if (w.valid) sm_.on_waypoint(w, now_us);
    else if (w.sighting) sm_.on_sighting(w, now_us);
  }
  sm_.tick(in_);
  drain_events();
  update_vision_activity();
  publish_status(now_us);
}

}  // namespace autonomy

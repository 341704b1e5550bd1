#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace sim {
namespace {

using fsw::dev::DevStatus;

constexpr double kStep_s = 1e-3;
constexpr std::uint64_t kAirborneForTouchdown_us = 500000;
constexpr double kMaxYawRate_radps = 4.0;
constexpr double kRestSpeed_mps = 0.05;
constexpr double kRestRate_radps = 0.2;
constexpr double kHoverRotorHz = 100.0;  // rotor rotation rate at hover thrust (vibration line)
// Random stream ids of the range sensor and the barometer (distinct from every other stream).
constexpr std::uint64_t kRangeStream = 0x52414E47u;
constexpr std::uint64_t kBaroStream = 0x4241524Fu;

std::uint64_t period_tick(std::uint64_t k, double rate_hz) {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(k) * 1e6 / rate_hz));
}

bool finite(float v) { return std::isfinite(v); }

// A polled sensor's newest sample, once: kNotOpen if the device is absent, kNoData if nothing new.
template <class Sample>
DevStatus take_newest(bool open, bool& is_new, const Sample& newest, Sample& out) {
  if (!open) return DevStatus::kNotOpen;
  if (!is_new) return DevStatus::kNoData;
  out = newest;
  is_new = false;
  return DevStatus::kOk;
}

Eigen::Quaterniond small_rotation(const Eigen::Vector3d& rv) {
  const double a = rv.norm();
  if (a < 1e-15) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, rv / a));
}

}  // namespace

World::World() = default;
World::~World() = default;

bool World::init(const Scenario& sc, std::string* err, bool render_camera) {
  ready_ = false;
  const ScenarioError v = validate_scenario(sc);
  if (!v.ok) {
    if (err) *err = v.text();
    return false;
  }
  sc_ = sc;
  render_ = render_camera;
  // SIM_RENDER_THREADS=1 keeps the renderer on the stepping thread (e.g. a campaign that
  // already runs one job per core). Frames are the same either way.
  if (const char* t = std::getenv("SIM_RENDER_THREADS")) renderer_.set_threads(std::atoi(t));
  if (render_ && sc.camera.present && !renderer_.init(sc, err)) return false;
  vehicle_.configure(sc.vehicle);
  contact_.configure(sc);
  // Start at the gear's static compression so the run begins at rest, not with a bounce.
  const double static_depth = sc.vehicle.mass_kg * kGravity_mps2 / (4.0 * sc.contact.stiffness_n_per_m);
  const double z0 = sc.vehicle.start_height_m + sc.vehicle.gear_height_m - (sc.vehicle.start_height_m == 0.0 ? static_depth : 0.0);
  vehicle_.reset(Eigen::Vector3d(sc.vehicle.start_xy_m[0], sc.vehicle.start_xy_m[1], z0),
                 sc.vehicle.start_yaw_deg * M_PI / 180.0);
  now_us_ = 0;
  step_count_ = 0;
  armed_ = sc.vehicle.start_armed;
  setpoint_ = InnerSetpoint{};
  setpoint_.yaw_rad = sc.vehicle.start_yaw_deg * M_PI / 180.0;
  rejected_cmds_ = clamped_cmds_ = 0;
  if (armed_ && sc.vehicle.start_height_m > 0.0) {
    // Starting armed in the air means starting in hover, rotors already at speed.
    vehicle_.set_motor_thrusts(vehicle_.hover_thrust_n() / 4.0);
    setpoint_.thrust_n = vehicle_.hover_thrust_n();
  }

  wind_rng_.reseed(stream_seed(sc.seed, 1));
  pose_rng_.reseed(stream_seed(sc.seed, 2));
  imu_rng_.reseed(stream_seed(sc.seed, 3));
  cam_rng_.reseed(stream_seed(sc.seed, 4));
  gust_w_.setZero();
  wind_w_ = Eigen::Vector3d(sc.wind.mean_mps[0], sc.wind.mean_mps[1], sc.wind.mean_mps[2]);

  pose_head_ = pose_count_ = 0;
  pose_k_ = 0;
  next_pose_us_ = 0;
  pose_frame_ = 0;
  latest_pose_new_ = false;

  imu_.clear();
  nav_imu_.clear();
  imu_every_steps_ = static_cast<std::uint64_t>(std::llround(1000.0 / sc.imu.rate_hz));
  for (int i = 0; i < 3; ++i) accel_bias_[i] = imu_rng_.normal() * sc.imu.accel_bias_mps2;
  gyro_bias_.setZero();
  for (int i = 0; i < 4; ++i) {
    rotor_phase_[i] = imu_rng_.uniform(0.0, 2.0 * M_PI);
    // Vibration is mostly in the rotor plane with some vertical part, direction per arm.
    Eigen::Vector3d d(imu_rng_.normal(), imu_rng_.normal(), 0.5 * imu_rng_.normal());
    vib_dir_[i] = d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
  }
  a_step_w_.setZero();

  range_rng_.reseed(stream_seed(sc.seed, kRangeStream));
  baro_rng_.reseed(stream_seed(sc.seed, kBaroStream));
  range_k_ = baro_k_ = 0;
  next_range_us_ = next_baro_us_ = last_baro_us_ = 0;
  latest_range_new_ = latest_baro_new_ = false;
  range_dropped_ = baro_dropped_ = 0;
  baro_drift_m_ = 0.0;

  cam_k_ = 0;
  next_frame_us_ = 0;
  cam_seq_ = 0;
  frames_dropped_ = 0;
  frame_pending_ = false;
  exposure_override_us_ = 0.0;

  faults_.configure(sc.faults);
  armed_cuts_ = 0;
  max_cut_clearance_m_ = std::numeric_limits<double>::quiet_NaN();
  airborne_since_us_ = kNever;
  was_airborne_long_ = false;
  first_touchdown_us_ = kNever;
  first_box_contact_us_ = kNever;
  passage_ = PassageTruth{};
  target_wall_ = sc.mission.kind == MissionKind::kIngress ? find_wall(sc, sc.mission.target_wall) : -1;
  last_target_side_ = target_wall_ >= 0 ? contact_.wall_side(target_wall_, vehicle_.state().p_w) : 0.0;
  ready_ = true;
  return true;
}

void World::advance_to(std::uint64_t t_us) {
  if (!ready_) return;
  while (now_us_ + kStep_us <= t_us) step();
}

void World::update_wind(double dt) {
  const double sigma = sc_.wind.gust_sigma_mps;
  if (sigma > 0.0) {
    // Gauss-Markov gusts, exact discretisation; vertical gusts at a third of the horizontal.
    const double a = std::exp(-dt / sc_.wind.gust_tau_s);
    const double b = sigma * std::sqrt(1.0 - a * a);
    gust_w_.x() = a * gust_w_.x() + b * wind_rng_.normal();
    gust_w_.y() = a * gust_w_.y() + b * wind_rng_.normal();
    gust_w_.z() = a * gust_w_.z() + b / 3.0 * wind_rng_.normal();
  }
  wind_w_ = Eigen::Vector3d(sc_.wind.mean_mps[0], sc_.wind.mean_mps[1], sc_.wind.mean_mps[2]) + gust_w_;
}

void World::step() {
  update_wind(kStep_s);
  vehicle_.control(setpoint_, armed_, kStep_s);
  const int n = sc_.contact.substeps;
  const double dt = kStep_s / n;
  Eigen::Vector3d a_sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const VehicleState& s = vehicle_.state();
    Eigen::Vector3d f, tau;
    contact_.compute(s.p_w, s.q_wb.toRotationMatrix(), s.v_w, s.w_b, f, tau);
    vehicle_.integrate(f, tau, wind_w_, dt);
    a_sum += vehicle_.state().a_w;
  }
  a_step_w_ = a_sum / n;
  now_us_ += kStep_us;
  ++step_count_;
  faults_.update(now_us_);
  const double hover_motor = vehicle_.hover_thrust_n() / 4.0;
  for (int i = 0; i < 4; ++i) {
    const double ratio = std::max(0.0, vehicle_.state().motor_thrust_n[i] / hover_motor);
    rotor_phase_[i] = std::fmod(rotor_phase_[i] + 2.0 * M_PI * kHoverRotorHz * std::sqrt(ratio) * kStep_s, 2.0 * M_PI);
  }
  if (step_count_ % imu_every_steps_ == 0) sample_imu();
  sample_pose();
  sample_camera();
  sample_range();
  sample_baro();
  update_truth();
}

// ---- actuators ------------------------------------------------------------------------

InnerSetpoint World::setpoint_from(const fsw::dev::AttitudeCommand& c, bool& clamped) const {
  const double tilt = sc_.vehicle.max_tilt_deg * M_PI / 180.0;
  InnerSetpoint sp;
  sp.roll_rad = std::clamp(static_cast<double>(c.roll_rad), -tilt, tilt);
  sp.pitch_rad = std::clamp(static_cast<double>(c.pitch_rad), -tilt, tilt);
  sp.yaw_rad = std::remainder(static_cast<double>(c.yaw_rad), 2.0 * M_PI);
  sp.yaw_rate_radps = std::clamp(static_cast<double>(c.yaw_rate_radps), -kMaxYawRate_radps, kMaxYawRate_radps);
  sp.yaw_rate_mode = c.yaw_rate_mode;
  sp.thrust_n = std::clamp(static_cast<double>(c.collective_thrust_n), 0.0, vehicle_.max_total_thrust_n());
  clamped = sp.roll_rad != c.roll_rad || sp.pitch_rad != c.pitch_rad || sp.thrust_n != c.collective_thrust_n ||
            sp.yaw_rate_radps != c.yaw_rate_radps;
  return sp;
}

DevStatus World::command_attitude(const fsw::dev::AttitudeCommand& c) {
  if (!ready_) return DevStatus::kNotOpen;
  if (faults_.active(FaultKind::kAttitudeLinkLoss)) {
    ++rejected_cmds_;  // the inner loop never hears it and keeps its last setpoint
    return DevStatus::kError;
  }
  if (!finite(c.roll_rad) || !finite(c.pitch_rad) || !finite(c.yaw_rad) || !finite(c.yaw_rate_radps) ||
      !finite(c.collective_thrust_n)) {
    ++rejected_cmds_;  // the inner loop keeps its last good setpoint
    return DevStatus::kError;
  }
  bool clamped = false;
  setpoint_ = setpoint_from(c, clamped);
  if (clamped) ++clamped_cmds_;
  return DevStatus::kOk;
}

DevStatus World::arm() {
  if (!ready_) return DevStatus::kNotOpen;
  if (armed_) return DevStatus::kOk;
  // Safe state: the vehicle is (nearly) still. Re-arming a falling vehicle is refused.
  if (vehicle_.state().v_w.norm() > 0.5) return DevStatus::kError;
  setpoint_ = InnerSetpoint{};
  setpoint_.yaw_rad = yaw_of(vehicle_.state().q_wb);
  armed_ = true;
  return DevStatus::kOk;
}

DevStatus World::cut() {
  if (armed_ && ready_) {
    ++armed_cuts_;
    const double c = feet_clearance_m();
    if (std::isnan(max_cut_clearance_m_) || c > max_cut_clearance_m_) max_cut_clearance_m_ = c;
  }
  armed_ = false;
  return ready_ ? DevStatus::kOk : DevStatus::kNotOpen;
}

// ---- sensors --------------------------------------------------------------------------

void World::sample_pose() {
  // Deliver what has come through the latency first, then capture a new sample if due.
  while (pose_count_ > 0 && pose_q_[pose_head_].deliver_us <= now_us_) {
    const PendingPose& p = pose_q_[pose_head_];
    if (!p.dropped) {
      latest_pose_ = p.s;
      latest_pose_new_ = true;
    }
    pose_head_ = (pose_head_ + 1) % kPoseQueue;
    --pose_count_;
  }
  if (now_us_ < next_pose_us_) return;
  const VehicleState& s = vehicle_.state();
  PendingPose p{};
  p.s.time_us = now_us_;
  p.s.frame_number = ++pose_frame_;
  const double sp = sc_.pose.position_noise_m, sa = sc_.pose.attitude_noise_rad;
  Eigen::Vector3d pos = s.p_w, rv;
  for (int i = 0; i < 3; ++i) pos[i] += sp * pose_rng_.normal();
  for (int i = 0; i < 3; ++i) rv[i] = sa * pose_rng_.normal();
  const Eigen::Quaterniond q = (s.q_wb * small_rotation(rv)).normalized();
  for (int i = 0; i < 3; ++i) p.s.position_m[i] = pos[i];
  p.s.quat_wxyz[0] = q.w();
  p.s.quat_wxyz[1] = q.x();
  p.s.quat_wxyz[2] = q.y();
  p.s.quat_wxyz[3] = q.z();
  p.dropped = pose_rng_.bernoulli(sc_.pose.dropout_probability);
  p.deliver_us = now_us_ + static_cast<std::uint64_t>(std::llround(sc_.pose.latency_ms * 1000.0));
  if (pose_count_ == kPoseQueue) {  // cannot happen within validated rate x latency; keep newest
    pose_head_ = (pose_head_ + 1) % kPoseQueue;
    --pose_count_;
  }
  pose_q_[(pose_head_ + pose_count_) % kPoseQueue] = p;
  ++pose_count_;
  ++pose_k_;
  next_pose_us_ = period_tick(pose_k_, sc_.pose.rate_hz);
  // Zero latency: deliverable at once.
  if (p.deliver_us <= now_us_) sample_pose();
}

DevStatus World::poll_pose(fsw::dev::PoseSample& out) {
  if (!ready_) return DevStatus::kNotOpen;
  if (faults_.pose_link_cut()) {
    latest_pose_new_ = false;  // the sample never reaches the flight software
    return DevStatus::kNoData;
  }
  if (!latest_pose_new_) return DevStatus::kNoData;
  out = latest_pose_;
  latest_pose_new_ = false;
  if (const FaultSpec* jump = faults_.active_spec(FaultKind::kPoseJump)) out.position_m[0] += jump->jump_m;
  return DevStatus::kOk;
}

void World::sample_imu() {
  const VehicleState& s = vehicle_.state();
  const Eigen::Matrix3d R = s.q_wb.toRotationMatrix();
  // Specific force: what the proof mass feels (at rest on the ground: +g on body z). The step's
  // mean acceleration includes contact forces, so touchdown impulses show up as they happen.
  Eigen::Vector3d f = R.transpose() * (a_step_w_ + Eigen::Vector3d(0, 0, kGravity_mps2)) + accel_bias_;
  const double hover_motor = vehicle_.hover_thrust_n() / 4.0;
  for (int i = 0; i < 4; ++i) {
    const double amp = sc_.imu.vibration_mps2 * s.motor_thrust_n[i] / hover_motor / 4.0;
    f += amp * std::sin(rotor_phase_[i]) * vib_dir_[i];
  }
  fsw::dev::ImuSample smp;
  smp.time_us = now_us_;
  for (int i = 0; i < 3; ++i) smp.specific_force_mps2[i] = static_cast<float>(f[i] + sc_.imu.accel_noise_mps2 * imu_rng_.normal());
  smp.has_gyro = sc_.imu.gyro;
  if (sc_.imu.gyro) {
    for (int i = 0; i < 3; ++i) {
      smp.angular_rate_radps[i] = static_cast<float>(s.w_b[i] + gyro_bias_[i] + sc_.imu.gyro_noise_radps * imu_rng_.normal());
    }
  }
  imu_.push(smp);
  nav_imu_.push(smp);
}

void World::ImuRing::push(const fsw::dev::ImuSample& s) {
  if (count == kImuQueue) {  // nobody drained for two seconds: lose the oldest, count it
    head = (head + 1) % kImuQueue;
    --count;
    ++dropped;
  }
  q[(head + count) % kImuQueue] = s;
  ++count;
}

std::size_t World::ImuRing::drain(fsw::dev::ImuSample* out, std::size_t capacity) {
  std::size_t n = 0;
  while (count > 0) {
    if (out != nullptr && n < capacity) {
      out[n++] = q[head];
    } else {
      ++dropped;
    }
    head = (head + 1) % kImuQueue;
    --count;
  }
  return n;
}

std::size_t World::drain_imu(fsw::dev::ImuSample* out, std::size_t capacity) { return drain_ring(imu_, out, capacity); }

std::size_t World::drain_nav_imu(fsw::dev::ImuSample* out, std::size_t capacity) {
  return drain_ring(nav_imu_, out, capacity);
}

std::size_t World::drain_ring(ImuRing& ring, fsw::dev::ImuSample* out, std::size_t capacity) {
  if (!ready_) return 0;
  if (faults_.imu_link_cut()) {
    ring.head = ring.count = 0;  // the link is gone: nothing reaches the flight software
    return 0;
  }
  const std::size_t n = ring.drain(out, capacity);
  if (const FaultSpec* sat = faults_.active_spec(FaultKind::kAccelSaturation)) {
    const float lim = static_cast<float>(sat->saturation_mps2);
    for (std::size_t k = 0; k < n; ++k) {
      for (float& f : out[k].specific_force_mps2) f = std::clamp(f, -lim, lim);
    }
  }
  return n;
}

void World::sample_range() {
  const RangeSpec& r = sc_.range;
  if (!r.present || now_us_ < next_range_us_) return;
  ++range_k_;
  next_range_us_ = period_tick(range_k_, r.rate_hz);
  // Both draws every sample, so the stream does not depend on what the beam hits.
  const double unit_noise = range_rng_.normal();
  const bool lost = range_rng_.bernoulli(r.dropout_probability);
  if (lost) {
    ++range_dropped_;
    return;
  }
  double d = 0.0;
  const bool hit = range_truth_m(d);
  fsw::dev::RangeSample smp;
  smp.time_us = now_us_;
  smp.in_range = hit && d >= r.min_range_m && d <= r.max_range_m;
  smp.range_m = smp.in_range ? static_cast<float>(d + (r.noise_m + r.noise_per_m * d) * unit_noise) : 0.0f;
  latest_range_ = smp;
  latest_range_new_ = true;
}

DevStatus World::poll_range(fsw::dev::RangeSample& out) {
  return take_newest(ready_ && sc_.range.present, latest_range_new_, latest_range_, out);
}

void World::sample_baro() {
  const BaroSpec& b = sc_.baro;
  if (!b.present || now_us_ < next_baro_us_) return;
  ++baro_k_;
  next_baro_us_ = period_tick(baro_k_, b.rate_hz);
  const double dt_s = static_cast<double>(now_us_ - last_baro_us_) * 1e-6;
  last_baro_us_ = now_us_;
  baro_drift_m_ += b.drift_m_per_sqrt_s * std::sqrt(dt_s) * baro_rng_.normal();
  const double unit_noise = baro_rng_.normal();
  if (baro_rng_.bernoulli(b.dropout_probability)) {
    ++baro_dropped_;
    return;
  }
  latest_baro_.time_us = now_us_;
  latest_baro_.altitude_m = static_cast<float>(vehicle_.state().p_w.z() + b.offset_m + baro_drift_m_ + b.noise_m * unit_noise);
  latest_baro_new_ = true;
}

DevStatus World::poll_baro(fsw::dev::BaroSample& out) {
  return take_newest(ready_ && sc_.baro.present, latest_baro_new_, latest_baro_, out);
}

bool World::ray_cast_m(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double& distance_m) const {
  bool any = false;
  double best = std::numeric_limits<double>::infinity();
  if (dir.z() < -1e-12 && o.z() >= 0.0) {  // the floor plane z = 0, inside its square
    const double t = -o.z() / dir.z();
    const Eigen::Vector3d p = o + t * dir;
    const double half = sc_.scene.floor_half_size_m;
    if (std::fabs(p.x()) <= half && std::fabs(p.y()) <= half) {
      best = t;
      any = true;
    }
  }
  for (const BoxSpec& b : sc_.scene.boxes) {
    // Slab test in the box's own frame (yawed about world z).
    const double yaw = b.yaw_deg * M_PI / 180.0, c = std::cos(yaw), s = std::sin(yaw);
    const double rx = o.x() - b.center_xy_m[0], ry = o.y() - b.center_xy_m[1];
    const double lo[3] = {c * rx + s * ry, -s * rx + c * ry, o.z() - b.base_z_m - 0.5 * b.size_m[2]};
    const double ld[3] = {c * dir.x() + s * dir.y(), -s * dir.x() + c * dir.y(), dir.z()};
    double t_enter = -std::numeric_limits<double>::infinity(), t_exit = std::numeric_limits<double>::infinity();
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      const double h = 0.5 * b.size_m[static_cast<std::size_t>(k)];
      if (std::fabs(ld[k]) < 1e-12) {
        miss = std::fabs(lo[k]) > h;
        continue;
      }
      const double t1 = (-h - lo[k]) / ld[k], t2 = (h - lo[k]) / ld[k];
      t_enter = std::max(t_enter, std::min(t1, t2));
      t_exit = std::min(t_exit, std::max(t1, t2));
    }
    if (miss || t_exit < t_enter || t_exit < 0.0) continue;
    const double t = std::max(t_enter, 0.0);  // inside the box: the surface is at the sensor
    if (t < best) {
      best = t;
      any = true;
    }
  }
  if (any) distance_m = best;
  return any;
}

bool World::range_truth_m(double& distance_m) const {
  const VehicleState& st = vehicle_.state();
  const Eigen::Matrix3d R = st.q_wb.toRotationMatrix();
  const Eigen::Vector3d offset(sc_.range.offset_b_m[0], sc_.range.offset_b_m[1], sc_.range.offset_b_m[2]);
  return ray_cast_m(st.p_w + R * offset, -R.col(2), distance_m);
}

double World::exposure_us_at(std::uint64_t t_us) const {
  if (exposure_override_us_ > 0.0) return exposure_override_us_;
  double e = sc_.camera.exposure_us;
  for (const auto& c : sc_.camera.exposure_changes) {
    if (c.t_s * 1e6 <= static_cast<double>(t_us)) e = c.exposure_us;
  }
  return e;
}

void World::sample_camera() {
  if (now_us_ < next_frame_us_) return;
  ++cam_k_;
  next_frame_us_ = period_tick(cam_k_, sc_.camera.rate_hz);
  const std::uint32_t seq = ++cam_seq_;
  if (cam_rng_.bernoulli(sc_.camera.drop_probability)) {
    ++frames_dropped_;
    return;
  }
  if (frame_pending_ && faults_.active(FaultKind::kFramesLate)) {
    ++frames_dropped_;  // the late frame still in the driver is delivered first; this one is lost
    return;
  }
  // The frame is rendered lazily at grab() from the pose stored here (mid-exposure), so the
  // trajectory does not depend on whether anyone grabs frames. A newer frame replaces one
  // that was never grabbed, as a camera driver keeps only the newest.
  frame_pending_ = true;
  pending_mid_us_ = now_us_;
  pending_seq_ = seq;
  pending_exposure_us_ = exposure_us_at(now_us_);
  pending_R_wb_ = vehicle_.state().q_wb.toRotationMatrix();
  pending_p_wb_ = vehicle_.state().p_w;
}

DevStatus World::grab_frame(std::uint8_t* pixels, std::size_t capacity, fsw::dev::CameraFrameMeta& meta) {
  if (!ready_ || !camera_present() || faults_.camera_link_cut()) return DevStatus::kNotOpen;
  if (pixels == nullptr || capacity < renderer_.frame_bytes()) return DevStatus::kError;
  if (!frame_pending_ || faults_.active(FaultKind::kCameraStall)) return DevStatus::kNoData;
  if (const FaultSpec* late = faults_.active_spec(FaultKind::kFramesLate)) {
    if (static_cast<double>(now_us_) < static_cast<double>(pending_mid_us_) + late->late_ms * 1000.0) return DevStatus::kNoData;
  }
  frame_pending_ = false;
  if (!renderer_.render_body(pending_R_wb_, pending_p_wb_, pending_exposure_us_, pending_seq_, pixels, capacity)) {
    return DevStatus::kError;
  }
  meta.exposure_mid_us = pending_mid_us_;
  meta.exposure_us = static_cast<std::uint32_t>(std::llround(pending_exposure_us_));
  meta.sequence = pending_seq_;
  meta.width = camera_width();
  meta.height = camera_height();
  return DevStatus::kOk;
}

// ---- truth ----------------------------------------------------------------------------

double World::feet_clearance_m() const {
  const Eigen::Vector3d& p = vehicle_.state().p_w;
  double surface_m = 0.0;  // the floor
  for (const BoxSpec& b : sc_.scene.boxes) {
    const double yaw = b.yaw_deg * M_PI / 180.0;
    const double dx = p.x() - b.center_xy_m[0], dy = p.y() - b.center_xy_m[1];
    const double bx = std::cos(yaw) * dx + std::sin(yaw) * dy;
    const double by = -std::sin(yaw) * dx + std::cos(yaw) * dy;
    const double top_m = b.base_z_m + b.size_m[2];
    if (std::fabs(bx) <= 0.5 * b.size_m[0] && std::fabs(by) <= 0.5 * b.size_m[1] && top_m > surface_m) surface_m = top_m;
  }
  return p.z() - sc_.vehicle.gear_height_m - surface_m;
}

int World::feet_in_contact() const {
  int n = 0;
  for (int i = 0; i < ContactModel::kFeet; ++i) n += contact_.foot(i).in_contact ? 1 : 0;
  return n;
}

void World::update_truth() {
  const int feet = feet_in_contact();
  if (feet == 0) {
    if (airborne_since_us_ == kNever) airborne_since_us_ = now_us_;
    if (now_us_ - airborne_since_us_ >= kAirborneForTouchdown_us) was_airborne_long_ = true;
  } else {
    airborne_since_us_ = kNever;
    if (was_airborne_long_ && first_touchdown_us_ == kNever) first_touchdown_us_ = now_us_;
  }
  for (int i = 0; i < ContactModel::kFeet; ++i) {
    const FootContact& f = contact_.foot(i);
    if (f.in_contact && f.box_index >= 0 && first_box_contact_us_ == kNever) first_box_contact_us_ = now_us_;
  }
  const BodyContact& b = contact_.body();
  if (b.in_contact && !passage_.in_collision) {
    if (b.with_wall) {
      ++passage_.wall_collisions;
    } else {
      ++passage_.box_side_collisions;
    }
    if (passage_.first_collision_us == kNever) passage_.first_collision_us = now_us_;
  }
  passage_.in_collision = b.in_contact;
  if (target_wall_ < 0) return;
  const Eigen::Vector3d& p = vehicle_.state().p_w;
  const double side = contact_.wall_side(target_wall_, p);
  int k = -1;
  const double margin = contact_.opening_margin(target_wall_, p, k);
  const double r = sc_.vehicle.body_radius_m;
  if (std::fabs(side) < r && k >= 0) {
    // The body sphere straddles the wall plane: its clearance is the distance from its centre
    // to the nearest solid part of the (zero-thickness) wall, less its radius. Inside the
    // opening's outline that part is the nearest opening edge, hypot(side, margin) away (an
    // angled pass is near an edge only while the centre is near the plane); outside it, the
    // wall itself is |side| away.
    const double to_solid_m = margin > 0.0 ? std::hypot(side, margin) : std::fabs(side);
    const double clearance = to_solid_m - r;
    if (std::isnan(passage_.min_opening_clearance_m) || clearance < passage_.min_opening_clearance_m) {
      passage_.min_opening_clearance_m = clearance;
    }
  }
  if (last_target_side_ * side < 0.0 || (last_target_side_ != 0.0 && side == 0.0)) {
    if (!passage_.crossed_target_wall) {
      passage_.crossed_target_wall = true;
      passage_.crossing_us = now_us_;
      passage_.crossed_through_opening = margin > 0.0;
    }
  }
  last_target_side_ = side;
}

bool World::resting_on_box(int* box_index) const {
  const VehicleState& s = vehicle_.state();
  if (s.v_w.norm() > kRestSpeed_mps || s.w_b.norm() > kRestRate_radps) return false;
  int count[kMaxBoxes] = {};
  for (int i = 0; i < ContactModel::kFeet; ++i) {
    const FootContact& f = contact_.foot(i);
    if (f.in_contact && f.surface == SurfaceKind::kBoxTop && f.box_index >= 0) ++count[f.box_index];
  }
  for (std::size_t b = 0; b < kMaxBoxes; ++b) {
    if (count[b] >= 3) {
      if (box_index) *box_index = static_cast<int>(b);
      return true;
    }
  }
  return false;
}

bool World::resting_on_floor() const {
  const VehicleState& s = vehicle_.state();
  if (s.v_w.norm() > kRestSpeed_mps || s.w_b.norm() > kRestRate_radps) return false;
  int n = 0;
  for (int i = 0; i < ContactModel::kFeet; ++i) {
    n += (contact_.foot(i).in_contact && contact_.foot(i).surface == SurfaceKind::kFloor) ? 1 : 0;
  }
  return n >= 3;
}

BoxTruth World::box_truth(int i) const {
  BoxTruth t;
  if (i < 0 || static_cast<std::size_t>(i) >= sc_.scene.boxes.size()) return t;
  const BoxSpec& b = sc_.scene.boxes[static_cast<std::size_t>(i)];
  t.top_height_m = b.base_z_m + b.size_m[2];
  t.top_center_w = Eigen::Vector3d(b.center_xy_m[0], b.center_xy_m[1], t.top_height_m);
  t.yaw_rad = b.yaw_deg * M_PI / 180.0;
  t.size_m = Eigen::Vector3d(b.size_m[0], b.size_m[1], b.size_m[2]);
  return t;
}

BoxTruth World::target_box_truth() const { return box_truth(find_box(sc_, sc_.mission.target_box)); }

OpeningTruth World::opening_truth() const {
  OpeningTruth o;
  const int w = find_wall(sc_, sc_.mission.target_wall);
  if (sc_.mission.kind != MissionKind::kIngress || w < 0) return o;
  const WallSpec& ws = sc_.scene.walls[static_cast<std::size_t>(w)];
  const double yaw = ws.yaw_deg * M_PI / 180.0;
  o.wall_yaw_rad = yaw;
  o.normal_w = Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0);
  const int k = sc_.mission.target_opening;
  if (k < 0 || static_cast<std::size_t>(k) >= ws.openings.size()) return o;
  const OpeningSpec& op = ws.openings[static_cast<std::size_t>(k)];
  o.exists = true;
  o.center_w = Eigen::Vector3d(ws.center_xy_m[0], ws.center_xy_m[1], 0.0) +
               op.center_m[0] * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0) + Eigen::Vector3d(0, 0, op.center_m[1]);
  o.width_m = op.size_m[0];
  o.height_m = op.size_m[1];
  return o;
}

}  // namespace sim

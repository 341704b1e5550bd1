#include "onboard_pose.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pose {
namespace {

constexpr std::uint32_t kNoSample = 0xFFFFFFFFu;

std::uint32_t age_us(std::uint64_t now_us, std::uint64_t then_us) {
  if (then_us == 0 || then_us > now_us) return kNoSample;
  const std::uint64_t a = now_us - then_us;
  return a >= kNoSample ? kNoSample - 1 : static_cast<std::uint32_t>(a);
}

}  // namespace

bool parse_source(const char* text, PoseSourceKind& out) {
  if (std::strcmp(text, "mocap") == 0) out = PoseSourceKind::kMocap;
  else if (std::strcmp(text, "onboard") == 0) out = PoseSourceKind::kOnboard;
  else if (std::strcmp(text, "onboard_height") == 0) out = PoseSourceKind::kOnboardHeight;
  else return false;
  return true;
}

void OnboardPose::configure(const PoseParams& p) {
  params_ = p;
  if (!parse_source(p.source, kind_)) kind_ = PoseSourceKind::kMocap;  // the table rule refuses it first
  filter_.configure(p);
}

void OnboardPose::restart() {
  filter_.reset(params_.onboard_start_position_m, params_.onboard_start_yaw_rad, 0.0);
  have_range_ = have_baro_ = false;
}

void OnboardPose::apply_due() {
  // Not levelled yet: hand the samples over anyway, the filter counts them as not ready.
  const std::uint64_t t = filter_.time_us();
  if (have_range_ && (pending_range_.time_us <= t || !filter_.levelled())) {
    (void)filter_.update_range(pending_range_);
    have_range_ = false;
  }
  if (have_baro_ && (pending_baro_.time_us <= t || !filter_.levelled())) {
    (void)filter_.update_baro(pending_baro_);
    have_baro_ = false;
  }
}

void OnboardPose::feed(const fsw::dev::ImuSample* imu, std::size_t n, const fsw::dev::RangeSample* range,
                       const fsw::dev::BaroSample* baro) {
  if (range != nullptr) {
    pending_range_ = *range;  // a newer sample replaces one still waiting
    have_range_ = true;
  }
  if (baro != nullptr) {
    pending_baro_ = *baro;
    have_baro_ = true;
  }
  apply_due();
  for (std::size_t k = 0; imu != nullptr && k < n; ++k) {
    (void)filter_.propagate(imu[k]);
    apply_due();
  }
}

estimation::Verdict OnboardPose::feed_velocity(const estimation::BodyVelocitySample& s) {
  return filter_.update_body_velocity(s);
}

bool OnboardPose::imu_fresh(std::uint64_t now_us) const {
  const std::uint64_t t = filter_.time_us();
  return filter_.levelled() && (now_us <= t || now_us - t <= params_.stale_timeout_us);
}

void OnboardPose::state(std::uint64_t now_us, const VehicleState* mocap, VehicleState& out) const {
  const bool fresh = imu_fresh(now_us);
  const bool vertical = filter_.vertical_valid() && fresh;
  if (kind_ == PoseSourceKind::kOnboardHeight && mocap != nullptr) {
    // POSE.STATE carries the mocap sample's time of validity, older than the filter's
    // newest IMU sample by the mocap latency: the height is taken back to that time.
    out = *mocap;
    const double back_s = filter_.time_us() > mocap->time_us ? static_cast<double>(filter_.time_us() - mocap->time_us) * 1e-6 : 0.0;
    out.position_m[2] = filter_.position_m().z() - filter_.velocity_mps().z() * back_s;
    out.velocity_mps[2] = filter_.velocity_mps().z();
    out.valid = mocap->valid && vertical;
    out.velocity_valid = mocap->velocity_valid && vertical;
    out.stale = mocap->stale || !fresh;
    return;
  }
  out = VehicleState{};
  out.time_us = filter_.time_us();
  for (int i = 0; i < 3; ++i) {
    out.position_m[i] = filter_.position_m()[i];
    out.velocity_mps[i] = filter_.velocity_mps()[i];
  }
  const Eigen::Quaterniond& q = filter_.attitude();
  out.quat_wxyz[0] = q.w();
  out.quat_wxyz[1] = q.x();
  out.quat_wxyz[2] = q.y();
  out.quat_wxyz[3] = q.z();
  quat_to_euler(out.quat_wxyz, out.euler_rad);
  out.frame_number = filter_.counters().imu.used;
  out.valid = vertical && filter_.horizontal_valid();
  out.velocity_valid = out.valid;
  out.stale = !fresh;
}

void OnboardPose::fill_nav(std::uint64_t now_us, PoseSourceKind source, PoseNavPkt& pkt) const {
  const estimation::NavFilter& f = filter_;
  pkt.time_us = f.time_us();
  pkt.source = static_cast<std::uint32_t>(source);
  std::uint32_t st = 0;
  if (f.levelled()) st |= kNavLevelled;
  if (f.vertical_valid()) st |= kNavVerticalValid;
  if (f.horizontal_valid()) st |= kNavHorizontalValid;
  if (imu_fresh(now_us)) st |= kNavImuFresh;
  pkt.status = st;
  for (int i = 0; i < 3; ++i) {
    pkt.position_sigma_m[i] = static_cast<float>(f.sigma(estimation::kP + i));
    pkt.velocity_sigma_mps[i] = static_cast<float>(f.sigma(estimation::kV + i));
    pkt.attitude_sigma_rad[i] = static_cast<float>(f.sigma(estimation::kTh + i));
    pkt.accel_bias_mps2[i] = static_cast<float>(f.accel_bias_mps2()[i]);
    pkt.gyro_bias_radps[i] = static_cast<float>(f.gyro_bias_radps()[i]);
    pkt.velocity_innovation_mps[i] = static_cast<float>(f.innovations().velocity_b_mps[i]);
  }
  pkt.accel_bias_z_sigma_mps2 = static_cast<float>(f.sigma(estimation::kBa + 2));
  pkt.baro_bias_m = static_cast<float>(f.baro_bias_m());
  pkt.surface_height_m = static_cast<float>(f.surface_height_m());
  const estimation::Innovations& in = f.innovations();
  pkt.range_innovation_m = static_cast<float>(in.range_m);
  pkt.range_innovation_sigma_m = static_cast<float>(in.range_sigma_m);
  pkt.baro_innovation_m = static_cast<float>(in.baro_m);
  pkt.baro_innovation_sigma_m = static_cast<float>(in.baro_sigma_m);
  pkt.velocity_nis = static_cast<float>(in.velocity_nis);
  pkt.imu_age_us = age_us(now_us, f.time_us());
  pkt.range_age_us = age_us(now_us, f.last_range_us());
  pkt.baro_age_us = age_us(now_us, f.last_baro_us());
  pkt.velocity_age_us = age_us(now_us, f.last_velocity_us());
  const estimation::NavCounters& c = f.counters();
  pkt.imu_used = c.imu.used;
  pkt.imu_rejected = c.imu.rejected;
  pkt.imu_gaps = c.imu_gaps;
  pkt.range_used = c.range.used;
  pkt.range_rejected = c.range.rejected;
  pkt.range_out_of_window = c.range_out_of_window;
  pkt.surface_changes = c.surface_changes;
  pkt.baro_used = c.baro.used;
  pkt.baro_rejected = c.baro.rejected;
  pkt.velocity_used = c.velocity.used;
  pkt.velocity_rejected = c.velocity.rejected;
  pkt.covariance_repairs = c.covariance_repairs;
}

}  // namespace pose

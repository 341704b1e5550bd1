#include "plat/bench_can.hpp"

#include "plat/quadfsw_can.hpp"

namespace plat::can {

int make_imu_frames(const fsw::dev::ImuSample& s, std::uint8_t counter, can_frame out[2]) {
  int n = 0;
  if (s.has_gyro) {
    can_frame g{};
    g.can_id = kIdImuGyro;
    g.can_dlc = kMsgImuGyro.dlc;
    const Signal* gs = kMsgImuGyro.signals;
    (void)encode(g.data, gs[sig::kGyroX], s.angular_rate_radps[0]);
    (void)encode(g.data, gs[sig::kGyroY], s.angular_rate_radps[1]);
    (void)encode(g.data, gs[sig::kGyroZ], s.angular_rate_radps[2]);
    put_raw(g.data, gs[sig::kGyroCounter], counter);
    out[n++] = g;
  }
  can_frame a{};
  a.can_id = kIdImuAccel;
  a.can_dlc = kMsgImuAccel.dlc;
  const Signal* as = kMsgImuAccel.signals;
  bool sat = false;
  sat |= encode(a.data, as[sig::kAccelX], s.specific_force_mps2[0]);
  sat |= encode(a.data, as[sig::kAccelY], s.specific_force_mps2[1]);
  sat |= encode(a.data, as[sig::kAccelZ], s.specific_force_mps2[2]);
  put_raw(a.data, as[sig::kImuCounter], counter);
  put_raw(a.data, as[sig::kImuStatus], sat ? 1u : 0u);
  out[n++] = a;
  return n;
}

can_frame make_esc_status(bool armed, bool fault, std::uint8_t counter, double bus_voltage_v) {
  can_frame f{};
  f.can_id = kIdEscStatus;
  f.can_dlc = kMsgEscStatus.dlc;
  const Signal* s = kMsgEscStatus.signals;
  put_raw(f.data, s[sig::kEscArmed], armed ? 1u : 0u);
  put_raw(f.data, s[sig::kEscFault], fault ? 1u : 0u);
  put_raw(f.data, s[sig::kEscCounter], counter);
  (void)encode(f.data, s[sig::kEscBusVoltage], bus_voltage_v);
  return f;
}

FswFrame decode_fsw_frame(const can_frame& f, fsw::dev::AttitudeCommand& cmd) {
  if ((f.can_id & (CAN_ERR_FLAG | CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) return FswFrame::kOther;
  const std::uint32_t id = f.can_id & CAN_SFF_MASK;
  if (id == kIdAttCmd) {
    if (f.can_dlc != kMsgAttCmd.dlc) return FswFrame::kMalformed;
    const Signal* s = kMsgAttCmd.signals;
    cmd.roll_rad = static_cast<float>(decode(f.data, s[sig::kRoll]));
    cmd.pitch_rad = static_cast<float>(decode(f.data, s[sig::kPitch]));
    cmd.yaw_rate_mode = get_raw(f.data, s[sig::kYawRateMode]) != 0;
    const float yaw = static_cast<float>(decode(f.data, s[sig::kYaw]));
    cmd.yaw_rad = cmd.yaw_rate_mode ? 0.0f : yaw;
    cmd.yaw_rate_radps = cmd.yaw_rate_mode ? yaw : 0.0f;
    cmd.collective_thrust_n = static_cast<float>(decode(f.data, s[sig::kThrust]));
    return FswFrame::kAttCmd;
  }
  if (id == kIdEscKill) {
    return (f.can_dlc == kMsgEscKill.dlc && f.data[0] == kKillMagic) ? FswFrame::kEscKill : FswFrame::kMalformed;
  }
  if (id == kIdEscArm) {
    return (f.can_dlc == kMsgEscArm.dlc && f.data[0] == kArmMagic) ? FswFrame::kEscArm : FswFrame::kMalformed;
  }
  return FswFrame::kOther;
}

}  // namespace plat::can

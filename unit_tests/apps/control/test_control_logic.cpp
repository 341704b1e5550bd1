// PositionController against a point-mass model of the vehicle and its inner loop.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>

#include "position_controller.hpp"

using control::ControlGains;
using control::ControlInput;
using control::PositionController;
using control::Setpoint;

namespace {
// Point mass driven by the commanded attitude and thrust (ideal inner loop), ZYX, FLU.
struct PointMass {
  double p[3] = {0, 0, 1};
  double v[3] = {0, 0, 0};
  double mass_kg = 1.2;
  double g = 9.80665;
  double wind_accel[3] = {0, 0, 0};
  void step(const fsw::dev::AttitudeCommand& c, double dt) {
    const double r = c.roll_rad, pt = c.pitch_rad, y = c.yaw_rad;
    // body z in world = Rz(y) * (cos r sin p, -sin r, cos r cos p)
    const double bx = std::cos(r) * std::sin(pt), by = -std::sin(r), bz = std::cos(r) * std::cos(pt);
    const double wx = std::cos(y) * bx - std::sin(y) * by, wy = std::sin(y) * bx + std::cos(y) * by;
    const double f = c.collective_thrust_n / mass_kg;
    const double a[3] = {f * wx + wind_accel[0], f * wy + wind_accel[1], f * bz - g + wind_accel[2]};
    for (int i = 0; i < 3; ++i) {
      v[i] += a[i] * dt;
      p[i] += v[i] * dt;
    }
  }
  ControlInput input(std::uint64_t t_us, double yaw) const {
    ControlInput in;
    in.time_us = t_us;
    for (int i = 0; i < 3; ++i) {
      in.position_m[i] = p[i];
      in.velocity_mps[i] = v[i];
    }
    in.yaw_rad = yaw;
    return in;
  }
};

double fly(PositionController& pc, PointMass& pm, const Setpoint& sp, double seconds, double yaw,
           double* max_tilt = nullptr, double* max_speed = nullptr) {
  const double dt = 0.01;
  const int n = static_cast<int>(seconds / dt);
  double tilt_max = 0, speed_max = 0;
  for (int k = 0; k < n; ++k) {
    const auto cmd = pc.step(pm.input(k * 10000, yaw), sp, dt);
    tilt_max = std::fmax(tilt_max, std::acos(std::cos(cmd.roll_rad) * std::cos(cmd.pitch_rad)));
    speed_max = std::fmax(speed_max, std::hypot(pm.v[0], pm.v[1]));
    pm.step(cmd, dt);
  }
  if (max_tilt) *max_tilt = tilt_max;
  if (max_speed) *max_speed = speed_max;
  return std::sqrt(std::pow(pm.p[0] - sp.position_m[0], 2) + std::pow(pm.p[1] - sp.position_m[1], 2) +
                   std::pow(pm.p[2] - sp.position_m[2], 2));
}
}  // namespace

TEST_GROUP(PositionController) {
  PositionController pc;
  PointMass pm;
};

TEST(PositionController, HoverAtSetpointGivesHoverThrustLevel) {
  Setpoint sp;
  sp.position_m[2] = 1.0;
  const auto cmd = pc.step(pm.input(0, 0), sp, 0.01);
  DOUBLES_EQUAL(1.2 * 9.80665, cmd.collective_thrust_n, 1e-3);
  DOUBLES_EQUAL(0.0, cmd.roll_rad, 1e-9);
  DOUBLES_EQUAL(0.0, cmd.pitch_rad, 1e-9);
}

TEST(PositionController, ForwardDemandPitchesNoseDownAtYawZero) {
  Setpoint sp;
  sp.position_m[0] = 0.5;  // ahead along world x
  sp.position_m[2] = 1.0;
  pc.reset(pm.input(0, 0));
  const auto cmd = pc.step(pm.input(0, 0), sp, 0.01);
  CHECK(cmd.pitch_rad > 0.0);  // positive pitch about body y (left) tilts thrust forward
  DOUBLES_EQUAL(0.0, cmd.roll_rad, 1e-9);
}

TEST(PositionController, DemandRotatedByYaw) {
  // Facing world +y (yaw 90 deg), a target along world +x is to the vehicle's right:
  // roll positive (right side down in FLU, body z tilts toward -y_body), no pitch.
  Setpoint sp;
  sp.position_m[0] = 0.5;
  sp.position_m[2] = 1.0;
  sp.yaw_rad = M_PI / 2;
  pc.reset(pm.input(0, M_PI / 2));
  const auto cmd = pc.step(pm.input(0, M_PI / 2), sp, 0.01);
  CHECK(cmd.roll_rad > 0.0);
  DOUBLES_EQUAL(0.0, cmd.pitch_rad, 1e-6);
}

TEST(PositionController, StepConvergesWithoutExceedingLimits) {
  Setpoint sp;
  sp.position_m[0] = 2.0;
  sp.position_m[1] = -1.0;
  sp.position_m[2] = 1.5;
  pc.reset(pm.input(0, 0));
  double tilt = 0, speed = 0;
  const double err = fly(pc, pm, sp, 12.0, 0.0, &tilt, &speed);
  CHECK(err < 0.01);
  CHECK(tilt <= pc.gains().max_tilt_rad + 1e-6);
  CHECK(speed < pc.gains().max_speed_xy_mps * 1.25);  // slew limit bounds the cruise speed
}

TEST(PositionController, IntegratorRemovesSteadyWindOffset) {
  Setpoint sp;
  sp.position_m[2] = 1.0;
  pm.wind_accel[0] = 0.5;  // steady push along +x
  pc.reset(pm.input(0, 0));
  const double err = fly(pc, pm, sp, 25.0, 0.0);
  CHECK(err < 0.005);
}

TEST(PositionController, TiltLimitHoldsForLargeError) {
  Setpoint sp;
  sp.position_m[0] = 50.0;
  sp.position_m[2] = 1.0;
  pc.reset(pm.input(0, 0));
  double tilt = 0;
  fly(pc, pm, sp, 5.0, 0.0, &tilt);
  CHECK(tilt <= pc.gains().max_tilt_rad + 1e-6);
}

TEST(PositionController, ThrustClampedAndIntegratorDoesNotWindUp) {
  // Setpoint far below while the "ground" holds the vehicle: thrust must sit at the minimum
  // and, once the setpoint returns, the integrator must not keep it pinned.
  ControlGains g;
  pc.set_gains(g);
  Setpoint down;
  down.position_m[2] = -5.0;
  ControlInput on_ground = pm.input(0, 0);
  on_ground.position_m[2] = 0.0;
  pc.reset(on_ground);
  fsw::dev::AttitudeCommand cmd{};
  for (int k = 0; k < 1000; ++k) cmd = pc.step(on_ground, down, 0.01);  // 10 s pinned
  DOUBLES_EQUAL(g.thrust_min_n, cmd.collective_thrust_n, 1e-6);
  CHECK(std::fabs(pc.diag().integrator_mps2[2]) <= g.i_limit_z_mps2 + 1e-9);
  Setpoint level;
  level.position_m[2] = 0.0;
  for (int k = 0; k < 1000; ++k) cmd = pc.step(on_ground, level, 0.01);  // slew back takes 8.3 s
  // Back at the setpoint: near hover thrust within the integrator clamp, not at the floor.
  CHECK(cmd.collective_thrust_n > g.mass_kg * (g.gravity_mps2 - g.i_limit_z_mps2) - 1e-6);
}

TEST(PositionController, YawSlewedAndWrapped) {
  Setpoint sp;
  sp.position_m[2] = 1.0;
  sp.yaw_rad = -3.0;  // from +3.0 the short way is +0.283 rad through pi
  pc.reset(pm.input(0, 3.0));
  auto cmd = pc.step(pm.input(0, 3.0), sp, 0.01);
  CHECK(cmd.yaw_rad > 3.0 || cmd.yaw_rad < -3.0);
  for (int k = 0; k < 100; ++k) cmd = pc.step(pm.input(0, 3.0), sp, 0.01);
  DOUBLES_EQUAL(-3.0, cmd.yaw_rad, 1e-6);
}

// landing_c crashed after an approach that overshot the estimate by 18 mm and crept back for
// seconds: the old lateral gains (kp 2, ki 1, kd 2.6) have a slow, lightly damped integrator
// mode. A 0.3 m move must settle with at most 5 mm overshoot and hold within 3 mm, 4 s after
// the setpoint arrives (the gear of platform c has 12 mm to the edge).
TEST(PositionController, LateralMoveSettlesWithoutOvershoot) {
  Setpoint sp;
  sp.position_m[2] = 1.0;
  pc.reset(pm.input(0, 0));
  sp.position_m[0] = 0.3;
  const double dt = 0.01;
  double overshoot = 0, late_err = 0;
  for (int k = 0; k < 800; ++k) {
    const auto cmd = pc.step(pm.input(static_cast<std::uint64_t>(k) * 10000, 0.0), sp, dt);
    pm.step(cmd, dt);
    overshoot = std::fmax(overshoot, pm.p[0] - 0.3);
    if (k >= 400) late_err = std::fmax(late_err, std::hypot(pm.p[0] - 0.3, pm.p[1]));
  }
  CHECK(overshoot < 0.005);
  CHECK(late_err < 0.003);
}

// The integrator only runs inside i_zone_xy_m: a vehicle held far from its setpoint (a long
// move, a shove) must not wind it up.
TEST(PositionController, LateralIntegratorIdleOutsideZone) {
  Setpoint sp;
  sp.position_m[2] = 1.0;
  pc.reset(pm.input(0, 0));
  pm.p[0] = -(pc.gains().i_zone_xy_m + 0.05);  // pinned outside the zone
  for (int k = 0; k < 300; ++k) {
    (void)pc.step(pm.input(static_cast<std::uint64_t>(k) * 10000, 0.0), sp, 0.01);
  }
  DOUBLES_EQUAL(0.0, pc.diag().integrator_mps2[0], 1e-12);
  pm.p[0] = -(pc.gains().i_zone_xy_m - 0.05);  // inside: integrates toward the setpoint
  for (int k = 300; k < 400; ++k) {
    (void)pc.step(pm.input(static_cast<std::uint64_t>(k) * 10000, 0.0), sp, 0.01);
  }
  CHECK(pc.diag().integrator_mps2[0] > 0.0);
}

TEST(PositionController, PreciseLateralGainsCutAGustsPush) {
  // A 1 s lateral gust of 1.5 m/s^2 (drag of a ~2 m/s gust on the 1.2 kg vehicle) while
  // holding a point: the peak offset at the table's gains (kp 4, kd 4) against the precise set
  // autonomy asks for in the ingress pass (8 / 5.6). Without the flag the precise gains are
  // not used: the same flight as the plain set.
  auto peak = [](bool precise, double kp_precise) {
    ControlGains g;
    g.kp_xy_precise = kp_precise;
    g.kd_xy_precise = kp_precise > 0 ? 5.6 : 0.0;
    PositionController pc(g);
    PointMass pm;
    Setpoint sp;
    sp.position_m[2] = 1.0;
    sp.precise_xy = precise;
    double peak_m = 0;
    for (int k = 0; k < 400; ++k) {
      pm.wind_accel[1] = (k >= 50 && k < 150) ? 1.5 : 0.0;
      const auto cmd = pc.step(pm.input(k * 10000, 0.0), sp, 0.01);
      pm.step(cmd, 0.01);
      peak_m = std::fmax(peak_m, std::fabs(pm.p[1]));
    }
    return peak_m;
  };
  const double plain = peak(false, 8.0), precise = peak(true, 8.0);
  CHECK(plain > 0.2);                // the table's loop lets the gust push it 0.23 m
  CHECK(precise < 0.7 * plain);      // the precise set 0.15 m
  DOUBLES_EQUAL(plain, peak(true, 0.0), 1e-12);   // flag set but no precise gains: unchanged
  DOUBLES_EQUAL(plain, peak(false, 8.0), 1e-12);  // precise gains but no flag: unchanged
}

namespace {
// A steady push the integrators have to hold: lateral wind and a heavier-than-modelled vehicle.
void hold_against_push(PositionController& pc, PointMass& pm, const Setpoint& sp, int steps, int k0 = 0) {
  pm.wind_accel[0] = 0.5;
  pm.wind_accel[2] = -0.4;
  for (int k = k0; k < k0 + steps; ++k) {
    const auto cmd = pc.step(pm.input(static_cast<std::uint64_t>(k) * 10000, 0.0), sp, 0.01);
    pm.step(cmd, 0.01);
  }
}
}  // namespace

TEST(PositionController, NewIntegralGainsAreTakenWithoutAJump) {
  Setpoint sp;
  sp.position_m[2] = 1.0;
  hold_against_push(pc, pm, sp, 2500);  // 25 s: the integrators carry the push
  const double before_x = pc.diag().integrator_mps2[0];
  const double before_z = pc.diag().integrator_mps2[2];
  CHECK(before_x < -0.3);  // pushing back against the +0.5 m/s^2 wind
  CHECK(before_z > 0.2);
  ControlGains g = pc.gains();
  g.ki_xy *= 2.0;  // a ground table doubling ki, and one halving ki_z
  g.ki_z *= 0.5;
  pc.set_gains(g);
  hold_against_push(pc, pm, sp, 1, 2500);
  // One step later the contributions are where they were (only one step of new integration),
  // not doubled / halved with the gain.
  DOUBLES_EQUAL(before_x, pc.diag().integrator_mps2[0], 0.01 * std::fabs(before_x));
  DOUBLES_EQUAL(before_z, pc.diag().integrator_mps2[2], 0.01 * std::fabs(before_z));
  // A zero gain clears the contribution; raising it again starts from zero, not from the
  // integral that kept accumulating meanwhile.
  g.ki_xy = 0.0;
  pc.set_gains(g);
  hold_against_push(pc, pm, sp, 200, 2501);
  DOUBLES_EQUAL(0.0, pc.diag().integrator_mps2[0], 0.0);
  g.ki_xy = 0.6;
  pc.set_gains(g);
  hold_against_push(pc, pm, sp, 1, 2701);
  CHECK(std::fabs(pc.diag().integrator_mps2[0]) < 0.01);
}

TEST(PositionController, ATableRepeatingTheGainsLeavesTheFlightBitIdentical) {
  // A table that repeats the active gains (every flight that never changes ki in flight) must
  // not change one bit of the output: the shipped scenarios' telemetry hashes rely on it.
  PositionController other;
  PointMass pm2;
  Setpoint sp;
  sp.position_m[2] = 1.0;
  hold_against_push(pc, pm, sp, 1000);
  hold_against_push(other, pm2, sp, 1000);
  const ControlGains same = pc.gains();
  pc.set_gains(same);
  hold_against_push(pc, pm, sp, 500, 1000);
  hold_against_push(other, pm2, sp, 500, 1000);
  for (int i = 0; i < 3; ++i) CHECK_EQUAL(other.diag().integrator_mps2[i], pc.diag().integrator_mps2[i]);
  for (int i = 0; i < 3; ++i) CHECK_EQUAL(pm2.p[i], pm.p[i]);
}

// Vehicle, inner loop, contact, sensors and determinism of the simulated world.
#include <cmath>
#include <cstring>
#include <vector>

#include <CppUTest/TestHarness.h>

#include "sim_devices.hpp"
#include "world.hpp"

namespace {

using fsw::dev::AttitudeCommand;
using fsw::dev::DevStatus;

// A physics-only world (no renderer) from a scenario, with edits.
sim::Scenario hover_scenario(double height_m) {
  sim::Scenario sc = sim::default_landing_scenario();
  sc.vehicle.start_xy_m = {-1.0, -1.0};
  sc.vehicle.start_height_m = height_m;
  sc.vehicle.start_armed = true;
  return sc;
}

void init(sim::World& w, const sim::Scenario& sc, bool render = false) {
  std::string err;
  CHECK_TEXT(w.init(sc, &err, render), err.c_str());
}

AttitudeCommand level(double thrust_n) {
  AttitudeCommand c;
  c.collective_thrust_n = static_cast<float>(thrust_n);
  return c;
}

double roll_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(2, 1), R(2, 2));
}
double pitch_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
}

// Simple altitude hold for tests that need the vehicle to stay up while tilting.
AttitudeCommand hold_altitude(const sim::World& w, double z_ref, double roll, double pitch) {
  const sim::VehicleState& s = w.truth();
  const double hover = w.vehicle().hover_thrust_n();
  const double tilt = std::cos(roll) * std::cos(pitch);
  AttitudeCommand c;
  c.roll_rad = static_cast<float>(roll);
  c.pitch_rad = static_cast<float>(pitch);
  c.collective_thrust_n = static_cast<float>((hover + 8.0 * (z_ref - s.p_w.z()) - 5.0 * s.v_w.z()) / tilt);
  return c;
}

}  // namespace

TEST_GROUP(SimVehicle){};

TEST(SimVehicle, HoverEquilibriumAtDocumentedThrust) {
  sim::World w;
  init(w, hover_scenario(1.0));
  // docs/sim.md: hover thrust = mass x g = 1.2 kg x 9.80665 = 11.768 N.
  DOUBLES_EQUAL(11.768, w.vehicle().hover_thrust_n(), 0.001);
  const double z0 = w.truth().p_w.z();
  CHECK(w.command_attitude(level(11.768)) == DevStatus::kOk);
  w.advance_to(5000000);
  DOUBLES_EQUAL(z0, w.truth().p_w.z(), 0.005);
  DOUBLES_EQUAL(0.0, w.truth().v_w.norm(), 0.002);
  DOUBLES_EQUAL(0.0, std::fabs(roll_of(w.truth().q_wb)) + std::fabs(pitch_of(w.truth().q_wb)), 1e-3);
  // 3 % more thrust climbs: the equilibrium is at the documented value, not anywhere.
  sim::World w2;
  init(w2, hover_scenario(1.0));
  w2.command_attitude(level(11.768 * 1.03));
  w2.advance_to(2000000);
  CHECK(w2.truth().p_w.z() > z0 + 0.3);
}

TEST(SimVehicle, StepInRollSetpoint) {
  sim::World w;
  init(w, hover_scenario(2.0));
  const double target = 10.0 * M_PI / 180.0;
  double peak = 0.0;
  double at_150ms = 0.0;
  for (int ms = 1; ms <= 1000; ++ms) {
    w.command_attitude(hold_altitude(w, 2.0, target, 0.0));
    w.advance_to(static_cast<std::uint64_t>(ms) * 1000);
    const double r = roll_of(w.truth().q_wb);
    peak = std::max(peak, r);
    if (ms == 150) at_150ms = r;
  }
  const double final_roll = roll_of(w.truth().q_wb);
  CHECK_TEXT(at_150ms > 0.7 * target, ("too slow: " + std::to_string(at_150ms)).c_str());  // rise time
  CHECK_TEXT(peak < 1.25 * target, ("overshoot: " + std::to_string(peak)).c_str());
  DOUBLES_EQUAL(target, final_roll, 0.5 * M_PI / 180.0);
  DOUBLES_EQUAL(0.0, pitch_of(w.truth().q_wb), 0.5 * M_PI / 180.0);
  // Rolling right-wing-down (positive roll about body x, FLU) accelerates toward -y.
  CHECK(w.truth().v_w.y() < -0.3);
}

TEST(SimVehicle, YawRateModeTurns) {
  sim::World w;
  init(w, hover_scenario(2.0));
  AttitudeCommand c = level(w.vehicle().hover_thrust_n());
  c.yaw_rate_mode = true;
  c.yaw_rate_radps = 0.5f;
  for (int ms = 1; ms <= 2000; ++ms) {
    w.command_attitude(c);
    w.advance_to(static_cast<std::uint64_t>(ms) * 1000);
  }
  DOUBLES_EQUAL(0.5, w.truth().w_b.z(), 0.05);
  const double yaw = sim::yaw_of(w.truth().q_wb);
  CHECK(yaw > 0.8 && yaw < 1.0);
}

TEST(SimVehicle, FreeFallMatchesG) {
  sim::Scenario sc = hover_scenario(3.0);
  sc.vehicle.start_armed = false;
  sc.vehicle.drag_linear_n_per_mps = 0.0;
  sim::World w;
  init(w, sc);
  const double z0 = w.truth().p_w.z();
  w.advance_to(500000);
  // z = z0 - g t^2 / 2 at t = 0.5 s (semi-implicit Euler at 0.5 ms: error ~ g t dt / 2).
  DOUBLES_EQUAL(z0 - 0.5 * sim::kGravity_mps2 * 0.25, w.truth().p_w.z(), 0.002);
  DOUBLES_EQUAL(-sim::kGravity_mps2 * 0.5, w.truth().v_w.z(), 1e-6);
  // The accelerometer reads (nearly) zero specific force in free fall.
  fsw::dev::ImuSample buf[600];
  const std::size_t n = w.drain_imu(buf, 600);
  CHECK_EQUAL(500u, n);
  double mz = 0;
  for (std::size_t i = 100; i < n; ++i) mz += buf[i].specific_force_mps2[2];
  DOUBLES_EQUAL(0.0, mz / (n - 100), 0.2);
}

TEST(SimVehicle, KillLineSpinsMotorsDownAndLatches) {
  sim::World w;
  init(w, hover_scenario(6.0));
  sim::SimMotorSwitch kill(w);
  sim::SimAttitudeSink sink(w);
  CHECK(kill.armed());
  CHECK(sink.send(level(11.768)) == DevStatus::kOk);
  w.advance_to(200000);
  CHECK(kill.cut() == DevStatus::kOk);
  CHECK_FALSE(kill.armed());
  w.advance_to(250000);
  const double t50 = w.truth().motor_thrust_n[0];
  CHECK(t50 > 0.3 && t50 < 2.9);  // spinning down with the rotor lag, not instantly zero
  CHECK(sink.send(level(20.0)) == DevStatus::kOk);  // commands do not re-enable a cut motor
  w.advance_to(1000000);
  CHECK(w.truth().motor_thrust_n[0] < 0.02);
  CHECK(w.truth().v_w.z() < -3.0);
  CHECK(kill.arm() == DevStatus::kError);  // falling fast: not a safe state to re-arm
  CHECK_FALSE(kill.armed());
}

TEST(SimVehicle, BadCommandsRejectedAndCounted) {
  sim::World w;
  init(w, hover_scenario(1.0));
  sim::SimAttitudeSink sink(w);
  AttitudeCommand c = level(11.768);
  c.roll_rad = NAN;
  CHECK(sink.send(c) == DevStatus::kError);
  CHECK_EQUAL(1u, w.rejected_commands());
  c = level(1000.0);
  c.pitch_rad = 3.0f;
  CHECK(sink.send(c) == DevStatus::kOk);
  CHECK_EQUAL(1u, w.clamped_commands());
  w.advance_to(300000);
  // Clamped to the maximum tilt (35 deg), not 3 rad.
  CHECK(std::fabs(pitch_of(w.truth().q_wb)) < 36.0 * M_PI / 180.0);
}

TEST_GROUP(SimContact){};

TEST(SimContact, RestsOnEachPaperPlatformAtItsHeight) {
  const char* files[] = {"tables/scenarios/landing_a.toml", "tables/scenarios/landing_b.toml",
                         "tables/scenarios/landing_c.toml"};
  for (const char* f : files) {
    sim::Scenario sc;
    CHECK(sim::load_scenario_file(f, sc).ok);
    const int b = sim::find_box(sc, sc.mission.target_box);
    const sim::BoxSpec& box = sc.scene.boxes[static_cast<std::size_t>(b)];
    sc.vehicle.start_xy_m = box.center_xy_m;
    sc.vehicle.start_height_m = box.size_m[2] + 0.10;  // dropped from 10 cm above the top
    sc.vehicle.start_yaw_deg = box.yaw_deg;
    sim::World w;
    init(w, sc);
    w.advance_to(3000000);
    int on = -1;
    CHECK_TEXT(w.resting_on_box(&on), f);
    CHECK_EQUAL(b, on);
    const sim::BoxTruth t = w.target_box_truth();
    DOUBLES_EQUAL(box.size_m[2], t.top_height_m, 1e-12);
    // Feet at the top height (within the gear's static compression, under 1 mm).
    DOUBLES_EQUAL(t.top_height_m, w.truth().p_w.z() - sc.vehicle.gear_height_m, 0.001);
    CHECK(w.first_box_contact_us() > 100000 && w.first_box_contact_us() < 200000);  // 10 cm fall: ~143 ms
    for (int i = 0; i < 4; ++i) CHECK(w.foot(i).surface == sim::SurfaceKind::kBoxTop);
  }
}

TEST(SimContact, SlidesOffAnEdge) {
  sim::Scenario sc;
  CHECK(sim::load_scenario_file("tables/scenarios/landing_b.toml", sc).ok);
  const sim::BoxSpec& box = sc.scene.boxes[0];
  const double yaw = box.yaw_deg * M_PI / 180.0;
  // Centre of mass 4 cm beyond the box's +x edge: two feet over the top, two over the drop.
  const double off = 0.5 * box.size_m[0] + 0.04;
  sc.vehicle.start_xy_m = {box.center_xy_m[0] + off * std::cos(yaw), box.center_xy_m[1] + off * std::sin(yaw)};
  sc.vehicle.start_height_m = box.size_m[2] + 0.01;
  sc.vehicle.start_yaw_deg = box.yaw_deg;
  sim::World w;
  init(w, sc);
  w.advance_to(150000);
  CHECK(w.first_box_contact_us() != sim::kNever);  // the inner feet did touch the top
  w.advance_to(4000000);
  CHECK_FALSE(w.resting_on_box(nullptr));
  CHECK(w.truth().p_w.z() < box.size_m[2]);  // ended below the top, on the floor
  // At rest on the floor, on its gear or (tipped over) on its rotor hubs.
  CHECK(w.truth().p_w.z() > -0.005 && w.truth().p_w.z() < sc.vehicle.gear_height_m + 0.01);
  CHECK(w.truth().v_w.norm() < 0.05);
  // And the same drop with all four feet 1.5 cm inside the edge stays on the top.
  sim::Scenario sc2 = sc;
  const double in = 0.5 * box.size_m[0] - 0.09;
  sc2.vehicle.start_xy_m = {box.center_xy_m[0] + in * std::cos(yaw), box.center_xy_m[1] + in * std::sin(yaw)};
  sim::World w2;
  init(w2, sc2);
  w2.advance_to(3000000);
  CHECK(w2.resting_on_box(nullptr));
}

// A vehicle tipping off a platform edge falls beside it: it is not thrown across the room and
// does not end below the floor. (The rotor-tip sphere used to meet the box side at once at
// ~15 cm depth when its centre crossed the top-face plane, storing ~20 J: 4 m/s sideways.)
TEST(SimContact, TippingOffAnEdgeFallsBesideIt) {
  const char* files[] = {"tables/scenarios/landing_b.toml", "tables/scenarios/landing_c.toml"};
  for (const char* f : files) {
    sim::Scenario sc;
    CHECK(sim::load_scenario_file(f, sc).ok);
    const int b = sim::find_box(sc, sc.mission.target_box);
    const sim::BoxSpec& box = sc.scene.boxes[static_cast<std::size_t>(b)];
    const double yaw = box.yaw_deg * M_PI / 180.0;
    const double off = 0.5 * box.size_m[0] + 0.04;
    const double x0 = box.center_xy_m[0] + off * std::cos(yaw), y0 = box.center_xy_m[1] + off * std::sin(yaw);
    sc.vehicle.start_xy_m = {x0, y0};
    sc.vehicle.start_height_m = box.size_m[2] + 0.01;
    sc.vehicle.start_yaw_deg = box.yaw_deg;
    sim::World w;
    init(w, sc);
    double max_lateral_speed_mps = 0.0;
    for (std::int64_t t_us = 10000; t_us <= 4000000; t_us += 10000) {
      w.advance_to(t_us);
      const Eigen::Vector3d& v = w.truth().v_w;
      max_lateral_speed_mps = std::max(max_lateral_speed_mps, std::hypot(v.x(), v.y()));
    }
    const Eigen::Vector3d& p = w.truth().p_w;
    CHECK_FALSE(w.resting_on_box(nullptr));
    CHECK_TEXT(max_lateral_speed_mps < 1.5, f);
    CHECK_TEXT(std::hypot(p.x() - x0, p.y() - y0) < 0.35, f);
    CHECK_TEXT(p.z() > -0.005, f);  // on its gear or on its rotor hubs, never below the floor
    CHECK_TEXT(w.truth().v_w.norm() < 0.05, f);  // and at rest there
  }
}

TEST(SimContact, TouchdownImpulseReachesAccelerometer) {
  sim::Scenario sc = hover_scenario(0.3);
  sc.vehicle.start_armed = false;
  sim::World w;
  init(w, sc);
  std::vector<fsw::dev::ImuSample> buf(2000);
  w.advance_to(1500000);
  const std::size_t n = w.drain_imu(buf.data(), buf.size());
  CHECK_EQUAL(1500u, n);
  double peak = 0;
  std::uint64_t t_peak = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (buf[i].specific_force_mps2[2] > peak) {
      peak = buf[i].specific_force_mps2[2];
      t_peak = buf[i].time_us;
    }
  }
  // 30 cm drop lands at 2.4 m/s; the gear spring stops it within a few ms: several g.
  CHECK_TEXT(peak > 3.0 * sim::kGravity_mps2, std::to_string(peak).c_str());
  CHECK(t_peak > 240000 && t_peak < 300000);
  CHECK(w.first_touchdown_us() == sim::kNever);  // it was never airborne for 0.5 s
  // At rest afterwards: +g on body z.
  DOUBLES_EQUAL(sim::kGravity_mps2, buf[n - 1].specific_force_mps2[2], 0.4);
}

TEST_GROUP(SimSensors){};

TEST(SimSensors, PoseRateLatencyNoiseAndDropouts) {
  sim::Scenario sc = hover_scenario(1.0);
  sc.pose.rate_hz = 100.0;
  sc.pose.latency_ms = 20.0;
  sc.pose.position_noise_m = 0.001;
  sc.pose.dropout_probability = 0.2;
  sim::World w;
  init(w, sc);
  sim::SimPoseSource pose(w);
  w.command_attitude(level(w.vehicle().hover_thrust_n()));
  int got = 0, gaps = 0;
  std::uint32_t last = 0;
  double err_sum2 = 0;
  fsw::dev::PoseSample s;
  for (int ms = 1; ms <= 2000; ++ms) {
    w.advance_to(static_cast<std::uint64_t>(ms) * 1000);
    const DevStatus st = pose.poll(s);
    if (st == DevStatus::kOk) {
      ++got;
      CHECK_EQUAL(20000u, w.now_us() - s.time_us);  // latency
      if (last != 0 && s.frame_number != last + 1) gaps += static_cast<int>(s.frame_number - last - 1);
      last = s.frame_number;
      err_sum2 += std::pow(s.position_m[2] - w.truth().p_w.z(), 2);  // truth barely moves in hover
    } else {
      CHECK(st == DevStatus::kNoData);
    }
  }
  // 200 samples in 2 s minus the latency, 20 % dropped.
  CHECK(got > 130 && got < 180);
  CHECK(gaps > 20);
  const double rms = std::sqrt(err_sum2 / got);
  CHECK(rms > 0.0005 && rms < 0.002);
}

TEST(SimSensors, ImuRateBiasAndNoiseAtRest) {
  sim::Scenario sc = hover_scenario(0.0);
  sc.vehicle.start_armed = false;
  sc.imu.accel_bias_mps2 = 0.0;
  sc.imu.accel_noise_mps2 = 0.05;
  sim::World w;
  init(w, sc);
  sim::SimImuSource imu(w);
  w.advance_to(1000000);
  std::vector<fsw::dev::ImuSample> buf(1200);
  const std::size_t n = imu.drain(buf.data(), buf.size());
  CHECK_EQUAL(1000u, n);  // 1 kHz
  double m = 0, v = 0;
  for (std::size_t i = 0; i < n; ++i) m += buf[i].specific_force_mps2[2];
  m /= n;
  for (std::size_t i = 0; i < n; ++i) v += std::pow(buf[i].specific_force_mps2[2] - m, 2);
  DOUBLES_EQUAL(sim::kGravity_mps2, m, 0.01);
  DOUBLES_EQUAL(0.05, std::sqrt(v / n), 0.01);
  CHECK(buf[0].has_gyro);
  // Draining into too small a buffer drops and counts the rest.
  w.advance_to(1100000);
  CHECK_EQUAL(10u, imu.drain(buf.data(), 10));
  CHECK_EQUAL(90u, imu.dropped_count());
}

TEST(SimSensors, MotorVibrationShowsInHover) {
  sim::World w;
  init(w, hover_scenario(1.0));
  w.command_attitude(level(w.vehicle().hover_thrust_n()));
  w.advance_to(1000000);
  std::vector<fsw::dev::ImuSample> buf(1200);
  const std::size_t n = w.drain_imu(buf.data(), buf.size());
  double v = 0;
  for (std::size_t i = 0; i < n; ++i) v += buf[i].specific_force_mps2[0] * buf[i].specific_force_mps2[0];
  CHECK(std::sqrt(v / n) > 0.1);  // vibration (0.3 m/s^2 scale) well above the 0.05 noise
}

TEST(SimSensors, CameraFramesAtRateWithExposureChanges) {
  sim::Scenario sc = sim::default_landing_scenario();
  sc.scene.floor.size_px = 512;
  sc.camera.rate_hz = 20.0;
  sim::CameraSpec::ExposureChange ch;
  ch.t_s = 0.5;
  ch.exposure_us = 2500.0;
  sc.camera.exposure_changes.push_back(ch);
  sc.vehicle.start_height_m = 1.0;
  sc.vehicle.start_armed = true;
  sim::World w;
  init(w, sc, true);
  sim::SimCamera cam(w);
  CHECK_EQUAL(640, cam.width());
  std::vector<std::uint8_t> img(640 * 480);
  fsw::dev::CameraFrameMeta meta;
  w.command_attitude(level(w.vehicle().hover_thrust_n()));
  w.advance_to(10000);
  CHECK(cam.grab(img.data(), img.size(), meta) == DevStatus::kOk);
  CHECK(cam.grab(img.data(), img.size(), meta) == DevStatus::kNoData);
  w.advance_to(300000);
  CHECK(cam.grab(img.data(), img.size(), meta) == DevStatus::kOk);
  CHECK_EQUAL(7u, meta.sequence);  // frames at 0, 50, ..., 300 ms (older ones superseded)
  CHECK_EQUAL(300000u, meta.exposure_mid_us);
  CHECK_EQUAL(5000u, meta.exposure_us);
  double bright1 = 0;
  for (auto p : img) bright1 += p;
  w.advance_to(800000);
  CHECK(cam.grab(img.data(), img.size(), meta) == DevStatus::kOk);
  CHECK_EQUAL(2500u, meta.exposure_us);
  double bright2 = 0;
  for (auto p : img) bright2 += p;
  DOUBLES_EQUAL(0.5, bright2 / bright1, 0.05);
  CHECK(cam.grab(img.data(), 100, meta) == DevStatus::kError);  // buffer too small
}

TEST(SimSensors, MissingCameraIsNotOpen) {
  sim::Scenario sc = hover_scenario(0.0);
  sc.camera.present = false;
  sim::World w;
  init(w, sc, true);
  sim::SimCamera cam(w);
  std::vector<std::uint8_t> img(640 * 480);
  fsw::dev::CameraFrameMeta meta;
  w.advance_to(200000);
  CHECK(cam.grab(img.data(), img.size(), meta) == DevStatus::kNotOpen);
}

TEST_GROUP(SimDeterminism){};

namespace {
struct Trace {
  std::vector<double> v;
};
Trace run_trace(std::uint64_t seed) {
  sim::Scenario sc = hover_scenario(1.0);
  sc.seed = seed;
  sc.wind.gust_sigma_mps = 0.8;
  sc.pose.dropout_probability = 0.1;
  sim::World w;
  std::string err;
  w.init(sc, &err, false);
  Trace t;
  fsw::dev::PoseSample ps;
  fsw::dev::ImuSample imu[64];
  for (int ms = 1; ms <= 3000; ++ms) {
    // A command that depends on the (noisy) pose closes the loop through the sensors.
    if (w.poll_pose(ps) == DevStatus::kOk) {
      AttitudeCommand c = level(11.768 + 5.0 * (1.0 - ps.position_m[2]));
      c.roll_rad = static_cast<float>(0.1 * std::sin(ms * 0.003));
      w.command_attitude(c);
      t.v.push_back(ps.position_m[0]);
    }
    const std::size_t n = w.drain_imu(imu, 64);
    for (std::size_t i = 0; i < n; ++i) t.v.push_back(imu[i].specific_force_mps2[0]);
    w.advance_to(static_cast<std::uint64_t>(ms) * 1000);
  }
  const sim::VehicleState& s = w.truth();
  for (int i = 0; i < 3; ++i) {
    t.v.push_back(s.p_w[i]);
    t.v.push_back(s.v_w[i]);
  }
  t.v.push_back(s.q_wb.w());
  return t;
}
}  // namespace

TEST(SimDeterminism, SameSeedSameTrajectoryBitForBit) {
  const Trace a = run_trace(42), b = run_trace(42), c = run_trace(43);
  CHECK_EQUAL(a.v.size(), b.v.size());
  CHECK(std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(double)) == 0);
  CHECK(a.v.size() != c.v.size() || std::memcmp(a.v.data(), c.v.data(), a.v.size() * sizeof(double)) != 0);
}

TEST_GROUP(SimIngress){};

namespace {
// Flies level at the opening height toward the wall (+x) with lateral offset y_m where it
// crosses the wall plane (x = 3), on a line turned angle_rad from the wall's normal.
sim::PassageTruth fly_at_wall(double y_m, double angle_rad = 0.0) {
  sim::Scenario sc;
  CHECK(sim::load_scenario_file("tables/scenarios/ingress_60cm.toml", sc).ok);
  const double slope = std::tan(angle_rad);
  sc.vehicle.start_xy_m = {1.5, y_m + (1.5 - 3.0) * slope};
  sc.vehicle.start_height_m = 1.2 - sc.vehicle.gear_height_m;
  sc.vehicle.start_armed = true;
  sim::World w;
  std::string err;
  CHECK_TEXT(w.init(sc, &err, false), err.c_str());
  const sim::OpeningTruth o = w.opening_truth();
  CHECK(o.exists);
  DOUBLES_EQUAL(3.0, o.center_w.x(), 1e-12);
  DOUBLES_EQUAL(1.2, o.center_w.z(), 1e-12);
  DOUBLES_EQUAL(0.6, o.width_m, 1e-12);
  for (int ms = 1; ms <= 5000; ++ms) {
    const sim::VehicleState& s = w.truth();
    const double pitch = std::clamp(0.3 * (0.6 - s.v_w.x()), -0.2, 0.2);
    const double y_ref = y_m + (s.p_w.x() - 3.0) * slope, vy_ref = s.v_w.x() * slope;
    const double roll = std::clamp(-(0.5 * (y_ref - s.p_w.y()) + 0.8 * (vy_ref - s.v_w.y())), -0.1, 0.1);
    w.command_attitude(hold_altitude(w, 1.2, roll, pitch));
    w.advance_to(static_cast<std::uint64_t>(ms) * 1000);
  }
  return w.passage();
}
}  // namespace

TEST(SimIngress, ThroughTheOpeningWithClearance) {
  const sim::PassageTruth p = fly_at_wall(0.0);
  CHECK(p.crossed_target_wall);
  CHECK(p.crossed_through_opening);
  CHECK_EQUAL(0u, p.wall_collisions);
  // Centred: 30 cm to the edges minus the 25 cm body radius (a little less: tracking error).
  CHECK(p.min_opening_clearance_m > 0.02 && p.min_opening_clearance_m <= 0.05 + 1e-9);
}

TEST(SimIngress, AnAngledPassIsJudgedAgainstTheEdgeIn3D) {
  // 20 deg off the normal through the centre of the 60 cm opening: the body's least distance
  // to the jamb is 0.3 x cos(20 deg) = 0.282 m, 32 mm clear of the 0.25 m sphere. The
  // in-plane margin alone (the sphere's centre 0.25 m before the plane is already 91 mm
  // toward the jamb) would say -41 mm, a contact that does not happen.
  const sim::PassageTruth p = fly_at_wall(0.0, 20.0 * M_PI / 180.0);
  CHECK(p.crossed_through_opening);
  CHECK_EQUAL(0u, p.wall_collisions);
  CHECK(p.min_opening_clearance_m > 0.0);
  CHECK(p.min_opening_clearance_m <= 0.3 * std::cos(20.0 * M_PI / 180.0) - 0.25 + 0.003);
}

TEST(SimIngress, OffsetHitsTheWall) {
  const sim::PassageTruth p = fly_at_wall(0.5);
  CHECK(p.wall_collisions >= 1);
  CHECK(p.first_collision_us != sim::kNever);
  CHECK_FALSE(p.crossed_through_opening);
  CHECK(p.min_opening_clearance_m < 0.0);
}

TEST_GROUP(SimWind){};

TEST(SimWind, MeanWindPushesAndGustsAreSeeded) {
  sim::Scenario sc = hover_scenario(2.0);
  sc.wind.mean_mps = {2.0, 0.0, 0.0};
  sim::World w;
  init(w, sc);
  for (int ms = 1; ms <= 3000; ++ms) {
    w.command_attitude(hold_altitude(w, 2.0 + sc.vehicle.gear_height_m, 0.0, 0.0));
    w.advance_to(static_cast<std::uint64_t>(ms) * 1000);
  }
  // Drag 0.15 N/(m/s) toward the air's velocity: the level vehicle drifts downwind (+x).
  CHECK(w.truth().v_w.x() > 0.3);
  CHECK(std::fabs(w.truth().v_w.y()) < 0.05);
  sc.wind.mean_mps = {0.0, 0.0, 0.0};
  sc.wind.gust_sigma_mps = 1.0;
  sc.wind.gust_tau_s = 1.0;
  sim::World g;
  init(g, sc);
  double sum2 = 0;
  for (int ms = 1; ms <= 5000; ++ms) {
    g.advance_to(static_cast<std::uint64_t>(ms) * 1000);
    sum2 += g.wind_w().x() * g.wind_w().x();
  }
  const double rms = std::sqrt(sum2 / 5000);
  CHECK(rms > 0.2 && rms < 2.5);  // a 1 m/s-sigma process seen over 5 correlation times
}

TEST(SimIngress, WallWithoutOpeningHasNoOpeningTruth) {
  sim::Scenario sc;
  CHECK(sim::load_scenario_file("tables/scenarios/ingress_no_opening.toml", sc).ok);
  sim::World w;
  init(w, sc);
  const sim::OpeningTruth o = w.opening_truth();
  CHECK_FALSE(o.exists);
  DOUBLES_EQUAL(-1.0, o.normal_w.x(), 1e-12);  // the wall faces the start point (-x)
}

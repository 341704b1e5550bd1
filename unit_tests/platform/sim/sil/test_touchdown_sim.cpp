// The touchdown detector and the position controller (pure logic, no bus) flown against the
// simulated world's physics and accelerometer: armed for the whole flight through strong
// gusts, heavy vibration and hard manoeuvres it must never fire; on contact it must fire
// within 100 ms. This is the detector's test on the sim's sensor, not on synthetic traces.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "position_controller.hpp"
#include "scenario.hpp"
#include "touchdown_detector.hpp"
#include "world.hpp"

namespace {
struct Flight {
  sim::World world;
  control::PositionController pid;
  touchdown::TouchdownDetector det;
  fsw::dev::ImuSample imu[256];
  std::uint64_t t_us = 0;
  bool fired = false;
  std::uint64_t fire_us = 0;

  bool init(double gust_sigma, double vibration, std::uint64_t seed) {
    sim::Scenario sc;
    if (!sim::load_scenario_file("tables/scenarios/landing_a.toml", sc).ok) return false;
    sc.seed = seed;
    sc.wind.mean_mps = {0.8, -0.5, 0.0};
    sc.wind.gust_sigma_mps = gust_sigma;
    sc.wind.gust_tau_s = 0.5;
    sc.imu.vibration_mps2 = vibration;
    std::string err;
    if (!world.init(sc, &err, false)) return false;
    world.arm();
    return true;
  }
  control::ControlInput state() const {
    control::ControlInput in;
    in.time_us = t_us;
    const sim::VehicleState& v = world.truth();
    for (int i = 0; i < 3; ++i) {
      in.position_m[i] = v.p_w[i];
      in.velocity_mps[i] = v.v_w[i];
    }
    const Eigen::Vector3d x = v.q_wb * Eigen::Vector3d::UnitX();
    in.yaw_rad = std::atan2(x.y(), x.x());
    return in;
  }
  // Flies to sp for seconds at 100 Hz control, detector fed every 5 ms.
  void fly(const control::Setpoint& sp, double seconds) {
    const int n = static_cast<int>(seconds * 200);
    for (int k = 0; k < n && world.armed(); ++k) {
      t_us += 5000;
      world.advance_to(t_us);
      if (k % 2 == 0) world.command_attitude(pid.step(state(), sp, 0.01));
      const std::size_t m = world.drain_imu(imu, 256);
      for (std::size_t i = 0; i < m && !fired; ++i) {
        if (det.feed(imu[i])) {
          fired = true;
          fire_us = imu[i].time_us;
          world.cut();
        }
      }
    }
  }
};
}  // namespace

TEST_GROUP(TouchdownOnSim) {};

TEST(TouchdownOnSim, ArmedThroughGustsVibrationAndManoeuvresNeverFiresThenDetectsContact) {
  Flight f;
  CHECK(f.init(1.2, 3.0, 7));
  control::Setpoint sp;
  sp.position_m[2] = 1.5;
  f.pid.reset(f.state());
  f.fly(sp, 4.0);  // climb out (detector not yet armed: on the ground at start)
  f.det.arm();
  // Hard manoeuvres: 2 m dashes at the slew limit, climbs and drops, in 1.2 m/s gusts.
  const double pts[6][3] = {{2, 0, 1.5}, {2, 2, 2.2}, {0, 2, 0.8}, {0, 0, 1.8}, {1, 1, 0.6}, {1, 1, 1.2}};
  for (const auto& p : pts) {
    for (int i = 0; i < 3; ++i) sp.position_m[i] = p[i];
    f.fly(sp, 5.0);
    CHECK_FALSE(f.fired);
  }
  CHECK(f.det.status().samples > 25000);  // ~30 s of 1 kHz samples were really checked
  // Final drop onto the floor as the autonomy commands it: fast setpoint below the ground.
  sp.position_m[2] = -0.4;
  sp.max_speed_z_mps = 1.2;
  f.fly(sp, 5.0);
  CHECK(f.fired);
  const std::uint64_t contact = f.world.first_touchdown_us();
  CHECK(contact != sim::kNever);
  CHECK(f.fire_us >= contact);
  CHECK(f.fire_us - contact <= 100000);
}

// TouchdownDetector on synthetic accelerometer traces: fires fast on contact, never in flight.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdint>

#include "touchdown_detector.hpp"

using touchdown::DetectorConfig;
using touchdown::TouchdownDetector;

namespace {
constexpr double kG = 9.80665;

// Deterministic noise (LCG -> uniform -> sum of 4 ~ normal-ish), identical on every platform.
struct Noise {
  std::uint64_t s = 12345;
  double uni() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  }
  double gauss(double sigma) { return sigma * (uni() + uni() + uni() + uni() - 2.0) * 1.7320508; }
};

// Vertical specific force of a vehicle: thrust/m through a motor lag, plus contact reaction
// from a spring-damper leg, plus vibration and noise. Integrates the vertical motion at 5 kHz
// and samples at rate_hz, so contact dynamics are physical rather than drawn by hand.
struct Trace {
  double rate_hz = 500;
  double mass_kg = 1.2;
  double motor_tau_s = 0.03;
  double k_npm = 6000, c_nspm = 40;  // leg stiffness / damping
  double ground_z_m = -1e9;          // no ground unless set
  double vib_amp_mps2 = 0, vib_hz = 130, noise_sigma = 0.3;
  double z = 1.0, vz = 0, thrust = 1.2 * kG;
  double t = 0;
  double first_contact_s = -1;
  Noise nz;

  // Advance one sample period with commanded thrust and external vertical force (gust).
  fsw::dev::ImuSample next(double thrust_cmd_n, double gust_n = 0) {
    const int sub = static_cast<int>(5000 / rate_hz);
    const double h = 1.0 / (rate_hz * sub);
    double fz = 0;
    for (int i = 0; i < sub; ++i) {
      thrust += (thrust_cmd_n - thrust) * h / motor_tau_s;
      double contact = 0;
      const double pen = ground_z_m - z;
      if (pen > 0) {
        if (first_contact_s < 0) first_contact_s = t;
        contact = k_npm * pen - c_nspm * vz;
        if (contact < 0) contact = 0;
      }
      const double az = (thrust + contact + gust_n) / mass_kg - kG;
      vz += az * h;
      z += vz * h;
      t += h;
      fz = az + kG;  // accelerometer reads specific force (non-gravitational)
    }
    fsw::dev::ImuSample s;
    s.time_us = static_cast<std::uint64_t>(std::llround(t * 1e6));
    s.specific_force_mps2[2] =
        static_cast<float>(fz + vib_amp_mps2 * std::sin(2 * M_PI * vib_hz * t) + nz.gauss(noise_sigma));
    return s;
  }
};

// Runs a final drop from 0.25 m above the ground at min thrust, returns detect latency (s)
// or -1 if it never fired in 2 s.
double drop_latency(TouchdownDetector& det, Trace& tr, double thrust_n, double descent_mps) {
  tr.ground_z_m = 0.0;
  tr.z = 0.25;
  tr.vz = -descent_mps;
  tr.thrust = tr.mass_kg * kG;
  det.arm();
  for (int k = 0; k < static_cast<int>(2.0 * tr.rate_hz); ++k) {
    const auto s = tr.next(thrust_n);
    if (det.feed(s)) return s.time_us * 1e-6 - tr.first_contact_s;
  }
  return -1;
}
}  // namespace

TEST_GROUP(Touchdown) {
  TouchdownDetector det;
  Trace tr;
};

TEST(Touchdown, DefaultConfigValidAndBadRejected) {
  CHECK(TouchdownDetector::config_valid(DetectorConfig{}));
  DetectorConfig bad;
  bad.jerk_window = 0;
  CHECK_FALSE(TouchdownDetector::config_valid(bad));
  bad = DetectorConfig{};
  bad.impulse_mps2 = -1;
  CHECK_FALSE(TouchdownDetector::config_valid(bad));
}

TEST(Touchdown, FastDropContactDetectedWithin100ms) {
  tr.vib_amp_mps2 = 2.0;
  const double lat = drop_latency(det, tr, 1.0, 0.3);
  CHECK(lat >= 0.0);
  CHECK(lat < 0.1);
}

TEST(Touchdown, SoftContactAtHoverThrustDetected) {
  // "Land here": slow descent with thrust near hover, so no free-fall drop before contact.
  const double lat = drop_latency(det, tr, 1.2 * kG * 0.97, 0.3);
  CHECK(lat >= 0.0);
  CHECK(lat < 0.1);
}

TEST(Touchdown, DetectedAt200HzToo) {
  tr.rate_hz = 200;
  const double lat = drop_latency(det, tr, 1.0, 0.5);
  CHECK(lat >= 0.0);
  CHECK(lat < 0.1);
}

TEST(Touchdown, NotArmedNeverFires) {
  tr.ground_z_m = 0.0;
  tr.z = 0.2;
  tr.vz = -0.5;
  for (int k = 0; k < 1000; ++k) CHECK_FALSE(det.feed(tr.next(1.0)));
  CHECK_FALSE(det.status().fired);
}

TEST(Touchdown, HeavyVibrationInFlightNeverFires) {
  tr.vib_amp_mps2 = 4.0;
  tr.noise_sigma = 1.0;
  det.arm();
  for (int k = 0; k < 5000; ++k) CHECK_FALSE(det.feed(tr.next(1.2 * kG)));  // 10 s hover
}

TEST(Touchdown, SingleAndDoubleSampleSpikesNeverFire) {
  det.arm();
  for (int k = 0; k < 3000; ++k) {
    auto s = tr.next(1.2 * kG);
    if (k % 97 == 50) s.specific_force_mps2[2] += 80.0f;                      // single spike
    if (k % 151 == 70 || k % 151 == 71) s.specific_force_mps2[2] += 60.0f;  // two in a row
    CHECK_FALSE(det.feed(s));
  }
}

TEST(Touchdown, StrongGustsNeverFire) {
  det.arm();
  Noise n;
  tr.vib_amp_mps2 = 2.0;
  double gust_target = 0, gust = 0;
  for (int k = 0; k < 5000; ++k) {
    // Gust force steps of up to +-6 N (5 m/s^2 on 1.2 kg) every 0.4 s. A gust front takes
    // tens of ms to sweep over a 0.5 m airframe: first-order rise with a 40 ms time constant.
    if (k % 200 == 0) gust_target = (n.uni() * 2 - 1) * 6.0;
    gust += (gust_target - gust) * (1.0 / 500) / 0.04;
    CHECK_FALSE(det.feed(tr.next(1.2 * kG, gust)));
  }
}

TEST(Touchdown, HardManoeuvreFullThrustStepNeverFires) {
  // Thrust min -> max and back through the motor lag: the steepest rise thrust can make.
  det.arm();
  for (int cycle = 0; cycle < 5; ++cycle) {
    for (int k = 0; k < 250; ++k) CHECK_FALSE(det.feed(tr.next(1.0)));
    for (int k = 0; k < 250; ++k) CHECK_FALSE(det.feed(tr.next(24.0)));
  }
}

TEST(Touchdown, GapInSamplesRestartsFilters) {
  det.arm();
  for (int k = 0; k < 100; ++k) det.feed(tr.next(1.2 * kG));
  fsw::dev::ImuSample late = tr.next(1.2 * kG);
  late.time_us += 100000;  // 100 ms gap
  CHECK_FALSE(det.feed(late));
  CHECK_EQUAL(1u, det.status().gaps);
}

TEST(Touchdown, FiredLatchesUntilRearmed) {
  CHECK(drop_latency(det, tr, 1.0, 0.5) >= 0);
  CHECK(det.status().fired);
  CHECK_FALSE(det.feed(tr.next(1.0)));  // latched: no second edge
  det.disarm();
  CHECK_FALSE(det.status().fired);
}

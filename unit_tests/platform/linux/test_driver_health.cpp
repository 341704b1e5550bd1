// The "drivers" health monitor behind DRIVERS.HK: what the ground sees of the real drivers
// (CAN state, pose-link loss/staleness, arm refusals), driven by a manual clock and loopback.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "wait_until.hpp"
#include "driver_health.hpp"
#include "driver_set.hpp"
#include "plat/udp_socket.hpp"

using namespace plat;
using fsw::dev::DevStatus;

namespace {
std::string write_table(const std::string& body) {
  char t[] = "/tmp/drv_health_ut_XXXXXX";
  const int fd = mkstemp(t);
  CHECK(fd >= 0);
  close(fd);
  std::ofstream(t) << body;
  return t;
}
}  // namespace

TEST_GROUP(DriverHealth) {};

TEST(DriverHealth, FlightWithoutHardwareReportsArmRefusalAndDeadBus) {
  const std::string t = write_table(
      "pose_port = 0\npose_stale_after_us = 50000\ncan_transport = \"socketcan\"\ncan_interface = \"can0\"\n"
      "can_silent_timeout_us = 50000\ngpio = \"libgpiod\"\ngpio_chip = \"/dev/gpiochip-none\"\n"
      "kill_line_offset = 17\ncamera_device = \"/dev/video-none\"\n");
  DriverConfig c;
  std::string err;
  CHECK_TEXT(load_driver_config(t.c_str(), c, err), err.c_str());
  unlink(t.c_str());
  ManualClock clock;
  DriverSet d(clock, DriverProfile::kFlight);
  CHECK(d.open(c));
  DriverHealthMonitor mon(DriverHealthSources{d.can_bus(), d.pose(), d.motor()});
  CHECK(mon.any_present());
  CHECK(d.devices().motor->arm() == DevStatus::kNotOpen);
  DriverHealthMonitor::Changes ch = mon.poll_changes();
  CHECK_EQUAL(1u, ch.new_arm_refusals);
  CHECK(ch.refusal == ArmRefusal::kKillLineNotOpen);
  CHECK(ch.can_state_changed);  // no CAN on this kernel: never ok
  CHECK(ch.can_to != CanBusState::kOk);
  CHECK_EQUAL(0u, mon.poll_changes().new_arm_refusals);  // reported once
  DriversHkPacket hk{};
  mon.fill(hk);
  CHECK_EQUAL(7, hk.present);
  CHECK_EQUAL(static_cast<int>(d.can_bus()->state()), hk.can_state);
  CHECK_EQUAL(1u, hk.motor_arm_refused);
  CHECK_EQUAL(static_cast<int>(ArmRefusal::kKillLineNotOpen), hk.motor_last_refusal);
  CHECK_EQUAL(0, hk.motor_armed);
}

TEST(DriverHealth, BenchPoseStaleEpisodeAndLossAreCountedOnce) {
  const std::string t = write_table(
      "pose_port = 0\npose_stale_after_us = 50000\ncan_transport = \"udp\"\ncan_fsw_port = 0\n"
      "can_bench_port = 47998\ncan_silent_timeout_us = 50000\ncamera_port = 0\ngpio = \"sim\"\n");
  DriverConfig c;
  std::string err;
  CHECK_TEXT(load_driver_config(t.c_str(), c, err), err.c_str());
  unlink(t.c_str());
  ManualClock clock;
  DriverSet d(clock, DriverProfile::kBench);
  CHECK(d.open(c));
  DriverHealthMonitor mon(DriverHealthSources{d.can_bus(), d.pose(), d.motor()});
  UdpSocket tx;
  CHECK(tx.open(Endpoint::loopback(0)) == NetStatus::kOk);
  std::uint8_t buf[kPosePacketBytes];
  const std::uint32_t frames[] = {1, 2, 5};  // 3 and 4 lost
  fsw::dev::PoseSample p{};
  for (std::uint32_t f : frames) {
    PosePacket pk;
    pk.frame_number = f;
    pk.source_time_us = 1000 + f * 10000;
    pk.position_m[2] = 1.0;
    encode_pose_packet(pk, buf);
    CHECK(tx.send_to(Endpoint::loopback(d.pose()->local_port()), buf, sizeof buf) == NetStatus::kOk);
    clock.advance(10000);
    DevStatus st = DevStatus::kNoData;
    // Loopback is usually immediate, but a loaded machine can defer delivery: wait, bounded.
    (void)test_support::wait_until([&] { return (st = d.pose()->poll(p)) != DevStatus::kNoData; });
    CHECK(st == DevStatus::kOk);
  }
  CHECK_EQUAL(0u, mon.poll_changes().new_stale_episodes);
  clock.advance(200000);  // no pose for 200 ms > 50 ms
  CHECK(d.pose()->poll(p) == DevStatus::kStale);
  CHECK(d.pose()->poll(p) == DevStatus::kStale);
  CHECK_EQUAL(1u, mon.poll_changes().new_stale_episodes);
  CHECK_EQUAL(0u, mon.poll_changes().new_stale_episodes);
  DriversHkPacket hk{};
  mon.fill(hk);
  CHECK_EQUAL(3u, hk.pose_accepted);
  CHECK_EQUAL(2u, hk.pose_lost);
  CHECK_EQUAL(1u, hk.pose_stale_events);
  // Reset-counters: the drivers' counts restart and the monitor does not see a negative jump.
  d.pose()->reset_counters();
  mon.rebase();
  CHECK_EQUAL(0u, mon.poll_changes().new_stale_episodes);
}

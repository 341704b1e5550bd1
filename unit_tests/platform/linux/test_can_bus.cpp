// Drives plat::CanBus through a socketpair carrying struct can_frame: the same read()/write()
// path the PF_CAN raw socket uses on the board.
#include <CppUTest/TestHarness.h>

#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <cstring>

#include "wait_until.hpp"
#include "plat/can_bus.hpp"
#include "plat/quadfsw_can.hpp"

using namespace plat;
using fsw::dev::DevStatus;

namespace {
can_frame accel_frame(float x, float y, float z, std::uint8_t counter) {
  can_frame f{};
  f.can_id = can::kIdImuAccel;
  f.can_dlc = 8;
  const can::Signal* s = can::kMsgImuAccel.signals;
  can::encode(f.data, s[can::sig::kAccelX], x);
  can::encode(f.data, s[can::sig::kAccelY], y);
  can::encode(f.data, s[can::sig::kAccelZ], z);
  can::put_raw(f.data, s[can::sig::kImuCounter], counter);
  return f;
}
can_frame gyro_frame(float x, float y, float z, std::uint8_t counter) {
  can_frame f{};
  f.can_id = can::kIdImuGyro;
  f.can_dlc = 8;
  const can::Signal* s = can::kMsgImuGyro.signals;
  can::encode(f.data, s[can::sig::kGyroX], x);
  can::encode(f.data, s[can::sig::kGyroY], y);
  can::encode(f.data, s[can::sig::kGyroZ], z);
  can::put_raw(f.data, s[can::sig::kGyroCounter], counter);
  return f;
}
}  // namespace

TEST_GROUP(CanBus) {
  int peer = -1;
  FdCanChannel ch;
  ManualClock clock;
  CanBus* bus = nullptr;
  void setup() override {
    int sv[2];
    CHECK_EQUAL(0, socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv));
    CHECK(ch.adopt_fd(sv[0]) == CanIo::kOk);
    peer = sv[1];
    clock.set(1000000);
    bus = new CanBus(ch, clock, CanBusConfig{50000, 64});
  }
  void teardown() override {
    delete bus;
    if (peer >= 0) close(peer);
  }
  void inject(const can_frame& f) { CHECK_EQUAL((ssize_t)sizeof f, write(peer, &f, sizeof f)); }
  bool take(can_frame& f) { return read(peer, &f, sizeof f) == (ssize_t)sizeof f; }
};

TEST(CanBus, GyroThenAccelMakesOneSampleWithScaledValues) {
  inject(gyro_frame(0.1f, -0.2f, 0.3f, 7));
  inject(accel_frame(0.5f, -1.25f, 9.81f, 7));
  fsw::dev::ImuSample s[4];
  CHECK_EQUAL(1u, bus->drain(s, 4));
  DOUBLES_EQUAL(0.5, s[0].specific_force_mps2[0], 0.001);
  DOUBLES_EQUAL(-1.25, s[0].specific_force_mps2[1], 0.001);
  DOUBLES_EQUAL(9.81, s[0].specific_force_mps2[2], 0.001);
  CHECK(s[0].has_gyro);
  DOUBLES_EQUAL(-0.2, s[0].angular_rate_radps[1], 0.0005);
  CHECK_EQUAL(1000000u, s[0].time_us);
  CHECK(bus->state() == CanBusState::kOk);
}

TEST(CanBus, AccelWithoutMatchingGyroHasNoGyro) {
  inject(gyro_frame(1, 1, 1, 3));
  inject(accel_frame(0, 0, 9.8f, 4));
  fsw::dev::ImuSample s[2];
  CHECK_EQUAL(1u, bus->drain(s, 2));
  CHECK_FALSE(s[0].has_gyro);
}

TEST(CanBus, CounterGapsAreCountedAsLostFrames) {
  inject(accel_frame(0, 0, 9.8f, 250));
  inject(accel_frame(0, 0, 9.8f, 251));
  inject(accel_frame(0, 0, 9.8f, 255));  // 252..254 lost
  inject(accel_frame(0, 0, 9.8f, 0));    // wrap is not a gap
  fsw::dev::ImuSample s[8];
  CHECK_EQUAL(4u, bus->drain(s, 8));
  CHECK_EQUAL(3u, bus->counters().imu_seq_gaps);
  CHECK_EQUAL(3u, bus->dropped_count());
}

TEST(CanBus, SamplesBeyondCapacityAreDroppedAndCounted) {
  for (std::uint8_t i = 0; i < 5; ++i) inject(accel_frame(0, 0, i, i));
  fsw::dev::ImuSample s[2];
  CHECK_EQUAL(2u, bus->drain(s, 2));
  DOUBLES_EQUAL(0.0, s[0].specific_force_mps2[2], 1e-3);  // oldest first
  CHECK_EQUAL(3u, bus->counters().imu_overflow_drops);
  CHECK_EQUAL(0u, bus->drain(s, 2));
}

TEST(CanBus, SilentBusIsDetectedAndCountedOnce) {
  bus->service();
  CHECK(bus->state() == CanBusState::kSilent);  // never heard the IMU
  inject(accel_frame(0, 0, 9.8f, 1));
  bus->service();
  CHECK(bus->state() == CanBusState::kOk);
  clock.advance(40000);
  bus->service();
  CHECK(bus->state() == CanBusState::kOk);
  clock.advance(20000);
  bus->service();
  CHECK(bus->state() == CanBusState::kSilent);
  bus->service();
  CHECK_EQUAL(1u, bus->counters().silent_events);
}

TEST(CanBus, BusOffErrorFrameBlocksCommandsButNotKill) {
  inject(accel_frame(0, 0, 9.8f, 1));
  can_frame err{};
  err.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  err.can_dlc = CAN_ERR_DLC;
  inject(err);
  bus->service();
  CHECK(bus->state() == CanBusState::kBusOff);
  CHECK_EQUAL(1u, bus->counters().bus_off_events);
  CHECK_EQUAL(1u, bus->counters().error_frames);
  fsw::dev::AttitudeCommand cmd{};
  CHECK(bus->send(cmd) == DevStatus::kError);
  // Kill still goes to the wire; the status says the bus is unhealthy.
  CHECK(bus->esc_kill() == DevStatus::kError);
  can_frame out{};
  CHECK(take(out));
  CHECK_EQUAL(can::kIdEscKill, out.can_id);
  CHECK_EQUAL(can::kKillMagic, out.data[0]);
  // Restart clears bus-off.
  can_frame rst{};
  rst.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  rst.can_dlc = CAN_ERR_DLC;
  inject(rst);
  inject(accel_frame(0, 0, 9.8f, 2));
  bus->service();
  CHECK(bus->state() == CanBusState::kOk);
}

TEST(CanBus, ErrorPassiveIsReported) {
  inject(accel_frame(0, 0, 9.8f, 1));
  can_frame err{};
  err.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  err.can_dlc = CAN_ERR_DLC;
  err.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  inject(err);
  bus->service();
  CHECK(bus->state() == CanBusState::kErrorPassive);
  CHECK_EQUAL(1u, bus->counters().error_passive_events);
}

TEST(CanBus, AttitudeCommandEncodesPerDbcAndCountsSaturation) {
  fsw::dev::AttitudeCommand cmd{};
  cmd.roll_rad = 0.1f;
  cmd.pitch_rad = -0.05f;
  cmd.yaw_rate_mode = true;
  cmd.yaw_rate_radps = 0.5f;
  cmd.collective_thrust_n = 14.7f;
  CHECK(bus->send(cmd) == DevStatus::kOk);
  can_frame out{};
  CHECK(take(out));
  CHECK_EQUAL(can::kIdAttCmd, out.can_id);
  CHECK_EQUAL(8, out.can_dlc);
  const can::Signal* s = can::kMsgAttCmd.signals;
  DOUBLES_EQUAL(0.1, can::decode(out.data, s[can::sig::kRoll]), 1e-4);
  DOUBLES_EQUAL(-0.05, can::decode(out.data, s[can::sig::kPitch]), 1e-4);
  DOUBLES_EQUAL(0.5, can::decode(out.data, s[can::sig::kYaw]), 1e-4);
  DOUBLES_EQUAL(14.7, can::decode(out.data, s[can::sig::kThrust]), 0.025);
  CHECK_EQUAL(1u, can::get_raw(out.data, s[can::sig::kYawRateMode]));
  // Raw layout check: roll 0.1 rad = 1000 counts little-endian in bytes 0..1.
  CHECK_EQUAL(0xE8, out.data[0]);
  CHECK_EQUAL(0x03, out.data[1]);
  CHECK_EQUAL(0u, bus->counters().saturated_commands);
  cmd.collective_thrust_n = 500.0f;  // beyond the 204.75 N field
  cmd.roll_rad = NAN;
  CHECK(bus->send(cmd) == DevStatus::kOk);
  CHECK(take(out));
  DOUBLES_EQUAL(204.75, can::decode(out.data, s[can::sig::kThrust]), 1e-6);
  DOUBLES_EQUAL(0.0, can::decode(out.data, s[can::sig::kRoll]), 1e-6);
  CHECK_EQUAL(1u, bus->counters().saturated_commands);
}

TEST(CanBus, WrongDlcAndUnknownIdsAreCountedNotUsed) {
  can_frame f = accel_frame(0, 0, 9.8f, 1);
  f.can_dlc = 6;
  inject(f);
  can_frame u{};
  u.can_id = 0x555;
  u.can_dlc = 1;
  inject(u);
  fsw::dev::ImuSample s[2];
  CHECK_EQUAL(0u, bus->drain(s, 2));
  CHECK_EQUAL(1u, bus->counters().rx_bad_frames);
  CHECK_EQUAL(1u, bus->counters().rx_unknown_id);
}

TEST(CanBus, ShortWriteOnTheWireIsABadFrame) {
  const char junk[5] = {1, 2, 3, 4, 5};
  CHECK_EQUAL(5, write(peer, junk, sizeof junk));
  bus->service();
  CHECK_EQUAL(1u, bus->counters().rx_bad_frames);
}

TEST(CanBus, PeerGoneIsChannelDown) {
  close(peer);
  peer = -1;
  bus->service();
  CHECK(bus->state() == CanBusState::kChannelDown);
  fsw::dev::AttitudeCommand cmd{};
  CHECK(bus->send(cmd) == DevStatus::kError);
}

TEST(CanBus, EscStatusIsDecoded) {
  can_frame f{};
  f.can_id = can::kIdEscStatus;
  f.can_dlc = 4;
  can::put_raw(f.data, can::kMsgEscStatus.signals[can::sig::kEscArmed], 1);
  can::encode(f.data, can::kMsgEscStatus.signals[can::sig::kEscBusVoltage], 16.8);
  inject(f);
  bus->service();
  CHECK(bus->esc_status().valid);
  CHECK(bus->esc_status().armed);
  CHECK_FALSE(bus->esc_status().fault);
  DOUBLES_EQUAL(16.8, bus->esc_status().bus_voltage_v, 0.01);
}

TEST_GROUP(CanChannels) {};

TEST(CanChannels, SocketCanOpenFailsCleanlyWithoutTheInterface) {
  FdCanChannel c;
  CHECK(c.open_socketcan("nocan9") != CanIo::kOk);
  CHECK_FALSE(c.is_open());
  can_frame f{};
  CHECK(c.read(f) == CanIo::kNotOpen);
}

TEST(CanChannels, UdpEncapsulationRoundTripsAndRejectsStrangers) {
  UdpCanChannel a, b;
  CHECK(a.open(Endpoint::loopback(0), Endpoint::loopback(0)) == CanIo::kOk);
  CHECK(b.open(Endpoint::loopback(0), Endpoint::loopback(a.local_port())) == CanIo::kOk);
  UdpCanChannel a2;
  CHECK(a2.open(Endpoint::loopback(0), Endpoint::loopback(b.local_port())) == CanIo::kOk);
  // a was opened before b's port was known: reopen with the right peer.
  CHECK(a.open(Endpoint::loopback(a.local_port()), Endpoint::loopback(b.local_port())) == CanIo::kOk);
  can_frame f = accel_frame(1, 2, 3, 9);
  CHECK(b.write(f) == CanIo::kOk);
  can_frame g{};
  CHECK_TRUE(test_support::wait_until([&] { return a.read(g) != CanIo::kNoFrame; }));
  CHECK_EQUAL(f.can_id, g.can_id);
  CHECK_EQUAL(0, std::memcmp(f.data, g.data, 8));
  // a2 is not b's configured peer.
  CHECK(a2.write(f) == CanIo::kOk);
  CanIo r = CanIo::kNoFrame;
  (void)test_support::wait_until([&] { return (r = b.read(g)) != CanIo::kNoFrame; });
  CHECK(r == CanIo::kBadFrame);
  CHECK_EQUAL(1u, b.foreign_sender_drops());
}

TEST(CanChannels, SignalPackingHandlesOddBitFields) {
  std::uint8_t d[8] = {};
  const can::Signal s{"t", 61, 3, false, 1, 0, 0, 7};
  can::put_raw(d, s, 5);
  CHECK_EQUAL(0xA0, d[7]);
  CHECK_EQUAL(5u, can::get_raw(d, s));
  const can::Signal n{"n", 4, 12, true, 0.5, 0, -1024, 1023.5};
  can::encode(d, n, -3.5);
  DOUBLES_EQUAL(-3.5, can::decode(d, n), 1e-9);
  CHECK_EQUAL(5u, can::get_raw(d, s));  // neighbouring field untouched
}

namespace {
can_frame esc_status_frame(bool armed, bool fault) {
  can_frame f{};
  f.can_id = can::kIdEscStatus;
  f.can_dlc = 4;
  can::put_raw(f.data, can::kMsgEscStatus.signals[can::sig::kEscArmed], armed ? 1 : 0);
  can::put_raw(f.data, can::kMsgEscStatus.signals[can::sig::kEscFault], fault ? 1 : 0);
  can::encode(f.data, can::kMsgEscStatus.signals[can::sig::kEscBusVoltage], 16.8);
  return f;
}
}  // namespace

// The motor controllers' link: ESC_STATUS every 50 ms keeps it up; 250 ms without one (IMU
// still heard) is a silent ESC link, counted once, and attitude commands are refused (the
// inner loop behind it cannot be trusted), while the kill still goes out. A new status
// restores it.
TEST(CanBus, SilentEscLinkRefusesCommandsButNotTheKill) {
  fsw::dev::AttitudeCommand cmd{};
  CHECK(bus->send(cmd) == DevStatus::kOk);  // no ESC heard yet: not a loss (pre-flight gates it)
  for (int i = 0; i < 5; ++i) {
    inject(accel_frame(0, 0, 9.8f, static_cast<std::uint8_t>(i)));
    inject(esc_status_frame(true, false));
    bus->service();
    clock.advance(40000);
  }
  CHECK(bus->state() == CanBusState::kOk);
  CHECK(bus->send(cmd) == DevStatus::kOk);
  for (int i = 0; i < 7; ++i) {  // 280 ms of IMU only
    inject(accel_frame(0, 0, 9.8f, static_cast<std::uint8_t>(5 + i)));
    bus->service();
    clock.advance(40000);
  }
  CHECK(bus->state() == CanBusState::kEscSilent);
  CHECK(bus->esc_link_lost());
  CHECK(bus->send(cmd) == DevStatus::kError);
  CHECK(bus->send(cmd) == DevStatus::kError);
  CHECK_EQUAL(2u, bus->counters().commands_refused);
  CHECK_EQUAL(1u, bus->counters().esc_silent_events);
  const std::uint32_t tx = bus->counters().tx_frames;
  CHECK(bus->esc_kill() == DevStatus::kOk);
  CHECK_EQUAL(tx + 1, bus->counters().tx_frames);
  inject(accel_frame(0, 0, 9.8f, 12));
  inject(esc_status_frame(true, false));
  bus->service();
  CHECK(bus->state() == CanBusState::kOk);
  CHECK(bus->send(cmd) == DevStatus::kOk);
  CHECK_EQUAL(1u, bus->counters().esc_silent_events);
}

// A motor controller fault frame: the state says so, the fault is counted once per rising
// edge and commands are refused until the ESCs report no fault.
TEST(CanBus, EscFaultFrameRefusesCommandsUntilCleared) {
  fsw::dev::AttitudeCommand cmd{};
  inject(accel_frame(0, 0, 9.8f, 1));
  inject(esc_status_frame(true, true));
  inject(esc_status_frame(true, true));
  bus->service();
  CHECK(bus->state() == CanBusState::kEscFault);
  STRCMP_EQUAL("esc_fault", to_string(bus->state()));
  CHECK_EQUAL(1u, bus->counters().esc_fault_events);
  CHECK(bus->send(cmd) == DevStatus::kError);
  CHECK(bus->esc_kill() == DevStatus::kOk);
  inject(accel_frame(0, 0, 9.8f, 2));
  inject(esc_status_frame(true, false));
  bus->service();
  CHECK(bus->state() == CanBusState::kOk);
  CHECK(bus->send(cmd) == DevStatus::kOk);
  CHECK_EQUAL(1u, bus->counters().commands_refused);
}

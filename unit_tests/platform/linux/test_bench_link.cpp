// The bench's links end to end over loopback: what bench_sim sends, the flight drivers read,
// and the other way round.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstring>
#include <vector>

#include "plat/bench_can.hpp"
#include "plat/camera_udp.hpp"
#include "plat/can_bus.hpp"
#include "fsw/byte_order.hpp"
#include "plat/quadfsw_can.hpp"
#include "wait_until.hpp"

using namespace plat;
using fsw::dev::DevStatus;

TEST_GROUP(BenchCan) {
  UdpCanChannel fsw_side;
  UdpCanChannel bench_side;
  ManualClock clock;
  void setup() override {
    CHECK(fsw_side.open(Endpoint::loopback(0), Endpoint::loopback(0)) == CanIo::kOk);
    CHECK(bench_side.open(Endpoint::loopback(0), Endpoint::loopback(fsw_side.local_port())) == CanIo::kOk);
    CHECK(fsw_side.open(Endpoint::loopback(fsw_side.local_port()), Endpoint::loopback(bench_side.local_port())) == CanIo::kOk);
  }
};

TEST(BenchCan, ImuFromBenchReachesTheFlightCanBusAndCommandsComeBack) {
  CanBus bus(fsw_side, clock);
  fsw::dev::ImuSample s{};
  s.specific_force_mps2[2] = 9.81f;
  s.angular_rate_radps[0] = 0.25f;
  s.has_gyro = true;
  for (std::uint8_t c = 0; c < 5; ++c) {
    can_frame fr[2];
    const int n = can::make_imu_frames(s, c, fr);
    CHECK_EQUAL(2, n);
    for (int i = 0; i < n; ++i) CHECK(bench_side.write(fr[i]) == CanIo::kOk);
  }
  CHECK(bench_side.write(can::make_esc_status(true, false, 1, 16.0)) == CanIo::kOk);
  fsw::dev::ImuSample out[8];
  std::size_t got = 0;
  // Loopback delivery may be deferred on a loaded machine: wait for the frames, bounded.
  (void)test_support::wait_until([&] {
    got += bus.drain(out + got, 8 - got);
    return got >= 5;
  });
  CHECK_EQUAL(5u, got);
  DOUBLES_EQUAL(9.81, out[4].specific_force_mps2[2], 0.002);
  CHECK(out[4].has_gyro);
  DOUBLES_EQUAL(0.25, out[4].angular_rate_radps[0], 0.001);
  CHECK_EQUAL(0u, bus.dropped_count());
  (void)test_support::wait_until([&] {
    bus.service();
    return bus.esc_status().valid;
  });
  CHECK(bus.esc_status().armed);

  fsw::dev::AttitudeCommand cmd{};
  cmd.pitch_rad = 0.2f;
  cmd.collective_thrust_n = 12.5f;
  CHECK(bus.send(cmd) == DevStatus::kOk);
  CHECK(bus.esc_kill() == DevStatus::kOk);
  can_frame f{};
  fsw::dev::AttitudeCommand rx{};
  bool saw_cmd = false, saw_kill = false;
  fsw::dev::AttitudeCommand seen_cmd{};
  (void)test_support::wait_until([&] {
    while (bench_side.read(f) == CanIo::kOk) {
      const can::FswFrame k = can::decode_fsw_frame(f, rx);
      if (k == can::FswFrame::kAttCmd) {
        saw_cmd = true;
        seen_cmd = rx;
      }
      if (k == can::FswFrame::kEscKill) saw_kill = true;
    }
    return saw_cmd && saw_kill;
  });
  DOUBLES_EQUAL(0.2, seen_cmd.pitch_rad, 1e-4);
  DOUBLES_EQUAL(12.5, seen_cmd.collective_thrust_n, 0.05);
  CHECK(saw_cmd);
  CHECK(saw_kill);
}

TEST(BenchCan, KillWithWrongMagicIsMalformed) {
  can_frame f{};
  f.can_id = can::kIdEscKill;
  f.can_dlc = 2;
  f.data[0] = 0x00;
  fsw::dev::AttitudeCommand c{};
  CHECK(can::decode_fsw_frame(f, c) == can::FswFrame::kMalformed);
}

TEST_GROUP(CameraUdp) {
  ManualClock clock;
};

TEST(CameraUdp, FramesAreReassembledAndIncompleteOnesDropped) {
  UdpCameraConfig cfg;
  cfg.width = 64;
  cfg.height = 48;  // 3072 bytes = 3 chunks
  UdpCameraSource src(clock, cfg);
  CHECK(src.open() == NetStatus::kOk);
  UdpCameraSender tx;
  CHECK(tx.open(Endpoint::loopback(0), Endpoint::loopback(src.local_port())) == NetStatus::kOk);
  std::vector<std::uint8_t> img(64 * 48);
  for (std::size_t i = 0; i < img.size(); ++i) img[i] = static_cast<std::uint8_t>(i * 7);
  fsw::dev::CameraFrameMeta meta{};
  meta.sequence = 1;
  meta.exposure_mid_us = 1000;
  meta.exposure_us = 500;
  clock.set(5000);
  CHECK(tx.send_frame(img.data(), 64, 48, meta, 1200) == NetStatus::kOk);
  std::vector<std::uint8_t> out(64 * 48);
  fsw::dev::CameraFrameMeta m{};
  DevStatus st = DevStatus::kNoData;
  (void)test_support::wait_until([&] {
    st = src.grab(out.data(), out.size(), m);
    return st != DevStatus::kNoData;
  });
  CHECK(st == DevStatus::kOk);
  CHECK_EQUAL(0, std::memcmp(out.data(), img.data(), img.size()));
  CHECK_EQUAL(1u, m.sequence);
  // Offset = rx 5000 - sent 1200 = 3800; exposure_mid maps to 1000 + 3800.
  CHECK_EQUAL(4800u, m.exposure_mid_us);
  CHECK(src.grab(out.data(), out.size(), m) == DevStatus::kNoData);

  // A frame of the wrong geometry is rejected; a frame whose chunks stop is dropped once the
  // next sequence arrives.
  std::vector<std::uint8_t> small(10 * 10);
  CHECK(tx.send_frame(small.data(), 10, 10, meta, 1300) == NetStatus::kOk);
  UdpSocket raw;
  CHECK(raw.open(Endpoint::loopback(0)) == NetStatus::kOk);
  meta.sequence = 2;
  // Send only the first datagram of frame 2 by hand: reuse the sender on a 1-chunk prefix is
  // not possible, so send frame 2 fully to a throwaway port and forward just chunk 0.
  UdpSocket sink;
  CHECK(sink.open(Endpoint::loopback(0)) == NetStatus::kOk);
  UdpCameraSender tx2;
  CHECK(tx2.open(Endpoint::loopback(0), Endpoint::loopback(sink.local_port())) == NetStatus::kOk);
  CHECK(tx2.send_frame(img.data(), 64, 48, meta, 1400) == NetStatus::kOk);
  std::uint8_t d[kCameraChunkHeader + kCameraChunkPayload];
  std::size_t n = 0;
  CHECK(sink.wait_readable(10000000));  // 10 s: delivery may be deferred under load
  CHECK(sink.recv_from(d, sizeof d, n) == NetStatus::kOk);
  CHECK(raw.send_to(Endpoint::loopback(src.local_port()), d, n) == NetStatus::kOk);
  meta.sequence = 3;
  CHECK(tx.send_frame(img.data(), 64, 48, meta, 1500) == NetStatus::kOk);
  st = DevStatus::kNoData;
  (void)test_support::wait_until([&] {
    st = src.grab(out.data(), out.size(), m);
    return st != DevStatus::kNoData;
  });
  CHECK(st == DevStatus::kOk);
  CHECK_EQUAL(3u, m.sequence);
  CHECK_EQUAL(1u, src.counters().frames_incomplete);
  CHECK(src.counters().bad_datagrams >= 1u);
}

// One 10 x 10 frame in one chunk, built by hand as the sender lays it out.
static std::vector<std::uint8_t> one_chunk_frame(std::uint32_t seq, std::uint64_t exposure_mid_us,
                                                 std::uint64_t send_time_us) {
  std::vector<std::uint8_t> d(kCameraChunkHeader + 100, 0x5A);
  const std::uint8_t magic[4] = {'Q', 'C', 'A', 'M'};
  std::memcpy(d.data(), magic, 4);
  fsw::store_le16(d.data() + 4, 1);
  fsw::store_le16(d.data() + 6, 0);
  fsw::store_le16(d.data() + 8, 1);
  fsw::store_le16(d.data() + 10, 10);
  fsw::store_le16(d.data() + 12, 10);
  fsw::store_le16(d.data() + 14, 100);
  fsw::store_le32(d.data() + 16, seq);
  fsw::store_le32(d.data() + 20, 500);
  fsw::store_le64(d.data() + 24, exposure_mid_us);
  fsw::store_le64(d.data() + 32, send_time_us);
  return d;
}

TEST(CameraUdp, ImplausibleSenderTimesAreCountedBadNotOverflowed) {
  UdpCameraConfig cfg;
  cfg.width = 10;
  cfg.height = 10;
  UdpCameraSource src(clock, cfg);
  CHECK(src.open() == NetStatus::kOk);
  std::vector<std::uint8_t> out(100);
  fsw::dev::CameraFrameMeta m{};
  // Times no clock can reach: refused and counted. Accepted, the first one's exposure time
  // plus the clock offset (5000 - 0) would overflow int64 and deliver a wrapped exposure time.
  const std::vector<std::uint8_t> huge_mid = one_chunk_frame(1, 0x7FFFFFFFFFFFFF00ull, 0);
  const std::vector<std::uint8_t> huge_sent = one_chunk_frame(2, 1000, 0x9000000000000000ull);
  src.on_datagram(huge_mid.data(), huge_mid.size(), 5000);
  src.on_datagram(huge_sent.data(), huge_sent.size(), 5000);
  CHECK_EQUAL(2u, src.counters().bad_datagrams);
  CHECK(src.grab(out.data(), out.size(), m) == DevStatus::kNoData);
  // The same chunk with plausible times is a frame: offset 5000 - 1200, exposure 1000 + 3800.
  const std::vector<std::uint8_t> good = one_chunk_frame(3, 1000, 1200);
  src.on_datagram(good.data(), good.size(), 5000);
  CHECK(src.grab(out.data(), out.size(), m) == DevStatus::kOk);
  CHECK_EQUAL(3u, m.sequence);
  CHECK_EQUAL(4800u, m.exposure_mid_us);
  CHECK_EQUAL(0x5A, out[99]);
  CHECK_EQUAL(2u, src.counters().bad_datagrams);
}

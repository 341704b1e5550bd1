#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cmath>
#include <cstring>

#include "wait_until.hpp"
#include "plat/pose_udp.hpp"

using namespace plat;
using fsw::dev::DevStatus;
using fsw::dev::PoseSample;

namespace {
PosePacket pkt(std::uint32_t frame, std::uint64_t t_us, double x = 1.0) {
  PosePacket p;
  p.frame_number = frame;
  p.source_time_us = t_us;
  p.position_m[0] = x;
  p.position_m[1] = -2.0;
  p.position_m[2] = 1.5;
  p.quat_wxyz[0] = std::cos(0.25);
  p.quat_wxyz[3] = std::sin(0.25);
  return p;
}
}  // namespace

TEST_GROUP(PosePacket) {};

TEST(PosePacket, RoundTripsAndMatchesZlibCrc) {
  const std::uint8_t abc[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK_EQUAL(0xCBF43926u, crc32_ieee(abc, sizeof abc));  // standard CRC-32 check value
  std::uint8_t buf[kPosePacketBytes];
  encode_pose_packet(pkt(42, 123456789), buf);
  PosePacket out;
  CHECK(decode_pose_packet(buf, sizeof buf, out) == PoseDecode::kOk);
  CHECK_EQUAL(42u, out.frame_number);
  CHECK_EQUAL(123456789u, out.source_time_us);
  DOUBLES_EQUAL(-2.0, out.position_m[1], 0);
  DOUBLES_EQUAL(std::sin(0.25), out.quat_wxyz[3], 1e-12);
  CHECK_EQUAL('Q', buf[0]);
  CHECK_EQUAL(42, buf[8]);  // little-endian frame number at offset 8
  // Layout pinned to the documented offsets: position x at 24, qw at 48, CRC at 80.
  double x = 0, qw = 0;
  std::memcpy(&x, buf + 24, 8);
  std::memcpy(&qw, buf + 48, 8);
  DOUBLES_EQUAL(1.0, x, 0);
  DOUBLES_EQUAL(std::cos(0.25), qw, 0);
  std::uint32_t crc = 0;
  std::memcpy(&crc, buf + 80, 4);
  CHECK_EQUAL(crc32_ieee(buf, 80), crc);
  CHECK_EQUAL(84u, kPosePacketBytes);
}

TEST(PosePacket, MalformedPacketsAreRejectedByReason) {
  std::uint8_t buf[kPosePacketBytes];
  PosePacket out;
  encode_pose_packet(pkt(1, 1), buf);
  CHECK(decode_pose_packet(buf, sizeof buf - 1, out) == PoseDecode::kBadSize);
  buf[30] ^= 0x01;
  CHECK(decode_pose_packet(buf, sizeof buf, out) == PoseDecode::kBadCrc);
  encode_pose_packet(pkt(1, 1), buf);
  buf[0] = 'X';
  CHECK(decode_pose_packet(buf, sizeof buf, out) == PoseDecode::kBadMagic);
  PosePacket bad = pkt(1, 1);
  bad.position_m[2] = NAN;
  encode_pose_packet(bad, buf);
  CHECK(decode_pose_packet(buf, sizeof buf, out) == PoseDecode::kBadValue);
  bad = pkt(1, 1);
  bad.quat_wxyz[0] = 3.0;
  encode_pose_packet(bad, buf);
  CHECK(decode_pose_packet(buf, sizeof buf, out) == PoseDecode::kBadValue);
  bad = pkt(1, 1);
  bad.tracking_valid = false;
  encode_pose_packet(bad, buf);
  CHECK(decode_pose_packet(buf, sizeof buf, out) == PoseDecode::kNotTracking);
}

TEST_GROUP(PoseTracker) {
  ManualClock clock;
  PoseUdpConfig cfg;
  void feed(PoseStreamTracker& t, const PosePacket& p, std::uint64_t rx) {
    std::uint8_t buf[kPosePacketBytes];
    encode_pose_packet(p, buf);
    t.on_datagram(buf, sizeof buf, rx);
  }
};

TEST(PoseTracker, LossReorderDuplicateAreCounted) {
  PoseStreamTracker t(clock, cfg);
  clock.set(10000);
  feed(t, pkt(10, 0), 10000);
  feed(t, pkt(11, 10000), 20000);
  feed(t, pkt(14, 40000), 50000);  // 12, 13 lost
  feed(t, pkt(13, 30000), 51000);  // late: reordered, discarded
  feed(t, pkt(14, 40000), 52000);  // duplicate
  CHECK_EQUAL(3u, t.counters().accepted);
  CHECK_EQUAL(2u, t.counters().lost);
  CHECK_EQUAL(1u, t.counters().reordered);
  CHECK_EQUAL(1u, t.counters().duplicates);
  clock.set(52000);
  PoseSample s;
  CHECK(t.take(s) == DevStatus::kOk);
  CHECK_EQUAL(14u, s.frame_number);  // the newest, not the late one
  CHECK(t.take(s) == DevStatus::kNoData);
}

TEST(PoseTracker, SourceTimeIsMappedWithTheSmallestDelay) {
  PoseStreamTracker t(clock, cfg);
  feed(t, pkt(1, 1000, 0), 6000);   // delay 5000 (includes jitter)
  feed(t, pkt(2, 11000, 0), 13000);  // delay 2000: better estimate
  clock.set(13000);
  PoseSample s;
  CHECK(t.take(s) == DevStatus::kOk);
  CHECK_EQUAL(2000, t.clock_offset_us());
  CHECK_EQUAL(13000u, s.time_us);
}

TEST(PoseTracker, StalePoseIsReportedWithTheLastSampleAndCountedOnce) {
  PoseStreamTracker t(clock, cfg);  // stale after 50 ms
  feed(t, pkt(1, 0), 1000);
  clock.set(1000);
  PoseSample s;
  CHECK(t.take(s) == DevStatus::kOk);
  clock.set(40000);
  CHECK(t.take(s) == DevStatus::kNoData);
  clock.set(60000);
  CHECK(t.take(s) == DevStatus::kStale);
  CHECK_EQUAL(1u, s.frame_number);
  CHECK(t.take(s) == DevStatus::kStale);
  CHECK_EQUAL(1u, t.counters().stale_events);
  feed(t, pkt(2, 60000), 61000);
  clock.set(61000);
  CHECK(t.take(s) == DevStatus::kOk);
}

TEST(PoseTracker, BigBackwardJumpIsARestart) {
  PoseStreamTracker t(clock, cfg);
  feed(t, pkt(50000, 0), 1000);
  feed(t, pkt(1, 0), 2000);
  CHECK_EQUAL(1u, t.counters().restarts);
  CHECK_EQUAL(2u, t.counters().accepted);
}

TEST(PoseTracker, NotTrackingIsNotAPose) {
  PoseStreamTracker t(clock, cfg);
  PosePacket p = pkt(1, 0);
  p.tracking_valid = false;
  feed(t, p, 1000);
  PoseSample s;
  CHECK(t.take(s) == DevStatus::kNoData);
  CHECK_EQUAL(1u, t.counters().not_tracking);
}

TEST_GROUP(UdpPoseSource) {};

TEST(UdpPoseSource, ReceivesOverLoopbackAndRejectsJunk) {
  // A manual clock: the sample cannot go stale while a loaded machine delays delivery.
  ManualClock clock;
  clock.set(5000000);
  PoseUdpConfig cfg;
  cfg.stale_after_us = 1000000;
  UdpPoseSource src(clock, cfg);
  PoseSample s;
  CHECK(src.poll(s) == DevStatus::kNotOpen);
  CHECK(src.open() == NetStatus::kOk);
  UdpSocket tx;
  CHECK(tx.open(Endpoint::loopback(0)) == NetStatus::kOk);
  std::uint8_t buf[kPosePacketBytes];
  encode_pose_packet(pkt(7, 0, 3.25), buf);
  const char junk[200] = {};
  CHECK(tx.send_to(Endpoint::loopback(src.local_port()), junk, sizeof junk) == NetStatus::kOk);
  CHECK(tx.send_to(Endpoint::loopback(src.local_port()), buf, sizeof buf) == NetStatus::kOk);
  DevStatus st = DevStatus::kNoData;
  (void)test_support::wait_until([&] {
    st = src.poll(s);
    return st != DevStatus::kNoData;
  });
  CHECK(st == DevStatus::kOk);
  DOUBLES_EQUAL(3.25, s.position_m[0], 0);
  CHECK_EQUAL(7u, s.frame_number);
  CHECK_EQUAL(1u, src.counters().rejected_size);
}

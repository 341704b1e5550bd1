#include <CppUTest/TestHarness.h>

#include <atomic>
#include <cstring>
#include <thread>

#include "fsw/clock.hpp"
#include "fsw/sb.hpp"

namespace {
constexpr fsw::MsgId kA = fsw::make_tlm_mid(0x70);
constexpr fsw::MsgId kB = fsw::make_tlm_mid(0x71);
struct Pkt {
  fsw::TlmHeader hdr;
  std::uint32_t value;
  std::uint32_t pad;
};
Pkt make(fsw::MsgId mid, std::uint32_t v) {
  Pkt p;
  fsw::init_tlm(p, mid);
  p.value = v;
  return p;
}
std::uint32_t value_of(const std::uint8_t* buf) {
  Pkt p;
  std::memcpy(&p, buf, sizeof p);
  return p.value;
}
}  // namespace

TEST_GROUP(SoftwareBus) {
  fsw::SoftwareBus* sb;
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  void setup() override {
    fsw::SbConfig cfg;
    cfg.max_pipes = 8;
    cfg.buffer_count = 64;
    sb = new fsw::SoftwareBus(cfg);
  }
  void teardown() override { delete sb; }
  fsw::PipeId pipe(const char* name, std::uint16_t depth) {
    fsw::PipeId p = fsw::kInvalidPipe;
    CHECK(fsw::SbStatus::kOk == sb->create_pipe(name, depth, p));
    return p;
  }
};

TEST(SoftwareBus, DeliversInOrderToOneSubscriber) {
  const fsw::PipeId p = pipe("P", 8);
  CHECK(fsw::SbStatus::kOk == sb->subscribe(p, kA, 8));
  for (std::uint32_t i = 0; i < 5; ++i) {
    Pkt m = make(kA, i);
    CHECK(fsw::SbStatus::kOk == sb->publish(&m, sizeof m));
  }
  for (std::uint32_t i = 0; i < 5; ++i) {
    CHECK(fsw::SbStatus::kOk == sb->receive(p, rx, sizeof rx, len));
    CHECK_EQUAL(sizeof(Pkt), len);
    CHECK_EQUAL(i, value_of(rx));
    CHECK_EQUAL(i, fsw::get_sequence(rx));  // the bus stamps a per-id sequence count
  }
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(p, rx, sizeof rx, len));
  CHECK_EQUAL(0u, len);
}

TEST(SoftwareBus, FansOutToEverySubscribedPipeOnly) {
  const fsw::PipeId p1 = pipe("P1", 4), p2 = pipe("P2", 4), p3 = pipe("P3", 4);
  sb->subscribe(p1, kA, 4);
  sb->subscribe(p2, kA, 4);
  sb->subscribe(p3, kB, 4);
  Pkt m = make(kA, 42);
  CHECK(fsw::SbStatus::kOk == sb->publish(&m, sizeof m));
  CHECK(fsw::SbStatus::kOk == sb->receive(p1, rx, sizeof rx, len));
  CHECK_EQUAL(42u, value_of(rx));
  CHECK(fsw::SbStatus::kOk == sb->receive(p2, rx, sizeof rx, len));
  CHECK_EQUAL(42u, value_of(rx));
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(p3, rx, sizeof rx, len));
  CHECK_EQUAL(1u, sb->publish_count(kA));
}

TEST(SoftwareBus, FullPipeDropsAndCountsPerPipeAndPerMsgId) {
  const fsw::PipeId small = pipe("SMALL", 2);
  const fsw::PipeId big = pipe("BIG", 8);
  sb->subscribe(small, kA, 2);
  sb->subscribe(big, kA, 8);
  fsw::SbStatus last = fsw::SbStatus::kOk;
  for (std::uint32_t i = 0; i < 5; ++i) {
    Pkt m = make(kA, i);
    last = sb->publish(&m, sizeof m);
  }
  CHECK(fsw::SbStatus::kPipeFull == last);
  fsw::PipeStats s;
  CHECK_TRUE(sb->pipe_stats(small, s));
  CHECK_EQUAL(3u, s.drops);
  CHECK_EQUAL(2, s.high_water);
  CHECK_EQUAL(2, s.depth);
  STRCMP_EQUAL("SMALL", s.name);
  CHECK_TRUE(sb->pipe_stats(big, s));
  CHECK_EQUAL(0u, s.drops);
  CHECK_EQUAL(5, s.in_use);
  CHECK_EQUAL(3u, sb->drop_count(kA));
  CHECK_EQUAL(3u, sb->totals().drop_count);
  // The oldest two survive in the small pipe: a full pipe drops the new message.
  sb->receive(small, rx, sizeof rx, len);
  CHECK_EQUAL(0u, value_of(rx));
  sb->receive(small, rx, sizeof rx, len);
  CHECK_EQUAL(1u, value_of(rx));
}

TEST(SoftwareBus, MsgLimitCapsOneIdWithoutStarvingAnother) {
  const fsw::PipeId p = pipe("P", 8);
  sb->subscribe(p, kA, 2);
  sb->subscribe(p, kB, 8);
  for (std::uint32_t i = 0; i < 4; ++i) {
    Pkt a = make(kA, i);
    sb->publish(&a, sizeof a);
  }
  Pkt b = make(kB, 99);
  CHECK(fsw::SbStatus::kOk == sb->publish(&b, sizeof b));
  CHECK_EQUAL(2u, sb->drop_count(kA));
  int count_a = 0, count_b = 0;
  while (sb->receive(p, rx, sizeof rx, len) == fsw::SbStatus::kOk) {
    if (fsw::get_msg_id(rx) == kA) ++count_a;
    if (fsw::get_msg_id(rx) == kB) ++count_b;
  }
  CHECK_EQUAL(2, count_a);
  CHECK_EQUAL(1, count_b);
}

TEST(SoftwareBus, LatestSubscriptionKeepsOnlyNewest) {
  const fsw::PipeId p = pipe("LATEST", 4);
  CHECK(fsw::SbStatus::kOk == sb->subscribe_latest(p, kA));
  for (std::uint32_t i = 0; i < 10; ++i) {
    Pkt m = make(kA, i);
    CHECK(fsw::SbStatus::kOk == sb->publish(&m, sizeof m));  // overwrite is not a drop
  }
  CHECK(fsw::SbStatus::kOk == sb->receive(p, rx, sizeof rx, len));
  CHECK_EQUAL(9u, value_of(rx));
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(p, rx, sizeof rx, len));
  fsw::PipeStats s;
  sb->pipe_stats(p, s);
  CHECK_EQUAL(0u, s.drops);
  // Overwrites released their buffers: nothing leaks from the pool.
  CHECK_EQUAL(0u, sb->totals().buffers_in_use);
}

TEST(SoftwareBus, RejectsMalformedPackets) {
  const fsw::PipeId p = pipe("P", 4);
  sb->subscribe(p, kA, 4);
  Pkt m = make(kA, 1);
  CHECK(fsw::SbStatus::kBadPacket == sb->publish(&m, sizeof m - 1));  // header disagrees
  CHECK(fsw::SbStatus::kBadPacket == sb->publish(&m, 3));
  CHECK(fsw::SbStatus::kBadPacket == sb->publish(nullptr, sizeof m));
  std::uint8_t huge[fsw::kMaxPacketSize + 8];
  fsw::init_packet(huge, kA, sizeof huge);
  CHECK(fsw::SbStatus::kBadPacket == sb->publish(huge, sizeof huge));
  CHECK_EQUAL(4u, sb->totals().bad_packet_count);
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(p, rx, sizeof rx, len));
}

TEST(SoftwareBus, NoSubscriberIsCountedNotQueued) {
  Pkt m = make(kB, 1);
  CHECK(fsw::SbStatus::kNoRoute == sb->publish(&m, sizeof m));
  CHECK_EQUAL(1u, sb->totals().no_route_count);
  CHECK_EQUAL(0u, sb->totals().buffers_in_use);
}

TEST(SoftwareBus, BadArgumentsAndLimits) {
  fsw::PipeId p = fsw::kInvalidPipe;
  CHECK(fsw::SbStatus::kBadArgument == sb->create_pipe("Z", 0, p));
  CHECK(fsw::SbStatus::kBadArgument == sb->create_pipe("Z", 65, p));  // > max_pipe_depth
  CHECK(fsw::SbStatus::kBadArgument == sb->subscribe(7, kA, 1));       // no such pipe
  const fsw::PipeId q = pipe("Q", 4);
  CHECK(fsw::SbStatus::kOk == sb->subscribe(q, kA, 4));
  CHECK(fsw::SbStatus::kDuplicate == sb->subscribe(q, kA, 4));
  for (int i = 1; i < 8; ++i) pipe("X", 1);
  CHECK(fsw::SbStatus::kTooManyPipes == sb->create_pipe("Y", 1, p));
  CHECK(fsw::SbStatus::kBadArgument == sb->receive(200, rx, sizeof rx, len));
}

TEST(SoftwareBus, ReceiveIntoSmallBufferDropsAndReports) {
  const fsw::PipeId p = pipe("P", 4);
  sb->subscribe(p, kA, 4);
  Pkt m = make(kA, 1);
  sb->publish(&m, sizeof m);
  std::uint8_t tiny[8];
  CHECK(fsw::SbStatus::kBufferTooSmall == sb->receive(p, tiny, sizeof tiny, len));
  CHECK_EQUAL(0u, len);
  CHECK_EQUAL(0u, sb->totals().buffers_in_use);
}

TEST(SoftwareBus, PoolExhaustionDropsWithoutBlocking) {
  fsw::SbConfig cfg;
  cfg.buffer_count = 3;
  fsw::SoftwareBus small(cfg);
  fsw::PipeId p;
  small.create_pipe("P", 16, p);
  small.subscribe(p, kA, 16);
  Pkt m = make(kA, 0);
  for (int i = 0; i < 3; ++i) CHECK(fsw::SbStatus::kOk == small.publish(&m, sizeof m));
  CHECK(fsw::SbStatus::kNoBuffer == small.publish(&m, sizeof m));
  CHECK_EQUAL(1u, small.drop_count(kA));
  CHECK_EQUAL(3u, small.totals().buffers_high_water);
  small.receive(p, rx, sizeof rx, len);
  CHECK(fsw::SbStatus::kOk == small.publish(&m, sizeof m));
}

TEST(SoftwareBus, UnsubscribeStopsDeliveryAndFreesQueued) {
  const fsw::PipeId p = pipe("P", 4);
  sb->subscribe(p, kA, 4);
  Pkt m = make(kA, 0);
  sb->publish(&m, sizeof m);
  CHECK(fsw::SbStatus::kOk == sb->unsubscribe(p, kA));
  CHECK_EQUAL(0u, sb->totals().buffers_in_use);
  CHECK(fsw::SbStatus::kNoRoute == sb->publish(&m, sizeof m));
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(p, rx, sizeof rx, len));
}

TEST(SoftwareBus, TimedReceiveTimesOut) {
  const fsw::PipeId p = pipe("P", 4);
  sb->subscribe(p, kA, 4);
  const std::uint64_t t0 = fsw::RealClock::monotonic_ns();
  CHECK(fsw::SbStatus::kNoMessage == sb->receive(p, rx, sizeof rx, len, 20000));
  const std::uint64_t dt_us = (fsw::RealClock::monotonic_ns() - t0) / 1000;
  CHECK_TRUE(dt_us >= 19000);
  CHECK_TRUE(dt_us < 60000000);  // returned at all (not blocked for ever); load only delays the wake-up
}

TEST(SoftwareBus, TimedReceiveWakesOnPublishFromAnotherThread) {
  const fsw::PipeId p = pipe("P", 4);
  sb->subscribe(p, kA, 4);
  std::thread t([this] {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    Pkt m = make(kA, 7);
    sb->publish(&m, sizeof m);
  });
  const fsw::SbStatus st = sb->receive(p, rx, sizeof rx, len, 10000000);  // 10 s: the publisher thread may start late
  t.join();
  CHECK(fsw::SbStatus::kOk == st);
  CHECK_EQUAL(7u, value_of(rx));
}

TEST(SoftwareBus, ConcurrentPublishersLoseNothingAndKeepPerThreadOrder) {
  fsw::SbConfig cfg;
  cfg.max_pipe_depth = 64;
  fsw::SoftwareBus bus(cfg);
  fsw::PipeId p;
  bus.create_pipe("P", 64, p);
  bus.subscribe(p, kA, 64);
  bus.subscribe(p, kB, 64);
  constexpr std::uint32_t kN = 20000;
  auto producer = [&bus](fsw::MsgId mid) {
    for (std::uint32_t i = 0; i < kN; ++i) {
      Pkt m = make(mid, i);
      // Retry on a full pipe: this test checks integrity, not drop behaviour.
      for (int tries = 0; tries < 1000000 && bus.publish(&m, sizeof m) == fsw::SbStatus::kPipeFull; ++tries) {
        std::this_thread::yield();
      }
    }
  };
  std::thread ta(producer, kA), tb(producer, kB);
  std::uint32_t next_a = 0, next_b = 0, bad = 0;
  while (next_a < kN || next_b < kN) {
    if (bus.receive(p, rx, sizeof rx, len, 10000000) != fsw::SbStatus::kOk) break;  // 10 s: a producer may be descheduled
    const std::uint32_t v = value_of(rx);
    std::uint32_t& next = fsw::get_msg_id(rx) == kA ? next_a : next_b;
    if (v != next) ++bad;
    next = v + 1;
  }
  ta.join();
  tb.join();
  CHECK_EQUAL(0u, bad);
  CHECK_EQUAL(kN, next_a);
  CHECK_EQUAL(kN, next_b);
  CHECK_EQUAL(0u, bus.totals().buffers_in_use);
}

TEST(SoftwareBus, ResetStatsClearsCounters) {
  const fsw::PipeId p = pipe("P", 1);
  sb->subscribe(p, kA, 1);
  Pkt m = make(kA, 0);
  sb->publish(&m, sizeof m);
  sb->publish(&m, sizeof m);
  sb->reset_stats();
  fsw::PipeStats s;
  sb->pipe_stats(p, s);
  CHECK_EQUAL(0u, s.drops);
  CHECK_EQUAL(0u, sb->publish_count(kA));
  CHECK_EQUAL(1, s.high_water);  // still one queued
}

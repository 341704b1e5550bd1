// Heap-allocation probe: the scheduled-path bus operations must never touch the heap.
#include <CppUTest/TestHarness.h>

#include <cstdlib>

#include "alloc_probe.hpp"
#include "fsw/event.hpp"
#include "fsw/clock.hpp"
#include "fsw/sb.hpp"

namespace {
struct Pkt {
  fsw::TlmHeader hdr;
  std::uint8_t payload[48];
};
}  // namespace

TEST_GROUP(AllocProbe){};

TEST(AllocProbe, ProbeSeesAnAllocation) {
  if (!fsw::test::AllocProbe::enabled()) return;  // sanitizer build: the sanitizer owns malloc
  const std::uint64_t before = fsw::test::AllocProbe::thread_allocs();
  void* volatile p = std::malloc(64);
  std::free(p);
  int* volatile q = new int(3);
  delete q;
  CHECK_EQUAL(2u, fsw::test::AllocProbe::thread_allocs() - before);
}

TEST(AllocProbe, PublishReceiveBurstDoesNotAllocate) {
  fsw::SoftwareBus sb;
  fsw::PipeId a, b, l;
  const fsw::MsgId mid = fsw::make_tlm_mid(0x55);
  const fsw::MsgId other = fsw::make_tlm_mid(0x56);
  CHECK(fsw::SbStatus::kOk == sb.create_pipe("A", 16, a));
  CHECK(fsw::SbStatus::kOk == sb.create_pipe("B", 4, b));
  CHECK(fsw::SbStatus::kOk == sb.create_pipe("L", 2, l));
  CHECK(fsw::SbStatus::kOk == sb.subscribe(a, mid, 16));
  CHECK(fsw::SbStatus::kOk == sb.subscribe(b, mid, 4));
  CHECK(fsw::SbStatus::kOk == sb.subscribe_latest(l, mid));
  fsw::LockstepClock clock;
  fsw::EventConfig ecfg;
  ecfg.console = false;
  fsw::EventService ev(&sb, &clock, ecfg);
  Pkt pkt;
  fsw::init_tlm(pkt, mid);
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  std::uint32_t received = 0;
  const std::uint64_t before = fsw::test::AllocProbe::thread_allocs();
  for (int burst = 0; burst < 200; ++burst) {
    for (int i = 0; i < 10; ++i) {
      pkt.payload[0] = static_cast<std::uint8_t>(i);
      (void)sb.publish(&pkt, sizeof pkt);  // pipe B overflows: drop path included
    }
    (void)sb.publish(&pkt, sizeof pkt - 1);   // rejected path
    fsw::init_tlm(pkt, other);
    (void)sb.publish(&pkt, sizeof pkt);       // no-route path
    fsw::init_tlm(pkt, mid);
    ev.send("TEST", 1, fsw::EventType::kInfo, "burst %d", burst);  // events on the bus too
    while (sb.receive(a, rx, sizeof rx, len, 0) == fsw::SbStatus::kOk) ++received;
    while (sb.receive(b, rx, sizeof rx, len, 0) == fsw::SbStatus::kOk) ++received;
    while (sb.receive(l, rx, sizeof rx, len, 0) == fsw::SbStatus::kOk) ++received;
  }
  const std::uint64_t allocs = fsw::test::AllocProbe::thread_allocs() - before;
  CHECK_EQUAL(200u * (10 + 4 + 1), received);
  if (fsw::test::AllocProbe::enabled()) CHECK_EQUAL(0u, allocs);
}

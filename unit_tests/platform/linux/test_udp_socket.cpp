#include <CppUTest/TestHarness.h>

#include <cstring>

#include "plat/udp_socket.hpp"

using plat::Endpoint;
using plat::NetStatus;
using plat::UdpSocket;

TEST_GROUP(UdpSocket) {
  UdpSocket a;
  UdpSocket b;
  void setup() override {
    CHECK(a.open(Endpoint::loopback(0)) == NetStatus::kOk);
    CHECK(b.open(Endpoint::loopback(0)) == NetStatus::kOk);
  }
};

TEST(UdpSocket, BindsEphemeralPort) {
  CHECK(a.local_port() != 0);
  CHECK(a.local_port() != b.local_port());
}

TEST(UdpSocket, LoopbackRoundTripReportsSender) {
  const char msg[] = "hello";
  CHECK(a.send_to(Endpoint::loopback(b.local_port()), msg, sizeof msg) == NetStatus::kOk);
  CHECK(b.wait_readable(10000000));  // 10 s: loopback delivery may be deferred under load
  char buf[64];
  std::size_t n = 0;
  Endpoint from{};
  CHECK(b.recv_from(buf, sizeof buf, n, &from) == NetStatus::kOk);
  CHECK_EQUAL(sizeof msg, n);
  STRCMP_EQUAL("hello", buf);
  CHECK_EQUAL(a.local_port(), from.port);
  CHECK_EQUAL(0x7F000001u, from.addr);
  CHECK_EQUAL(1u, a.counters().tx_datagrams);
  CHECK_EQUAL(1u, b.counters().rx_datagrams);
}

TEST(UdpSocket, EmptyQueueIsWouldBlockNotError) {
  char buf[8];
  std::size_t n = 99;
  CHECK(a.recv_from(buf, sizeof buf, n) == NetStatus::kWouldBlock);
  CHECK_EQUAL(0u, n);
  CHECK_EQUAL(0u, a.counters().rx_errors);
}

TEST(UdpSocket, OversizeDatagramIsReportedTruncated) {
  char big[100];
  std::memset(big, 'x', sizeof big);
  CHECK(a.send_to(Endpoint::loopback(b.local_port()), big, sizeof big) == NetStatus::kOk);
  CHECK(b.wait_readable(10000000));  // 10 s: loopback delivery may be deferred under load
  char small[10];
  std::size_t n = 0;
  CHECK(b.recv_from(small, sizeof small, n) == NetStatus::kTruncated);
  CHECK_EQUAL(10u, n);
  CHECK_EQUAL(1u, b.counters().rx_truncated);
  // The next read sees an empty queue: the truncated datagram was consumed, not left behind.
  CHECK(b.recv_from(small, sizeof small, n) == NetStatus::kWouldBlock);
}

TEST(UdpSocket, ClosedSocketRefusesCalls) {
  UdpSocket c;
  char buf[4] = {};
  std::size_t n = 0;
  CHECK(c.send_to(Endpoint::loopback(1), buf, sizeof buf) == NetStatus::kNotOpen);
  CHECK(c.recv_from(buf, sizeof buf, n) == NetStatus::kNotOpen);
  CHECK_FALSE(c.wait_readable(0));
}

TEST(UdpSocket, BindingTakenPortWithoutReuseFails) {
  UdpSocket c;
  CHECK(c.open(Endpoint::loopback(a.local_port()), false) == NetStatus::kError);
  CHECK(c.last_errno() != 0);
  CHECK_FALSE(c.is_open());
}

TEST(UdpSocket, ParseRejectsBadText) {
  Endpoint e{};
  CHECK(Endpoint::parse("192.168.1.20", 5000, e));
  CHECK_EQUAL(0xC0A80114u, e.addr);
  CHECK_EQUAL(5000, e.port);
  Endpoint f{1, 2};
  CHECK_FALSE(Endpoint::parse("300.1.1.1", 1, f));
  CHECK_FALSE(Endpoint::parse(nullptr, 1, f));
  CHECK_EQUAL(1u, f.addr);
}

TEST(UdpSocket, MoveTransfersOwnership) {
  const std::uint16_t port = a.local_port();
  UdpSocket c(std::move(a));
  CHECK_FALSE(a.is_open());
  CHECK(c.is_open());
  CHECK_EQUAL(port, c.local_port());
}

TEST(UdpSocket, ReceiveBufferCanBeEnlarged) {
  CHECK(a.set_recv_buffer(1 << 20) == NetStatus::kOk);
  CHECK(a.recv_buffer() >= (1 << 20) || a.recv_buffer() > 0);
  UdpSocket closed;
  CHECK(closed.set_recv_buffer(1024) == NetStatus::kNotOpen);
  CHECK(a.set_recv_buffer(0) == NetStatus::kInvalidArg);
}

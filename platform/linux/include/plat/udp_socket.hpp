// Non-blocking IPv4 UDP socket for the flight software's ground and bench links.
//
// Used by command ingest, telemetry output, the UDP pose source and the bench's encapsulated
// CAN/camera links. No exceptions, no heap: the caller owns every buffer, every failure is a
// NetStatus and a counter. All calls return immediately (the socket is O_NONBLOCK).
#pragma once

#include <sys/socket.h>
#include <sys/uio.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include <fsw/devices.hpp>

namespace plat {

enum class NetStatus : std::uint8_t {
  kOk = 0,
  kWouldBlock = 1,  // nothing to read / kernel send buffer full: try again next cycle
  kTruncated = 2,   // datagram larger than the caller's buffer; the excess was discarded
  kError = 3,       // socket call failed; last_errno() says why
  kNotOpen = 4,
  kInvalidArg = 5,
};

const char* to_string(NetStatus s);

// IPv4 address and port, both in host byte order.
struct Endpoint {
  std::uint32_t addr = 0;  // e.g. 0x7F000001 for 127.0.0.1
  std::uint16_t port = 0;

  // Parses dotted-quad text ("127.0.0.1"). Returns false (and leaves out untouched) on bad text.
  static bool parse(const char* dotted_quad, std::uint16_t port, Endpoint& out);
  static Endpoint loopback(std::uint16_t port) { return Endpoint{0x7F000001u, port}; }
  static Endpoint any(std::uint16_t port) { return Endpoint{0u, port}; }
  bool operator==(const Endpoint& o) const { return addr == o.addr && port == o.port; }
  bool operator!=(const Endpoint& o) const { return !(*this == o); }
};

struct UdpCounters {
  std::uint32_t tx_datagrams = 0;
  std::uint32_t rx_datagrams = 0;
  std::uint32_t tx_errors = 0;      // includes would-block drops on send
  std::uint32_t rx_errors = 0;
  std::uint32_t rx_truncated = 0;
};

class UdpSocket {
 public:
  UdpSocket() = default;
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;

  // Creates the socket and binds it. Port 0 asks the kernel for a free port (see local_port()).
  // reuse_addr lets a restarted process rebind at once. Reopening closes the old socket first.
  NetStatus open(const Endpoint& bind_to, bool reuse_addr = true);
  void close();
  bool is_open() const { return fd_ >= 0; }
  std::uint16_t local_port() const { return local_port_; }
  int fd() const { return fd_; }
  int last_errno() const { return last_errno_; }

  // Kernel receive buffer (bursty links such as camera chunks). Tries SO_RCVBUFFORCE (root /
  // CAP_NET_ADMIN) first, then SO_RCVBUF, which the kernel caps at net.core.rmem_max.
  NetStatus set_recv_buffer(int bytes);
  int recv_buffer() const;

  // Enables sending to a broadcast address (telemetry to a ground LAN).
  NetStatus set_broadcast(bool enable);

  // Sends one datagram. kWouldBlock when the kernel buffer is full (the datagram is dropped).
  NetStatus send_to(const Endpoint& to, const void* data, std::size_t len);

  // Receives one datagram into buf. len is the number of bytes stored (<= capacity). from, if
  // not null, gets the sender. kWouldBlock when nothing is queued.
  NetStatus recv_from(void* buf, std::size_t capacity, std::size_t& len, Endpoint* from = nullptr);

  // Waits up to timeout_us for a datagram to be readable (for tools and bench loops, never the
  // scheduled path). Returns true when readable.
  bool wait_readable(std::uint32_t timeout_us) const;

  const UdpCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = UdpCounters{}; }

 private:
  int fd_ = -1;
  int last_errno_ = 0;
  std::uint16_t local_port_ = 0;
  UdpCounters counters_{};
};

// fsw::dev::DatagramPort over a UdpSocket: what ci (uplink) and to (downlink) are handed.
// receive() reads a whole batch with one recvmmsg call (what keeps ci's per-datagram cost low
// enough to drain a flood inside its slot); queue_drops() reads the kernel's drop counter of
// the socket (SO_MEMINFO) at the time of the call, so drops are seen without a datagram.
class UdpDatagramPort final : public fsw::dev::DatagramPort {
 public:
  static constexpr std::size_t kMaxBatch = 64;  // slots one receive() call fills at most

  fsw::dev::DevStatus open(const fsw::dev::DatagramAddress& bind_to, bool shared) override;
  void close() override { socket_.close(); }
  bool is_open() const override { return socket_.is_open(); }
  std::uint16_t local_port() const override { return socket_.local_port(); }
  int last_error() const override { return last_error_; }
  fsw::dev::DevStatus set_receive_queue(std::uint32_t bytes) override;
  fsw::dev::DevStatus receive(fsw::dev::DatagramSlot* slots, std::size_t count, std::size_t& received) override;
  fsw::dev::DevStatus send(const fsw::dev::DatagramAddress& to, const void* data, std::size_t length) override;
  fsw::dev::DevStatus queue_drops(std::uint32_t& total) override;
  const fsw::dev::DatagramCounters& counters() const override { return counters_; }
  void reset_counters() override { counters_ = fsw::dev::DatagramCounters{}; }

 private:
  UdpSocket socket_;
  int last_error_ = 0;
  std::uint32_t drops_at_open_ = 0;
  fsw::dev::DatagramCounters counters_{};
  std::array<mmsghdr, kMaxBatch> msgs_{};
  std::array<iovec, kMaxBatch> iov_{};
  std::array<sockaddr_storage, kMaxBatch> from_{};
};

}  // namespace plat

#include "plat/udp_socket.hpp"

#include <arpa/inet.h>
#include <linux/sock_diag.h>
#include <cerrno>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

namespace plat {

const char* to_string(NetStatus s) {
  switch (s) {
    case NetStatus::kOk: return "ok";
    case NetStatus::kWouldBlock: return "would_block";
    case NetStatus::kTruncated: return "truncated";
    case NetStatus::kError: return "error";
    case NetStatus::kNotOpen: return "not_open";
    case NetStatus::kInvalidArg: return "invalid_arg";
  }
  return "unknown";
}

bool Endpoint::parse(const char* dotted_quad, std::uint16_t port, Endpoint& out) {
  if (dotted_quad == nullptr) return false;
  in_addr a{};
  if (inet_pton(AF_INET, dotted_quad, &a) != 1) return false;
  out.addr = ntohl(a.s_addr);
  out.port = port;
  return true;
}

namespace {
sockaddr_in to_sockaddr(const Endpoint& ep) {
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(ep.addr);
  sa.sin_port = htons(ep.port);
  return sa;
}
}  // namespace

UdpSocket::~UdpSocket() { close(); }

UdpSocket::UdpSocket(UdpSocket&& other) noexcept
    : fd_(other.fd_), last_errno_(other.last_errno_), local_port_(other.local_port_),
      counters_(other.counters_) {
  other.fd_ = -1;
}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    last_errno_ = other.last_errno_;
    local_port_ = other.local_port_;
    counters_ = other.counters_;
    other.fd_ = -1;
  }
  return *this;
}

void UdpSocket::close() {
  if (fd_ >= 0) {
    (void)::close(fd_);  // nothing useful to do if close fails: the fd is gone either way
    fd_ = -1;
  }
  local_port_ = 0;
}

NetStatus UdpSocket::open(const Endpoint& bind_to, bool reuse_addr) {
  close();
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    last_errno_ = errno;
    return NetStatus::kError;
  }
  if (reuse_addr) {
    const int one = 1;
    if (::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) {
      last_errno_ = errno;
      (void)::close(fd);
      return NetStatus::kError;
    }
  }
  const sockaddr_in sa = to_sockaddr(bind_to);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
    last_errno_ = errno;
    (void)::close(fd);
    return NetStatus::kError;
  }
  sockaddr_in bound{};
  socklen_t bl = sizeof bound;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &bl) != 0) {
    last_errno_ = errno;
    (void)::close(fd);
    return NetStatus::kError;
  }
  fd_ = fd;
  local_port_ = ntohs(bound.sin_port);
  last_errno_ = 0;
  return NetStatus::kOk;
}

NetStatus UdpSocket::set_recv_buffer(int bytes) {
  if (fd_ < 0) return NetStatus::kNotOpen;
  if (bytes <= 0) return NetStatus::kInvalidArg;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) == 0) return NetStatus::kOk;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) != 0) {
    last_errno_ = errno;
    return NetStatus::kError;
  }
  return NetStatus::kOk;
}

int UdpSocket::recv_buffer() const {
  int v = 0;
  socklen_t l = sizeof v;
  if (fd_ < 0 || ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &v, &l) != 0) return 0;
  return v;
}

NetStatus UdpSocket::set_broadcast(bool enable) {
  if (fd_ < 0) return NetStatus::kNotOpen;
  const int v = enable ? 1 : 0;
  if (::setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &v, sizeof v) != 0) {
    last_errno_ = errno;
    return NetStatus::kError;
  }
  return NetStatus::kOk;
}

NetStatus UdpSocket::send_to(const Endpoint& to, const void* data, std::size_t len) {
  if (fd_ < 0) return NetStatus::kNotOpen;
  if (data == nullptr && len != 0) return NetStatus::kInvalidArg;
  const sockaddr_in sa = to_sockaddr(to);
  const ssize_t n = ::sendto(fd_, data, len, MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&sa), sizeof sa);
  if (n < 0) {
    last_errno_ = errno;
    ++counters_.tx_errors;
    return (errno == EAGAIN || errno == EWOULDBLOCK) ? NetStatus::kWouldBlock : NetStatus::kError;
  }
  ++counters_.tx_datagrams;
  return NetStatus::kOk;
}

NetStatus UdpSocket::recv_from(void* buf, std::size_t capacity, std::size_t& len, Endpoint* from) {
  len = 0;
  if (fd_ < 0) return NetStatus::kNotOpen;
  if (buf == nullptr && capacity != 0) return NetStatus::kInvalidArg;
  sockaddr_in sa{};
  socklen_t sl = sizeof sa;
  // MSG_TRUNC makes the kernel report the datagram's real size so an oversize packet is
  // reported instead of being silently cut.
  const ssize_t n = ::recvfrom(fd_, buf, capacity, MSG_DONTWAIT | MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&sa), &sl);
  if (n < 0) {
    last_errno_ = errno;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return NetStatus::kWouldBlock;
    ++counters_.rx_errors;
    return NetStatus::kError;
  }
  if (from != nullptr) {
    from->addr = ntohl(sa.sin_addr.s_addr);
    from->port = ntohs(sa.sin_port);
  }
  ++counters_.rx_datagrams;
  if (static_cast<std::size_t>(n) > capacity) {
    len = capacity;
    ++counters_.rx_truncated;
    return NetStatus::kTruncated;
  }
  len = static_cast<std::size_t>(n);
  return NetStatus::kOk;
}

bool UdpSocket::wait_readable(std::uint32_t timeout_us) const {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  const int timeout_ms = static_cast<int>((timeout_us + 999u) / 1000u);
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

namespace {
fsw::dev::DevStatus dev_status(NetStatus s) {
  switch (s) {
    case NetStatus::kOk: return fsw::dev::DevStatus::kOk;
    case NetStatus::kWouldBlock: return fsw::dev::DevStatus::kNoData;
    case NetStatus::kNotOpen: return fsw::dev::DevStatus::kNotOpen;
    default: return fsw::dev::DevStatus::kError;
  }
}

// The socket's cumulative drop count (queue full, bad checksum) from the kernel.
bool read_kernel_drops(int fd, std::uint32_t& drops) {
  std::uint32_t info[SK_MEMINFO_VARS] = {0};
  socklen_t len = sizeof info;
  if (::getsockopt(fd, SOL_SOCKET, SO_MEMINFO, info, &len) != 0 ||
      len < (SK_MEMINFO_DROPS + 1) * sizeof(std::uint32_t)) {
    return false;
  }
  drops = info[SK_MEMINFO_DROPS];
  return true;
}
}  // namespace

fsw::dev::DevStatus UdpDatagramPort::open(const fsw::dev::DatagramAddress& bind_to, bool shared) {
  counters_ = fsw::dev::DatagramCounters{};
  drops_at_open_ = 0;
  const NetStatus st = socket_.open(Endpoint{bind_to.ipv4, bind_to.port}, shared);
  last_error_ = socket_.last_errno();
  if (st != NetStatus::kOk) return dev_status(st);
  // A fresh socket has dropped nothing; the base only matters if the kernel counts from
  // some earlier state (it does not today), so a failed read leaves it at 0.
  (void)read_kernel_drops(socket_.fd(), drops_at_open_);
  return fsw::dev::DevStatus::kOk;
}

fsw::dev::DevStatus UdpDatagramPort::set_receive_queue(std::uint32_t bytes) {
  if (!socket_.is_open()) return fsw::dev::DevStatus::kNotOpen;
  const int v = static_cast<int>(bytes);
  if (v <= 0 || ::setsockopt(socket_.fd(), SOL_SOCKET, SO_RCVBUF, &v, sizeof v) != 0) {
    last_error_ = v <= 0 ? EINVAL : errno;
    return fsw::dev::DevStatus::kError;
  }
  return fsw::dev::DevStatus::kOk;
}

fsw::dev::DevStatus UdpDatagramPort::receive(fsw::dev::DatagramSlot* slots, std::size_t count, std::size_t& received) {
  received = 0;
  if (!socket_.is_open()) return fsw::dev::DevStatus::kNotOpen;
  if (slots == nullptr || count == 0) return fsw::dev::DevStatus::kNoData;
  const std::size_t want = count < kMaxBatch ? count : kMaxBatch;
  // Re-armed before every call: recvmmsg writes msg_len, msg_flags and the name length back.
  for (std::size_t i = 0; i < want; ++i) {
    iov_[i].iov_base = slots[i].data;
    iov_[i].iov_len = slots[i].capacity;
    msgs_[i].msg_hdr = msghdr{};
    msgs_[i].msg_hdr.msg_name = &from_[i];
    msgs_[i].msg_hdr.msg_namelen = sizeof from_[i];
    msgs_[i].msg_hdr.msg_iov = &iov_[i];
    msgs_[i].msg_hdr.msg_iovlen = 1;
    msgs_[i].msg_len = 0;
  }
  const int got = ::recvmmsg(socket_.fd(), msgs_.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
  if (got < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return fsw::dev::DevStatus::kNoData;
    last_error_ = errno;
    ++counters_.receive_errors;
    return fsw::dev::DevStatus::kError;
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(got); ++i) {
    fsw::dev::DatagramSlot& s = slots[i];
    s.truncated = (msgs_[i].msg_hdr.msg_flags & MSG_TRUNC) != 0;
    s.length = msgs_[i].msg_len < s.capacity ? msgs_[i].msg_len : s.capacity;
    s.from = fsw::dev::DatagramAddress{};
    if (from_[i].ss_family == AF_INET) {
      const sockaddr_in* sa = reinterpret_cast<const sockaddr_in*>(&from_[i]);
      s.from.ipv4 = ntohl(sa->sin_addr.s_addr);
      s.from.port = ntohs(sa->sin_port);
    }
    if (s.truncated) ++counters_.truncated;
  }
  received = static_cast<std::size_t>(got);
  counters_.received += static_cast<std::uint32_t>(got);
  return got > 0 ? fsw::dev::DevStatus::kOk : fsw::dev::DevStatus::kNoData;
}

fsw::dev::DevStatus UdpDatagramPort::send(const fsw::dev::DatagramAddress& to, const void* data, std::size_t length) {
  const NetStatus st = socket_.send_to(Endpoint{to.ipv4, to.port}, data, length);
  if (st == NetStatus::kOk) {
    ++counters_.sent;
    return fsw::dev::DevStatus::kOk;
  }
  last_error_ = socket_.last_errno();
  ++counters_.send_errors;
  return dev_status(st) == fsw::dev::DevStatus::kNoData ? fsw::dev::DevStatus::kError : dev_status(st);
}

fsw::dev::DevStatus UdpDatagramPort::queue_drops(std::uint32_t& total) {
  if (!socket_.is_open()) return fsw::dev::DevStatus::kNotOpen;
  std::uint32_t now = 0;
  if (!read_kernel_drops(socket_.fd(), now)) {
    last_error_ = errno;
    return fsw::dev::DevStatus::kError;
  }
  total = now - drops_at_open_;
  return fsw::dev::DevStatus::kOk;
}

}  // namespace plat

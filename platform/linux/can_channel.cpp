#include "plat/can_channel.hpp"

#include <fcntl.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "fsw/byte_order.hpp"

namespace plat {

const char* to_string(CanIo s) {
  switch (s) {
    case CanIo::kOk: return "ok";
    case CanIo::kNoFrame: return "no_frame";
    case CanIo::kBadFrame: return "bad_frame";
    case CanIo::kError: return "error";
    case CanIo::kNotOpen: return "not_open";
  }
  return "unknown";
}

FdCanChannel::~FdCanChannel() { close(); }

void FdCanChannel::close() {
  if (fd_ >= 0) {
    (void)::close(fd_);  // the descriptor is released even when close reports an error
    fd_ = -1;
  }
}

CanIo FdCanChannel::open_socketcan(const char* ifname) {
  close();
  if (ifname == nullptr || std::strlen(ifname) >= IFNAMSIZ) return CanIo::kError;
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    last_errno_ = errno;  // EAFNOSUPPORT on kernels without CAN
    return CanIo::kNotOpen;
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) {
    last_errno_ = errno;
    (void)::close(fd);
    return CanIo::kNotOpen;
  }
  // Ask the controller driver for every error class: bus-off and error-passive must reach
  // the health monitor, not only the kernel log.
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    last_errno_ = errno;
    (void)::close(fd);
    return CanIo::kError;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    last_errno_ = errno;
    (void)::close(fd);
    return CanIo::kNotOpen;
  }
  fd_ = fd;
  return CanIo::kOk;
}

CanIo FdCanChannel::adopt_fd(int fd) {
  close();
  if (fd < 0) return CanIo::kNotOpen;
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    last_errno_ = errno;
    (void)::close(fd);
    return CanIo::kError;
  }
  fd_ = fd;
  return CanIo::kOk;
}

CanIo FdCanChannel::read(can_frame& out) {
  if (fd_ < 0) return CanIo::kNotOpen;
  const ssize_t n = ::read(fd_, &out, sizeof out);
  if (n < 0) {
    last_errno_ = errno;
    return (errno == EAGAIN || errno == EWOULDBLOCK) ? CanIo::kNoFrame : CanIo::kError;
  }
  if (n == 0) {
    last_errno_ = EPIPE;  // peer closed (socketpair) -- treat like an interface that went away
    return CanIo::kError;
  }
  if (static_cast<std::size_t>(n) != sizeof out || out.can_dlc > CAN_MAX_DLEN) {
    return CanIo::kBadFrame;
  }
  return CanIo::kOk;
}

CanIo FdCanChannel::write(const can_frame& frame) {
  if (fd_ < 0) return CanIo::kNotOpen;
  if (frame.can_dlc > CAN_MAX_DLEN) return CanIo::kBadFrame;
  const ssize_t n = ::write(fd_, &frame, sizeof frame);
  if (n < 0) {
    last_errno_ = errno;
    return CanIo::kError;  // ENOBUFS (tx queue full) included: the frame was not sent
  }
  return static_cast<std::size_t>(n) == sizeof frame ? CanIo::kOk : CanIo::kError;
}

void UdpCanChannel::pack(const can_frame& f, std::uint8_t* wire) {
  const std::uint32_t id = f.can_id;
  fsw::store_be32(wire, id);
  wire[4] = f.can_dlc;
  wire[5] = wire[6] = wire[7] = 0;
  std::memcpy(wire + 8, f.data, 8);
}

bool UdpCanChannel::unpack(const std::uint8_t* wire, std::size_t len, can_frame& f) {
  if (len != kWireBytes || wire[4] > CAN_MAX_DLEN) return false;
  std::memset(&f, 0, sizeof f);
  f.can_id = fsw::load_be32(wire);
  f.can_dlc = wire[4];
  std::memcpy(f.data, wire + 8, 8);
  return true;
}

CanIo UdpCanChannel::open(const Endpoint& local, const Endpoint& peer) {
  peer_ = peer;
  return sock_.open(local) == NetStatus::kOk ? CanIo::kOk : CanIo::kNotOpen;
}

CanIo UdpCanChannel::read(can_frame& out) {
  std::uint8_t wire[kWireBytes + 1];
  std::size_t n = 0;
  Endpoint from{};
  const NetStatus st = sock_.recv_from(wire, sizeof wire, n, &from);
  if (st == NetStatus::kWouldBlock) return CanIo::kNoFrame;
  if (st == NetStatus::kNotOpen) return CanIo::kNotOpen;
  if (st == NetStatus::kError) return CanIo::kError;
  if (peer_.port != 0 && from != peer_) {
    ++foreign_drops_;  // only the configured bench peer may inject frames
    return CanIo::kBadFrame;
  }
  if (st == NetStatus::kTruncated || !unpack(wire, n, out)) return CanIo::kBadFrame;
  return CanIo::kOk;
}

CanIo UdpCanChannel::write(const can_frame& frame) {
  if (frame.can_dlc > CAN_MAX_DLEN) return CanIo::kBadFrame;
  std::uint8_t wire[kWireBytes];
  pack(frame, wire);
  const NetStatus st = sock_.send_to(peer_, wire, sizeof wire);
  if (st == NetStatus::kNotOpen) return CanIo::kNotOpen;
  return st == NetStatus::kOk ? CanIo::kOk : CanIo::kError;
}

}  // namespace plat

// Raw CAN frame transports. The flight software reads and writes `struct can_frame`
// (linux/can.h) through one of these:
//  - FdCanChannel: a file descriptor carrying whole can_frame structs per read/write. On a
//    board it is a PF_CAN raw socket (open_socketcan); in tests one end of a
//    socketpair(AF_UNIX, SOCK_SEQPACKET) -- the same read()/write() path.
//  - UdpCanChannel: frames encapsulated in UDP datagrams, for the bench when the kernel has
//    no SocketCAN (wire format in docs/operations.md, "UDP-encapsulated CAN").
#pragma once

#include <linux/can.h>

#include <cstddef>
#include <cstdint>

#include "plat/udp_socket.hpp"

namespace plat {

enum class CanIo : std::uint8_t {
  kOk = 0,
  kNoFrame = 1,   // nothing pending (non-blocking)
  kBadFrame = 2,  // short read, wrong size, dlc > 8: dropped and counted
  kError = 3,     // I/O error (peer gone, interface down); errno kept
  kNotOpen = 4,
};

const char* to_string(CanIo s);

class CanChannel {
 public:
  virtual ~CanChannel() = default;
  virtual CanIo read(can_frame& out) = 0;          // never blocks
  virtual CanIo write(const can_frame& frame) = 0;  // never blocks
  virtual bool is_open() const = 0;
  virtual int last_errno() const = 0;
};

class FdCanChannel final : public CanChannel {
 public:
  FdCanChannel() = default;
  ~FdCanChannel() override;
  FdCanChannel(const FdCanChannel&) = delete;
  FdCanChannel& operator=(const FdCanChannel&) = delete;

  // Opens a PF_CAN raw socket bound to interface ifname (e.g. "can0"), with error frames
  // enabled (bus-off, controller and protocol errors are delivered as CAN_ERR_FLAG frames).
  CanIo open_socketcan(const char* ifname);
  // Takes ownership of an fd that carries whole can_frame structs (a socketpair end in tests).
  // The fd is switched to non-blocking.
  CanIo adopt_fd(int fd);
  void close();

  CanIo read(can_frame& out) override;
  CanIo write(const can_frame& frame) override;
  bool is_open() const override { return fd_ >= 0; }
  int last_errno() const override { return last_errno_; }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  int last_errno_ = 0;
};

// 16-byte datagram per frame: can_id (u32 big-endian, with the CAN_*_FLAG bits), dlc (u8),
// 3 bytes zero, 8 data bytes. Peer address fixed at open; frames from other senders dropped.
class UdpCanChannel final : public CanChannel {
 public:
  static constexpr std::size_t kWireBytes = 16;
  CanIo open(const Endpoint& local, const Endpoint& peer);
  CanIo read(can_frame& out) override;
  CanIo write(const can_frame& frame) override;
  bool is_open() const override { return sock_.is_open(); }
  int last_errno() const override { return sock_.last_errno(); }
  std::uint16_t local_port() const { return sock_.local_port(); }
  std::uint32_t foreign_sender_drops() const { return foreign_drops_; }

  static void pack(const can_frame& f, std::uint8_t* wire);
  static bool unpack(const std::uint8_t* wire, std::size_t len, can_frame& f);

 private:
  UdpSocket sock_;
  Endpoint peer_{};
  std::uint32_t foreign_drops_ = 0;
};

}  // namespace plat

// libFuzzer: CAN frame decoding on both sides of the link. Input: a sequence of 16-byte
// records. Each is unpacked as the bench's UDP-encapsulated CAN wire format
// (UdpCanChannel::unpack), classified by the bench's decoder of flight frames
// (decode_fsw_frame), and delivered to the flight software's CanBus (IMU, ESC status, error
// frames, health state) through an in-memory channel.
#include <cstring>
#include <deque>

#include "fuzz_input.hpp"
#include "plat/bench_can.hpp"
#include "plat/can_bus.hpp"
#include "plat/can_channel.hpp"

namespace {
class StepClock final : public plat::TimeSource {
 public:
  std::uint64_t now_us() const override { return t_us; }
  std::uint64_t t_us = 1000000;
};

class QueueChannel final : public plat::CanChannel {
 public:
  plat::CanIo read(can_frame& out) override {
    if (q.empty()) return plat::CanIo::kNoFrame;
    out = q.front();
    q.pop_front();
    return plat::CanIo::kOk;
  }
  plat::CanIo write(const can_frame&) override { return plat::CanIo::kOk; }
  bool is_open() const override { return true; }
  int last_errno() const override { return 0; }
  std::deque<can_frame> q;
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  StepClock clock;
  QueueChannel ch;
  plat::CanBus bus(ch, clock);
  fsw::dev::ImuSample imu[8];
  const std::size_t n = size / plat::UdpCanChannel::kWireBytes;
  for (std::size_t i = 0; i < n && i < 256; ++i) {
    std::vector<std::uint8_t> wire(data + i * plat::UdpCanChannel::kWireBytes,
                                   data + (i + 1) * plat::UdpCanChannel::kWireBytes);
    can_frame f{};
    // The wire length varies with the record's first byte so short datagrams are tried too.
    const std::size_t len = (wire[0] & 0x80u) != 0 ? wire.size() : wire[0] % (wire.size() + 1);
    if (!plat::UdpCanChannel::unpack(wire.data(), len, f)) {
      std::memcpy(&f, wire.data(), sizeof f < wire.size() ? sizeof f : wire.size());  // raw frame instead
    }
    fsw::dev::AttitudeCommand cmd;
    (void)plat::can::decode_fsw_frame(f, cmd);
    ch.q.push_back(f);
    if ((i & 3u) == 3u) {
      bus.service();
      (void)bus.drain(imu, 8);
      clock.t_us += 2500;
    }
  }
  bus.service();
  (void)bus.drain(imu, 8);
  clock.t_us += 200000;  // long silence: the health state machine's timeouts
  bus.service();
  return 0;
}

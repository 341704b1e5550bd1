// libFuzzer: the UDP pose link (platform/linux/pose_udp). Input: a sequence of datagrams
// (fuzz_input.hpp) fed to the packet decoder and to the stream tracker (frame numbers,
// reorder, restart, staleness), with a mission clock that moves 5 ms per datagram.
#include "fuzz_input.hpp"
#include "plat/pose_udp.hpp"

namespace {
class StepClock final : public plat::TimeSource {
 public:
  std::uint64_t now_us() const override { return t_us; }
  std::uint64_t t_us = 1000000;
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  StepClock clock;
  plat::PoseUdpConfig cfg;
  plat::PoseStreamTracker tracker(clock, cfg);
  for (const std::vector<std::uint8_t>& d : fuzz_support::split_pieces(data, size, 64)) {
    plat::PosePacket p;
    (void)plat::decode_pose_packet(d.data(), d.size(), p);
    tracker.on_datagram(d.data(), d.size(), clock.t_us);
    fsw::dev::PoseSample s;
    (void)tracker.take(s);
    clock.t_us += 5000;
  }
  return 0;
}

// libFuzzer: the UDP camera link's chunk reassembly (platform/linux/camera_udp). Input: a
// sequence of datagrams (fuzz_input.hpp), each sent over loopback to a UdpCameraSource and
// taken in by grab(), as the flight software does every camera cycle. A 32 x 24 frame keeps
// chunk counts small enough that whole frames can be assembled from an input.
#include <cstdlib>

#include "fuzz_input.hpp"
#include "plat/camera_udp.hpp"
#include "plat/udp_socket.hpp"

namespace {
class StepClock final : public plat::TimeSource {
 public:
  std::uint64_t now_us() const override { return t_us; }
  std::uint64_t t_us = 1000000;
};

struct Rig {
  StepClock clock;
  plat::UdpCameraConfig cfg;
  plat::UdpCameraSource* cam = nullptr;
  plat::UdpSocket tx;
  Rig() {
    cfg.width = 32;
    cfg.height = 24;
    cam = new plat::UdpCameraSource(clock, cfg);
    if (cam->open() != plat::NetStatus::kOk || tx.open(plat::Endpoint::loopback(0), false) != plat::NetStatus::kOk) {
      std::abort();
    }
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Rig rig;
  static std::uint8_t pixels[32 * 24];
  const plat::Endpoint to = plat::Endpoint::loopback(rig.cam->local_port());
  for (const std::vector<std::uint8_t>& d : fuzz_support::split_pieces(data, size, 32)) {
    (void)rig.tx.send_to(to, d.data(), d.size());
  }
  fsw::dev::CameraFrameMeta meta;
  (void)rig.cam->grab(pixels, sizeof pixels, meta);  // drains every queued datagram
  rig.clock.t_us += 33000;
  return 0;
}

// libFuzzer: the UDP camera link's chunk reassembly (platform/linux/camera_udp). Input: at
// most 32 datagrams (fuzz_input.hpp, each a 2-byte little-endian length: a chunk is up to 1440
// bytes). When the sum of the input's bytes is a multiple of eight (one input in eight, whatever
// its ancestry in the corpus) the datagrams go over loopback to a UdpCameraSource and grab()
// receives them, as the flight software does every camera cycle; otherwise they are handed to
// the same source's reassembly (on_datagram, what grab() calls for each datagram it receives)
// and grab() then delivers what they completed: the socket costs two system calls per
// datagram, the direct path none. A 48 x 40 frame is two chunks (1400 + 520 bytes), so one
// input can complete frames, lose a chunk, repeat one or deliver a late one.
#include <cstdlib>

#include "fuzz_input.hpp"
#include "plat/camera_udp.hpp"
#include "plat/udp_socket.hpp"

namespace {
constexpr std::uint16_t kWidth = 48;
constexpr std::uint16_t kHeight = 40;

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
    cfg.width = kWidth;
    cfg.height = kHeight;
    cam = new plat::UdpCameraSource(clock, cfg);
    if (cam->open() != plat::NetStatus::kOk || tx.open(plat::Endpoint::loopback(0), false) != plat::NetStatus::kOk) {
      std::abort();
    }
  }
};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Rig rig;
  static std::uint8_t pixels[kWidth * kHeight];
  unsigned byte_sum = 0;
  for (std::size_t i = 0; i < size; ++i) byte_sum += data[i];
  const bool over_socket = (byte_sum & 7u) == 0;
  const plat::Endpoint to = plat::Endpoint::loopback(rig.cam->local_port());
  for (const std::vector<std::uint8_t>& d : fuzz_support::split_pieces(data, size, 32, 2)) {
    if (over_socket) {
      (void)rig.tx.send_to(to, d.data(), d.size());
    } else {
      rig.cam->on_datagram(d.data(), d.size(), rig.clock.now_us());
    }
  }
  fsw::dev::CameraFrameMeta meta;
  (void)rig.cam->grab(pixels, sizeof pixels, meta);  // drains every queued datagram
  rig.clock.t_us += 33000;
  return 0;
}

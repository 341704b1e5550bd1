// libFuzzer: the HIL bench's telemetry reader (plat::HilTelemetry), the parser of everything
// the bench takes from the flight software over UDP: AUTONOMY.STATUS, TOUCHDOWN.STATUS and
// VISION.WAYPOINT packets, their sequence counts (gaps), mode changes and touchdown edges.
// Input: datagrams, each a 2-byte little-endian length (the packets are longer than the
// one-byte prefix of fuzz_input.hpp allows) and that many bytes, read 5 ms apart.
#include <cstdint>
#include <vector>

#include "apps/autonomy/autonomy_app.hpp"
#include "hil_telemetry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  plat::HilTelemetry tm(autonomy::vision_waypoint_mid());
  std::uint64_t t_us = 1000000;
  std::size_t at = 0;
  for (int k = 0; k < 512 && at + 2 <= size; ++k) {
    const std::size_t n = static_cast<std::size_t>(data[at]) | (static_cast<std::size_t>(data[at + 1]) << 8);
    at += 2;
    const std::size_t take = n < size - at ? n : size - at;
    const std::vector<std::uint8_t> d(data + at, data + at + take);  // exact size: ASan sees overreads
    at += take;
    (void)tm.on_packet(d.data(), d.size(), t_us);
    t_us += 5000;
  }
  // Read back what a bench report reads, so a corrupt state is touched.
  for (std::size_t i = 0; i < tm.mode_mark_count(); ++i) (void)tm.mode_mark(i).mode;
  (void)plat::attribute_motor_cut(tm.witness(), true, false);
  (void)tm.status_gaps();
  (void)tm.touchdown_gaps();
  return 0;
}

// libFuzzer: the HIL bench's telemetry reader (plat::HilTelemetry), the parser of everything
// the bench takes from the flight software over UDP: AUTONOMY.STATUS, TOUCHDOWN.STATUS and
// VISION.WAYPOINT packets, their sequence counts (gaps), mode changes and touchdown edges.
// Input: at most 512 datagrams (fuzz_input.hpp), each a 2-byte little-endian length (the
// packets are longer than a one-byte length allows) and that many bytes, read 5 ms apart.
#include <cstdint>
#include <vector>

#include "apps/autonomy/autonomy_app.hpp"
#include "fuzz_input.hpp"
#include "hil_telemetry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  plat::HilTelemetry tm(autonomy::vision_waypoint_mid());
  std::uint64_t t_us = 1000000;
  for (const std::vector<std::uint8_t>& d : fuzz_support::split_pieces(data, size, 512, 2)) {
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

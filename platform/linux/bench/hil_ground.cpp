#include "hil_ground.hpp"

#include "apps/autonomy/autonomy_app.hpp"
#include "fsw/msg.hpp"

namespace plat {

HilGround::HilGround() : tlm_state_(autonomy::vision_waypoint_mid()) {}

bool HilGround::open(const HilGroundConfig& cfg) {
  cfg_ = cfg;
  if (cmd_.open(Endpoint::loopback(0)) != NetStatus::kOk) return false;
  if (tlm_.open(Endpoint::loopback(cfg.tlm_port)) != NetStatus::kOk) return false;
  (void)tlm_.set_recv_buffer(1 << 22);
  return true;
}

bool HilGround::send_autonomy_command(std::uint8_t fc) {
  autonomy::AutonomyNoArgCmd c{};
  fsw::init_cmd(c, autonomy::kAutonomyCmdMid, fc);
  return cmd_.send_to(cfg_.ci, &c, sizeof c) == NetStatus::kOk;
}

std::size_t HilGround::poll() {
  std::size_t got = 0;
  for (int i = 0; i < 512; ++i) {
    std::size_t n = 0;
    const NetStatus st = tlm_.recv_from(buf_, sizeof buf_, n, nullptr);
    if (st == NetStatus::kTruncated) {
      ++rejected_;
      continue;
    }
    if (st != NetStatus::kOk) break;  // would-block or error: nothing more to read now
    // One CCSDS packet per datagram (docs/ground.md); the header must agree.
    if (!tlm_state_.on_packet(buf_, n, now_us_)) {
      ++rejected_;
      continue;
    }
    ++got;
  }
  if (got > 0 && tlm_state_.have_touchdown() && tlm_state_.touchdown().fired != 0) newest_rule_saw_fired_ = true;
  return got;
}

}  // namespace plat

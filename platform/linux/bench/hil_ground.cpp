#include "hil_ground.hpp"

#include <cstring>

#include "apps/autonomy/autonomy_app.hpp"
#include "fsw/msg.hpp"

namespace plat {

bool HilGround::open(const HilGroundConfig& cfg) {
  cfg_ = cfg;
  modes_.reserve(256);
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

void HilGround::on_packet(const std::uint8_t* p, std::size_t n) {
  ++packets_;
  const fsw::MsgId mid = fsw::get_msg_id(p);
  if (mid == autonomy::kAutonomyStatusMid && n == sizeof(autonomy::AutonomyStatusPkt)) {
    const std::uint8_t prev = status_.mode;
    std::memcpy(&status_, p, sizeof status_);
    if (!have_status_ || status_.mode != prev) {
      ++mode_changes_;
      if (modes_.size() < modes_.capacity()) modes_.push_back(ModeMark{now_us_, status_.mode});
    }
    have_status_ = true;
  } else if (mid == touchdown::kTouchdownStatusMid && n == sizeof(touchdown::TouchdownStatusPkt)) {
    std::memcpy(&td_, p, sizeof td_);
    have_td_ = true;
  } else if (mid == autonomy::vision_waypoint_mid()) {
    ++waypoints_;
  }
}

std::size_t HilGround::poll() {
  std::size_t got = 0;
  for (int i = 0; i < 512; ++i) {
    std::size_t n = 0;
    const NetStatus st = tlm_.recv_from(buf_, sizeof buf_, n, nullptr);
    if (st != NetStatus::kOk) break;  // would-block, truncated or error: nothing more to use
    // One CCSDS packet per datagram (docs/ground.md); check the header agrees.
    if (n < 16 || fsw::get_total_length(buf_) != n) continue;
    on_packet(buf_, n);
    ++got;
  }
  return got;
}

}  // namespace plat

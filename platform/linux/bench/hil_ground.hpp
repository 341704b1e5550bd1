// The bench's stand-in for the ground station: sends the operator's commands to the flight
// software's command ingest (plain cFS commands; the bench tables allow them) and listens to
// its telemetry output for the packets the run report needs.
#pragma once

#include <cstdint>

#include "msg/autonomy_msgs.hpp"
#include "msg/touchdown_msgs.hpp"
#include "hil_telemetry.hpp"
#include "plat/udp_socket.hpp"

namespace plat {

struct HilGroundConfig {
  Endpoint ci{0x7F000001u, 1234};
  std::uint16_t tlm_port = 1235;
};

class HilGround {
 public:
  HilGround();
  bool open(const HilGroundConfig& cfg);
  bool send_autonomy_command(std::uint8_t fc);
  // Reads every pending telemetry datagram (bounded). Returns the number of packets.
  std::size_t poll();

  // Every packet read so far, edges latched per packet (hil_telemetry.hpp says why).
  const HilTelemetry& telemetry() const { return tlm_state_; }
  bool have_status() const { return tlm_state_.have_status(); }
  const autonomy::AutonomyStatusPkt& status() const { return tlm_state_.status(); }
  bool have_touchdown() const { return tlm_state_.have_touchdown(); }
  const touchdown::TouchdownStatusPkt& touchdown() const { return tlm_state_.touchdown(); }
  std::uint32_t waypoints_seen() const { return tlm_state_.waypoints_seen(); }
  std::uint64_t packets() const { return tlm_state_.packets(); }
  // Datagrams cut short by the receive buffer, or with a length the header disagrees with.
  std::uint32_t rejected() const { return rejected_; }
  void set_time(std::uint64_t t_us) { now_us_ = t_us; }
  // Whether a poll ever ended with a fired TOUCHDOWN.STATUS as its newest packet: what the
  // session-2 bench (newest packet per poll) would have seen. Kept as evidence in the summary.
  bool newest_rule_saw_fired() const { return newest_rule_saw_fired_; }
  std::uint16_t tlm_port() const { return tlm_.local_port(); }  // the bound port (config 0 = any)

 private:
  HilGroundConfig cfg_{};
  UdpSocket cmd_;
  UdpSocket tlm_;
  std::uint8_t buf_[2048] = {};
  HilTelemetry tlm_state_;
  std::uint32_t rejected_ = 0;
  std::uint64_t now_us_ = 0;
  bool newest_rule_saw_fired_ = false;
};

}  // namespace plat

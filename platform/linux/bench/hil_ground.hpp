// The bench's stand-in for the ground station: sends the operator's commands to the flight
// software's command ingest (plain cFS commands; the bench tables allow them) and listens to
// its telemetry output for the packets the run report needs.
#pragma once

#include <cstdint>
#include <vector>

#include "apps/autonomy/autonomy_msgs.hpp"
#include "apps/touchdown/touchdown_msgs.hpp"
#include "plat/udp_socket.hpp"

namespace plat {

struct HilGroundConfig {
  Endpoint ci{0x7F000001u, 1234};
  std::uint16_t tlm_port = 1235;
};

class HilGround {
 public:
  bool open(const HilGroundConfig& cfg);
  bool send_autonomy_command(std::uint8_t fc);
  // Reads every pending telemetry datagram (bounded). Returns the number of packets.
  std::size_t poll();

  bool have_status() const { return have_status_; }
  const autonomy::AutonomyStatusPkt& status() const { return status_; }
  bool have_touchdown() const { return have_td_; }
  const touchdown::TouchdownStatusPkt& touchdown() const { return td_; }
  std::uint32_t waypoints_seen() const { return waypoints_; }
  std::uint64_t packets() const { return packets_; }
  std::uint32_t mode_changes() const { return mode_changes_; }
  // Mode transitions seen, in order (for the report's timeline).
  struct ModeMark {
    std::uint64_t t_us;
    std::uint8_t mode;
  };
  const std::vector<ModeMark>& modes() const { return modes_; }
  void set_time(std::uint64_t t_us) { now_us_ = t_us; }

 private:
  void on_packet(const std::uint8_t* p, std::size_t n);

  HilGroundConfig cfg_{};
  UdpSocket cmd_;
  UdpSocket tlm_;
  std::uint8_t buf_[2048] = {};
  bool have_status_ = false;
  autonomy::AutonomyStatusPkt status_{};
  bool have_td_ = false;
  touchdown::TouchdownStatusPkt td_{};
  std::uint32_t waypoints_ = 0;
  std::uint64_t packets_ = 0;
  std::uint32_t mode_changes_ = 0;
  std::uint64_t now_us_ = 0;
  std::vector<ModeMark> modes_;
};

}  // namespace plat

// What the bench's ground learns from the flight software's telemetry, packet by packet.
//
// Why every packet and not the newest: telemetry output sends its queue in bursts (50 Hz, so
// about four 200 Hz TOUCHDOWN.STATUS packets per datagram burst) and the bench reads its socket
// every 5 ms or after a stall. TOUCHDOWN.STATUS.fired is latched only until autonomy disarms
// the monitor, which can be one 5 ms minor frame after the detection. Keeping only the newest
// packet of a burst can lose that window (the bench then reports "detected: no" for a landing
// the monitor did detect). Here the edges are latched as each packet arrives.
//
// No sockets, no clock: HilGround feeds it datagrams; unit tests feed it packet streams.
#pragma once

#include <cstddef>
#include <cstdint>

#include "msg/autonomy_msgs.hpp"
#include "msg/touchdown_msgs.hpp"

namespace plat {

// Who cut the motors, as far as the bench can tell (world truth + telemetry).
enum class MotorCutPath : std::uint8_t {
  kNotCut = 0,              // the world's motors were still armed at the end
  kMonitorFinalDescent,     // touchdown monitor fired in final descent (the nominal landing)
  kMonitorApproachContact,  // monitor fired in approach: contact before the drop (early contact)
  kMonitorOther,            // monitor fired in another armed mode (land here, emergency land)
  kWithoutDetection,        // the world was disarmed but no TOUCHDOWN.STATUS ever said fired
};
const char* to_string(MotorCutPath p);

struct TouchdownWitness {
  bool fired_seen = false;         // some TOUCHDOWN.STATUS had fired = 1
  std::uint64_t seen_at_us = 0;    // bench time the first such packet was read
  std::uint64_t fire_time_us = 0;  // its fire_time_us (flight software clock)
  std::uint8_t mode_at_fire = 0xFF;  // autonomy mode of the last AUTONOMY.STATUS before it (0xFF: none)
  bool motor_cut_seen = false;     // some TOUCHDOWN.STATUS had motor_cut = 1
  std::uint32_t fired_packets = 0; // how many packets said fired (1 = a one-frame window)
};

class HilTelemetry {
 public:
  static constexpr std::size_t kMaxModeMarks = 256;
  struct ModeMark {
    std::uint64_t t_us;  // bench time the packet was read
    std::uint8_t mode;
  };

  explicit HilTelemetry(fsw::MsgId waypoint_mid) : waypoint_mid_(waypoint_mid) {}

  // One CCSDS packet of n bytes read at bench time t_us. Returns false (counted) when the
  // datagram is not one whole packet.
  bool on_packet(const std::uint8_t* p, std::size_t n, std::uint64_t t_us);

  bool have_status() const { return have_status_; }
  const autonomy::AutonomyStatusPkt& status() const { return status_; }
  bool have_touchdown() const { return have_td_; }
  const touchdown::TouchdownStatusPkt& touchdown() const { return td_; }
  const TouchdownWitness& witness() const { return witness_; }
  // Every autonomy mode change in arrival order (bounded; overflow counted).
  std::size_t mode_mark_count() const { return n_modes_; }
  const ModeMark& mode_mark(std::size_t i) const { return modes_[i]; }
  std::uint32_t mode_marks_dropped() const { return modes_dropped_; }
  std::uint32_t waypoints_seen() const { return waypoints_; }
  std::uint64_t packets() const { return packets_; }
  std::uint32_t malformed() const { return malformed_; }
  // Sequence-count gaps in AUTONOMY.STATUS and TOUCHDOWN.STATUS (both are routed at full rate,
  // so a gap is a packet lost between the bus and this process).
  std::uint32_t status_gaps() const { return status_gaps_; }
  std::uint32_t touchdown_gaps() const { return td_gaps_; }

 private:
  void on_status(const std::uint8_t* p, std::uint64_t t_us);
  void on_touchdown(const std::uint8_t* p, std::uint64_t t_us);
  static std::uint32_t gap(bool have, std::uint16_t prev, std::uint16_t now);

  fsw::MsgId waypoint_mid_;
  bool have_status_ = false;
  autonomy::AutonomyStatusPkt status_{};
  bool have_td_ = false;
  touchdown::TouchdownStatusPkt td_{};
  TouchdownWitness witness_{};
  ModeMark modes_[kMaxModeMarks] = {};
  std::size_t n_modes_ = 0;
  std::uint32_t modes_dropped_ = 0;
  std::uint32_t waypoints_ = 0;
  std::uint64_t packets_ = 0;
  std::uint32_t malformed_ = 0;
  std::uint16_t status_seq_ = 0, td_seq_ = 0;
  std::uint32_t status_gaps_ = 0, td_gaps_ = 0;
};

// The cut path from the witness and the world: was_armed / armed_at_end are the world's motors.
MotorCutPath attribute_motor_cut(const TouchdownWitness& w, bool was_armed, bool armed_at_end);

}  // namespace plat

#include "hil_telemetry.hpp"

#include <cstring>

#include "apps/autonomy/mission_types.hpp"
#include "fsw/msg.hpp"

namespace plat {

namespace {
constexpr std::uint16_t kSeqModulo = 1u << 14;  // CCSDS sequence count is 14 bits
constexpr std::size_t kMinPacketBytes = 16;     // a telemetry header
}  // namespace

const char* to_string(MotorCutPath p) {
  switch (p) {
    case MotorCutPath::kNotCut: return "not_cut";
    case MotorCutPath::kMonitorFinalDescent: return "touchdown_monitor_final_descent";
    case MotorCutPath::kMonitorApproachContact: return "touchdown_monitor_approach_contact";
    case MotorCutPath::kMonitorOther: return "touchdown_monitor_other_mode";
    case MotorCutPath::kWithoutDetection: return "cut_without_touchdown_detection";
  }
  return "unknown";
}

std::uint32_t HilTelemetry::gap(bool have, std::uint16_t prev, std::uint16_t now) {
  if (!have) return 0;
  const std::uint16_t d = static_cast<std::uint16_t>((now - prev - 1u) & (kSeqModulo - 1u));
  return d;
}

bool HilTelemetry::on_packet(const std::uint8_t* p, std::size_t n, std::uint64_t t_us) {
  if (p == nullptr || n < kMinPacketBytes || fsw::get_total_length(p) != n) {
    ++malformed_;
    return false;
  }
  ++packets_;
  const fsw::MsgId mid = fsw::get_msg_id(p);
  if (mid == autonomy::kAutonomyStatusMid && n == sizeof(autonomy::AutonomyStatusPkt)) {
    on_status(p, t_us);
  } else if (mid == touchdown::kTouchdownStatusMid && n == sizeof(touchdown::TouchdownStatusPkt)) {
    on_touchdown(p, t_us);
  } else if (mid == waypoint_mid_) {
    ++waypoints_;
  }
  return true;
}

void HilTelemetry::on_status(const std::uint8_t* p, std::uint64_t t_us) {
  const std::uint16_t seq = fsw::get_sequence(p);
  status_gaps_ += gap(have_status_, status_seq_, seq);
  status_seq_ = seq;
  const std::uint8_t prev = status_.mode;
  std::memcpy(&status_, p, sizeof status_);
  if (!have_status_ || status_.mode != prev) {
    if (n_modes_ < kMaxModeMarks) {
      modes_[n_modes_++] = ModeMark{t_us, status_.mode};
    } else {
      ++modes_dropped_;
    }
  }
  have_status_ = true;
}

void HilTelemetry::on_touchdown(const std::uint8_t* p, std::uint64_t t_us) {
  const std::uint16_t seq = fsw::get_sequence(p);
  td_gaps_ += gap(have_td_, td_seq_, seq);
  td_seq_ = seq;
  std::memcpy(&td_, p, sizeof td_);
  have_td_ = true;
  if (td_.motor_cut != 0) witness_.motor_cut_seen = true;
  if (td_.fired == 0) return;
  ++witness_.fired_packets;
  if (witness_.fired_seen) return;
  witness_.fired_seen = true;
  witness_.seen_at_us = t_us;
  witness_.fire_time_us = td_.fire_time_us;
  // Packets keep bus order through telemetry output and loopback UDP, so the newest status
  // read before this one is the mode the monitor fired in.
  witness_.mode_at_fire = have_status_ ? status_.mode : 0xFF;
}

MotorCutPath attribute_motor_cut(const TouchdownWitness& w, bool was_armed, bool armed_at_end) {
  if (!was_armed || armed_at_end) return MotorCutPath::kNotCut;
  if (!w.fired_seen) return MotorCutPath::kWithoutDetection;
  const auto m = static_cast<autonomy::Mode>(w.mode_at_fire);
  if (m == autonomy::Mode::kFinalDescent) return MotorCutPath::kMonitorFinalDescent;
  if (m == autonomy::Mode::kApproach) return MotorCutPath::kMonitorApproachContact;
  return MotorCutPath::kMonitorOther;
}

}  // namespace plat

#include "heartbeat_app.hpp"

#include <cstdio>
#include <cstring>

namespace heartbeat {

void register_messages(fsw::MessageDictionary& dict) {
  // Refused descriptions are counted by the dictionary; the executive then does not start us.
  fsw::add_tlm<HkPacket>(dict, "HEARTBEAT.HK", kHkMid, "Heartbeat housekeeping");
  fsw::add_tlm<BeatPacket>(dict, "HEARTBEAT.BEAT", kBeatMid, "One beat (every beat_divisor cycles)");
  fsw::add_cmd<SetLabelCmd>(dict, "HEARTBEAT.SET_LABEL", kCmdMid, kFcSetLabel, "Change the beat label");
}

void HeartbeatApp::apply_params(const Params& p, const Params*) {
  logic_.configure(p);
  set_hk_every_cycles(static_cast<std::uint32_t>(p.hk_divisor));
}

fsw::Status HeartbeatApp::start(fsw::AppContext&) {
  // The example app reports its start-up table the way the base reports a ground one.
  event(fsw::kEvtTableActivated, fsw::EventType::kInfo, "table activated, crc 0x%08X", table().crc());
  event(kEvtInit, fsw::EventType::kInfo, "initialized, %.3g Hz, beat every %lld cycle(s), table crc 0x%08X",
        params().nominal_rate_hz, static_cast<long long>(params().beat_divisor), table().crc());
  return fsw::Status::kOk;
}

void HeartbeatApp::step(std::uint64_t now_us) {
  const StepResult r = logic_.step(now_us);
  if (r.late) event(kEvtLate, fsw::EventType::kError, "late cycle: %u us since the previous one", r.interval_us);
  if (!r.beat) return;
  fsw::init_tlm(beat_, kBeatMid);
  fsw::set_timestamp_us(&beat_, now_us);
  beat_.beat_number = logic_.beats();
  beat_.interval_us = r.interval_us;
  std::snprintf(beat_.label, sizeof beat_.label, "%s", logic_.params().label);
  (void)ctx_->sb->publish(&beat_, sizeof beat_);
  if (logic_.params().beat_events) event(kEvtBeat, fsw::EventType::kInfo, "%s beat %u", logic_.params().label, logic_.beats());
}

void HeartbeatApp::publish_hk(std::uint64_t now_us) {
  fsw::init_tlm(hk_, kHkMid);
  fsw::set_timestamp_us(&hk_, now_us);
  fill_hk_common(hk_.common, table().crc());
  hk_.cycles = logic_.cycles();
  hk_.beats = logic_.beats();
  hk_.late_cycles = logic_.late_cycles();
  hk_.last_interval_us = logic_.last_interval_us();
  hk_.max_interval_us = logic_.max_interval_us();
  hk_.table_loads = table().load_count();
  hk_.table_rejects = table().reject_count();
  (void)ctx_->sb->publish(&hk_, sizeof hk_);
}

std::size_t HeartbeatApp::command_length(std::uint8_t fc) const { return fc == kFcSetLabel ? sizeof(SetLabelCmd) : 0; }

bool HeartbeatApp::handle_command(std::uint8_t fc, const void* packet, std::size_t) {
  if (fc != kFcSetLabel) return false;
  SetLabelCmd c;
  std::memcpy(&c, packet, sizeof c);
  // The label must be NUL-terminated inside its field and non-empty.
  if (c.label[0] == '\0' || std::memchr(c.label, '\0', sizeof c.label) == nullptr) {
    event(kEvtLabel, fsw::EventType::kError, "set label: empty or unterminated");
    return false;
  }
  Params p = logic_.params();
  std::snprintf(p.label, sizeof p.label, "%s", c.label);
  logic_.configure(p);
  event(kEvtLabel, fsw::EventType::kInfo, "label set to '%s'", p.label);
  return true;
}

std::unique_ptr<fsw::App> make_app() { return std::make_unique<HeartbeatApp>(); }

}  // namespace heartbeat

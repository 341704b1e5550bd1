// Heartbeat app messages: the model every app copies (ids from docs/conventions.md).
#pragma once

#include <cstdint>

#include "fsw/app.hpp"
#include "fsw/msg.hpp"

namespace heartbeat {

constexpr std::uint16_t kApid = 0x010;
constexpr fsw::MsgId kCmdMid = fsw::make_cmd_mid(kApid);  // 0x1810
constexpr fsw::MsgId kHkMid = fsw::make_tlm_mid(kApid);   // 0x0810
constexpr fsw::MsgId kBeatMid = fsw::make_tlm_mid(kApid + 1);  // 0x0811

// Function codes (0 = no-op, 1 = reset counters are common to every app). Tables are loaded,
// activated and dumped through the executive's table service (EXEC.TABLE_*), for every app.
constexpr std::uint8_t kFcSetLabel = 4;    // change the beat label (no table reload)

constexpr std::size_t kLabelMax = 32;

struct NoArgsCmd {
  fsw::CmdHeader hdr;
};

struct SetLabelCmd {
  fsw::CmdHeader hdr;
  char label[kLabelMax];
};

struct HkPacket {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint32_t cycles;
  std::uint32_t beats;
  std::uint32_t late_cycles;         // cycle interval beyond the table's tolerance
  std::uint32_t last_interval_us;
  std::uint32_t max_interval_us;
  std::uint32_t table_loads;
  std::uint32_t table_rejects;
  std::uint32_t spare;
};

struct BeatPacket {
  fsw::TlmHeader hdr;
  std::uint32_t beat_number;
  std::uint32_t interval_us;
  char label[kLabelMax];
};

void register_messages(fsw::MessageDictionary& dict);

}  // namespace heartbeat

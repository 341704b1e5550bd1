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

FSW_CMD_NO_ARGS(NoArgsCmd);

#define HEARTBEAT_SET_LABEL_CMD(F, A, R, P, M, D) \
  A(char, label, kLabelMax, "", "new label, 1..31 characters")
FSW_CMD_PACKET(SetLabelCmd, HEARTBEAT_SET_LABEL_CMD);

#define HEARTBEAT_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, cycles, "", "scheduled cycles run") \
  F(std::uint32_t, beats, "", "beats published") \
  F(std::uint32_t, late_cycles, "", "cycles later than the table's tolerance") \
  F(std::uint32_t, last_interval_us, "us", "interval between the last two cycles") \
  F(std::uint32_t, max_interval_us, "us", "largest interval since reset") \
  F(std::uint32_t, table_loads, "", "tables validated") \
  F(std::uint32_t, table_rejects, "", "tables rejected") \
  P(std::uint32_t, spare, 1)
FSW_HK_PACKET(HkPacket, HEARTBEAT_HK_PACKET);

#define HEARTBEAT_BEAT_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, beat_number, "", "beat counter") \
  F(std::uint32_t, interval_us, "us", "interval since the previous cycle") \
  A(char, label, kLabelMax, "", "label from the table")
FSW_TLM_PACKET(BeatPacket, HEARTBEAT_BEAT_PACKET);

void register_messages(fsw::MessageDictionary& dict);

}  // namespace heartbeat

// logger app messages and ids (block 0x18A0 / 0x08A0, docs/conventions.md).
#pragma once

#include <cstdint>

#include "fsw/app.hpp"
#include "fsw/msg.hpp"

namespace logger {

constexpr std::uint16_t kApid = 0x0A0;
constexpr fsw::MsgId kCmdMid = fsw::make_cmd_mid(kApid);  // 0x18A0
constexpr fsw::MsgId kHkMid = fsw::make_tlm_mid(kApid);   // 0x08A0

// Function codes (0 no-op and 1 reset counters are common to every app).
constexpr std::uint8_t kFcStart = 2;  // resume recording
constexpr std::uint8_t kFcStop = 3;   // pause recording (files stay closed-consistent)

FSW_CMD_NO_ARGS(NoArgsCmd);

#define LOGGER_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint8_t, recording, "", "1 while recording") \
  F(std::uint8_t, store_open, "", "0 if the log directory could not be opened") \
  P(std::uint16_t, spare, 1) \
  F(std::uint32_t, packets_written, "", "telemetry packets recorded") \
  F(std::uint32_t, frames_written, "", "camera frames recorded") \
  F(std::uint32_t, write_errors, "", "failed writes (disk full, I/O error)") \
  F(std::uint32_t, units_deleted, "", "oldest files/segments deleted to respect the cap") /* oldest files/segments removed to respect max_total_mb */ \
  F(std::uint32_t, rejected_oversize, "", "records too large for a file") \
  F(std::uint32_t, frames_missed, "", "frames recycled before they could be retained") /* frames the pool recycled before the logger could retain them */ \
  F(std::uint32_t, pipe_errors, "", "bus receive errors") \
  F(std::uint64_t, bytes_used, "B", "bytes on disk in this session") \
  F(std::uint64_t, bytes_cap, "B", "max_total_mb in bytes")
FSW_HK_PACKET(HkPacket, LOGGER_HK_PACKET);

enum EventId : std::uint16_t {
  kEvtInit = 10,
  kEvtStoreFailed = 11,
  kEvtWriteError = 12,
  kEvtStarted = 13,
  kEvtStopped = 14,
  kEvtTableActivated = 15,  // what a ground table changed (the base reports the activation itself)
};

void register_messages(fsw::MessageDictionary& dict);

}  // namespace logger

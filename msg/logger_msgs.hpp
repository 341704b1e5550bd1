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

struct NoArgsCmd {
  fsw::CmdHeader hdr;
};

struct HkPacket {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint8_t recording;        // 1 while recording
  std::uint8_t store_open;       // 0 when the log directory could not be created
  std::uint16_t spare;
  std::uint32_t packets_written;
  std::uint32_t frames_written;
  std::uint32_t write_errors;
  std::uint32_t units_deleted;   // oldest files/segments removed to respect max_total_mb
  std::uint32_t rejected_oversize;
  std::uint32_t frames_missed;   // frames the pool recycled before the logger could retain them
  std::uint32_t pipe_errors;
  std::uint64_t bytes_used;
  std::uint64_t bytes_cap;
};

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

// ci (command ingest) messages and ids: block 0x1880 / 0x0880 (docs/conventions.md).
#pragma once

#include <cstddef>
#include <cstdint>

#include <fsw/app.hpp>
#include <fsw/msg.hpp>

namespace ci {

constexpr fsw::MsgId kCiCmdMid = fsw::make_cmd_mid(0x80);  // 0x1880
constexpr fsw::MsgId kCiHkMid = fsw::make_tlm_mid(0x80);   // 0x0880

// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;

// Event ids (1..9 belong to the fsw::App base class).
enum CiEventId : std::uint16_t {
  kEvtStarted = 10,
  kEvtSocketError = 11,
  kEvtKeyError = 12,
  kEvtCounterError = 13,
  kEvtTableError = 14,
  kEvtPublishError = 15,
  kEvtBenchUnauthenticated = 16,
  kEvtCatalogOverflow = 17,
  kEvtKernelDrops = 18,  // the uplink queue overflowed since the last housekeeping
  kEvtTableActivated = 19,  // a ground-activated table taken at the cycle start
  // A rejected uplink packet raises kEvtRejectBase + reason (so each reason is rate-limited
  // on its own by the event service: a flood of one kind cannot hide another).
  kEvtRejectBase = 20,
};

struct CiHkPkt {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint32_t packets_received;   // datagrams read from the socket
  std::uint32_t commands_accepted;  // validated and published onto the bus
  std::uint32_t commands_rejected;  // sum of the rej_* counters
  std::uint32_t rej_too_short;
  std::uint32_t rej_too_long;
  std::uint32_t rej_bad_header;
  std::uint32_t rej_length_mismatch;
  std::uint32_t rej_unknown_msg_id;
  std::uint32_t rej_bad_checksum;
  std::uint32_t rej_not_authenticated;
  std::uint32_t rej_unknown_key;
  std::uint32_t rej_bad_mac;
  std::uint32_t rej_replay;
  std::uint32_t rej_bad_function_code;
  std::uint32_t rej_bad_arg_length;
  std::uint32_t publish_errors;          // bus refused a validated command
  std::uint32_t socket_errors;
  std::uint32_t counter_persist_errors;  // last accepted counter could not be saved
  std::uint32_t cycle_budget_hits;       // cycles that stopped at max_packets_per_cycle
  std::uint64_t last_auth_counter;
  std::uint16_t port;
  std::uint8_t auth_required;   // 1: flight rule, every command must be signed
  std::uint8_t socket_open;
  std::uint8_t keys_loaded;
  std::uint8_t spare[3];
  // Datagrams the kernel dropped because the socket queue was full (SO_RXQ_OVFL): what a
  // flood costs beyond max_packets_per_cycle, since the rest is left queued in the kernel.
  std::uint32_t kernel_drops;
  std::uint32_t spare2;
};

struct CiNoArgCmd {
  fsw::CmdHeader hdr;
};

}  // namespace ci

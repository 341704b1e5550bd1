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
  kEvtPublishError = 15,
  kEvtBenchUnauthenticated = 16,
  kEvtCatalogOverflow = 17,
  kEvtKernelDrops = 18,  // the uplink queue overflowed since the last housekeeping
  kEvtTableActivated = 19,  // what a ground table changed (the base reports the activation itself)
  // A rejected uplink packet raises kEvtRejectBase + reason (so each reason is rate-limited
  // on its own by the event service: a flood of one kind cannot hide another).
  kEvtRejectBase = 20,
};

#define CI_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, packets_received, "", "uplink datagrams read") /* datagrams read from the socket */ \
  F(std::uint32_t, commands_accepted, "", "uplink commands validated and published") /* validated and published onto the bus */ \
  F(std::uint32_t, commands_rejected, "", "uplink datagrams rejected (all reasons)") /* sum of the rej_* counters */ \
  F(std::uint32_t, rej_too_short, "", "rejected: shorter than a command header") \
  F(std::uint32_t, rej_too_long, "", "rejected: longer than max_packet_bytes") \
  F(std::uint32_t, rej_bad_header, "", "rejected: not a CCSDS command header") \
  F(std::uint32_t, rej_length_mismatch, "", "rejected: length field vs bytes received") \
  F(std::uint32_t, rej_unknown_msg_id, "", "rejected: unknown message id") \
  F(std::uint32_t, rej_bad_checksum, "", "rejected: checksum") \
  F(std::uint32_t, rej_not_authenticated, "", "rejected: no authentication trailer") \
  F(std::uint32_t, rej_unknown_key, "", "rejected: unknown key id") \
  F(std::uint32_t, rej_bad_mac, "", "rejected: wrong HMAC") \
  F(std::uint32_t, rej_replay, "", "rejected: replayed or old counter") \
  F(std::uint32_t, rej_bad_function_code, "", "rejected: unknown function code") \
  F(std::uint32_t, rej_bad_arg_length, "", "rejected: argument length") \
  F(std::uint32_t, publish_errors, "", "validated commands the bus refused") \
  F(std::uint32_t, socket_errors, "", "socket open/receive errors") \
  F(std::uint32_t, counter_persist_errors, "", "failures saving the anti-replay counter") /* last accepted counter could not be saved */ \
  F(std::uint32_t, cycle_budget_hits, "", "cycles that hit max_packets_per_cycle") \
  F(std::uint64_t, last_auth_counter, "", "last accepted authentication counter") \
  F(std::uint16_t, port, "", "UDP command port") \
  F(std::uint8_t, auth_required, "", "1 if every command must be signed") \
  F(std::uint8_t, socket_open, "", "1 if the command socket is open") \
  F(std::uint8_t, keys_loaded, "", "number of authentication keys loaded") \
  P(std::uint8_t, spare, 3) \
  /* SO_RXQ_OVFL: what a flood costs beyond max_packets_per_cycle (the rest stays queued in the kernel) */ \
  F(std::uint32_t, kernel_drops, "", "uplink datagrams the kernel dropped (socket queue full)") \
  P(std::uint32_t, spare2, 1)
FSW_HK_PACKET(CiHkPkt, CI_HK_PACKET);

FSW_CMD_NO_ARGS(CiNoArgCmd);

}  // namespace ci

// to (telemetry output) messages and ids: block 0x1890 / 0x0890 (docs/conventions.md).
//
// TO.IMAGE_SEGMENT (0x0891) is the diagnostic-image downlink format: whoever owns an image
// (vision) encodes it with to::ImageDownlink (to_image.hpp) and publishes the segments on the
// bus; TO routes them to the ground like any other telemetry, and `gnd images DIR`
// reassembles them.
#pragma once

#include <cstdint>

#include <fsw/app.hpp>
#include <fsw/msg.hpp>

#include "to_image.hpp"

namespace to {

constexpr fsw::MsgId kToCmdMid = fsw::make_cmd_mid(0x90);           // 0x1890
constexpr fsw::MsgId kToHkMid = fsw::make_tlm_mid(0x90);            // 0x0890
constexpr fsw::MsgId kToImageSegmentMid = fsw::make_tlm_mid(0x91);  // 0x0891

constexpr std::uint8_t kFcNoop = 0;
constexpr std::uint8_t kFcResetCounters = 1;

enum ToEventId : std::uint16_t {
  kEvtStarted = 10,
  kEvtSocketError = 11,
  kEvtRouteError = 12,
  kEvtSendError = 13,
  kEvtTableActivated = 14,  // a ground-activated table taken at the cycle start
  kEvtTableRefused = 15,    // a ground-activated table that cannot be applied while running
};

struct ToHkPkt {
  fsw::TlmHeader hdr;
  fsw::AppHkCommon common;
  std::uint32_t packets_forwarded;  // sent to the ground
  std::uint32_t rate_dropped;       // held back by a route's rate limit (not an error)
  std::uint32_t unrouted;           // received but not in the route table
  std::uint32_t send_errors;        // socket refused the datagram
  std::uint32_t pipe_packets;       // read from the bus pipe
  std::uint16_t route_count;
  std::uint16_t ground_port;
  std::uint32_t ground_address;     // IPv4, host order
  std::uint8_t socket_open;
  std::uint8_t spare[7];
};

struct ToNoArgCmd {
  fsw::CmdHeader hdr;
};

}  // namespace to

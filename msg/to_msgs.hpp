// to (telemetry output) messages and ids: block 0x1890 / 0x0890 (docs/conventions.md).
//
// TO.IMAGE_SEGMENT (0x0891) is the diagnostic-image downlink format: whoever owns an image
// (vision) encodes it with to::ImageDownlink (apps/to/to_image.hpp) and publishes the segments on the
// bus; TO routes them to the ground like any other telemetry, and `gnd images DIR`
// reassembles them.
#pragma once

#include <cstddef>
#include <cstdint>

#include <fsw/app.hpp>
#include <fsw/msg.hpp>

namespace to {

// Diagnostic-image downlink segments (apps/to/to_image.hpp splits and reassembles them).
constexpr std::size_t kSegmentDataBytes = 960;
constexpr std::size_t kMaxSegments = 64;  // one bit each in a 64-bit received mask
constexpr std::size_t kMaxImageBytes = kSegmentDataBytes * kMaxSegments;

// TO.IMAGE_SEGMENT payload (host byte order, like every payload; see fsw/msg.hpp).
struct ImageSegmentPkt {
  fsw::TlmHeader hdr;
  std::uint32_t image_id;
  std::uint32_t image_bytes;     // size of the whole JPEG
  std::uint16_t segment_index;   // 0 .. segment_count-1
  std::uint16_t segment_count;
  std::uint16_t data_bytes;      // valid bytes in data[]
  std::uint16_t spare;
  std::uint8_t data[kSegmentDataBytes];
};
static_assert(sizeof(ImageSegmentPkt) <= fsw::kMaxPacketSize, "segment fits a bus packet");

constexpr fsw::MsgId kToCmdMid = fsw::make_cmd_mid(0x90);           // 0x1890
constexpr fsw::MsgId kToHkMid = fsw::make_tlm_mid(0x90);            // 0x0890
constexpr fsw::MsgId kToImageSegmentMid = fsw::make_tlm_mid(0x91);  // 0x0891

// NOOP and RESET_COUNTERS are the base class's common commands (fsw/app.hpp).
using fsw::kFcNoop;
using fsw::kFcResetCounters;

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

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
#define TO_IMAGE_SEGMENT_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, image_id, "", "diagnostic image number") \
  F(std::uint32_t, image_bytes, "bytes", "size of the whole JPEG") \
  F(std::uint16_t, segment_index, "", "this segment, 0-based") /* 0 .. segment_count-1 */ \
  F(std::uint16_t, segment_count, "", "segments in the image") \
  F(std::uint16_t, data_bytes, "bytes", "valid bytes in data") \
  P(std::uint16_t, spare, 1) \
  A(std::uint8_t, data, kSegmentDataBytes, "", "JPEG bytes of this segment")
FSW_TLM_PACKET(ImageSegmentPkt, TO_IMAGE_SEGMENT_PACKET);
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
  kEvtTableActivated = 14,  // what a ground table changed (the base reports the activation itself)
};

#define TO_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, packets_forwarded, "", "packets sent to the ground") \
  F(std::uint32_t, rate_dropped, "", "packets held back by a route's rate limit") \
  F(std::uint32_t, unrouted, "", "packets received that no route takes") /* received but not in the route table */ \
  F(std::uint32_t, send_errors, "", "datagrams the socket refused") \
  F(std::uint32_t, pipe_packets, "", "packets read from the bus") \
  F(std::uint16_t, route_count, "", "active routes") \
  F(std::uint16_t, ground_port, "", "ground UDP port") \
  F(std::uint32_t, ground_address, "", "ground IPv4 address (host order)") \
  F(std::uint8_t, socket_open, "", "1 if the telemetry socket is open") \
  P(std::uint8_t, spare, 7)
FSW_HK_PACKET(ToHkPkt, TO_HK_PACKET);

FSW_CMD_NO_ARGS(ToNoArgCmd);

}  // namespace to

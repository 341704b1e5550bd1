// Image segments read through the dictionary: any telemetry packet that describes image_id,
// a segment index and count, the image's total bytes and the segment's valid bytes
// (TO.IMAGE_SEGMENT, vision's VISION.DIAG) reassembles the same way (gnd images, gnd serve).
#pragma once

#include <cstddef>
#include <cstdint>

#include <fsw/msg.hpp>

#include "to_image.hpp"

namespace gnd {

// Fills v from packet p if d describes an image segment and the packet is complete.
bool segment_from_packet(const fsw::MessageDesc& d, const std::uint8_t* p, std::size_t len, to::SegmentView& v);

}  // namespace gnd

// Diagnostic-image downlink: a JPEG split into sequenced telemetry segments, and the
// reassembly the ground does. A lost segment loses that image only: every segment says
// which image it belongs to, where it goes and how many there are, so the next image
// reassembles on its own.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "msg/to_msgs.hpp"

namespace to {


// Flight side: holds one JPEG (copied into a buffer reserved at start-up) and hands out its
// segments a few per cycle, so an image never bursts the downlink.
class ImageSegmenter {
 public:
  ImageSegmenter() = default;
  // False (image skipped, counted) if empty or larger than kMaxImageBytes.
  bool begin(std::uint32_t image_id, const std::uint8_t* jpeg, std::size_t len);
  bool busy() const { return next_ < count_; }
  // Fills the next segment's payload (header left to the caller: mid and time stamp).
  bool next(ImageSegmentPkt& pkt);
  std::uint32_t images_started() const { return started_; }
  std::uint32_t images_rejected() const { return rejected_; }

 private:
  std::array<std::uint8_t, kMaxImageBytes> buf_{};
  std::size_t len_ = 0;
  std::uint32_t image_id_ = 0;
  std::uint16_t count_ = 0;
  std::uint16_t next_ = 0;
  std::uint32_t started_ = 0;
  std::uint32_t rejected_ = 0;
};

enum class SegmentResult : std::uint8_t {
  kStored,     // kept; image not complete yet
  kComplete,   // this segment completed an image: call image()
  kDuplicate,  // already had it
  kMalformed,  // index/count/size inconsistent: dropped
};

// One segment, whatever packet layout carried it (TO.IMAGE_SEGMENT with 960-byte segments,
// or VISION.DIAG with 800-byte ones): every segment except the last is full.
struct SegmentView {
  std::uint32_t image_id = 0;
  std::uint32_t image_bytes = 0;
  std::uint16_t segment_index = 0;
  std::uint16_t segment_count = 0;
  std::uint16_t data_bytes = 0;
  std::size_t segment_capacity = kSegmentDataBytes;  // bytes in a full segment
  const std::uint8_t* data = nullptr;
};

// Ground side. A few images can be in flight at once; when a new one needs a slot, the
// oldest incomplete image is given up and counted as lost.
class ImageReassembler {
 public:
  static constexpr std::size_t kSlots = 4;
  SegmentResult add(const ImageSegmentPkt& pkt);
  SegmentResult add(const SegmentView& seg);
  // The image completed by the last kComplete result.
  const std::uint8_t* image() const { return done_data_; }
  std::size_t image_bytes() const { return done_len_; }
  std::uint32_t image_id() const { return done_id_; }
  std::uint32_t images_complete() const { return complete_; }
  std::uint32_t images_lost() const { return lost_; }
  // Counts every image still incomplete as lost (end of a recording or session).
  void flush();

 private:
  struct Slot {
    bool used = false;
    std::uint32_t id = 0;
    std::uint32_t bytes = 0;
    std::uint16_t count = 0;
    std::size_t capacity = 0;
    std::uint64_t received = 0;
    std::uint64_t age = 0;
    std::vector<std::uint8_t> data;
  };
  Slot* slot_for(const SegmentView& seg);
  std::array<Slot, kSlots> slots_{};
  std::vector<std::uint8_t> done_;
  const std::uint8_t* done_data_ = nullptr;
  std::size_t done_len_ = 0;
  std::uint32_t done_id_ = 0;
  std::uint32_t complete_ = 0;
  std::uint32_t lost_ = 0;
  std::uint64_t clock_ = 0;
};

}  // namespace to

namespace to {

// Diagnostic-image producer side: JPEG-encodes an 8-bit gray image (OpenCV, wrapped: no
// exception escapes) and feeds the segmenter. Encoding allocates inside OpenCV, so call
// offer() from the vision worker, never from a fixed-rate slot; next_segment() is cheap.
class ImageDownlink {
 public:
  // quality 1..100. Returns false (counted) if encoding failed or the JPEG is too big.
  bool offer(const std::uint8_t* gray, int width, int height, int quality);
  // Fills the next segment (payload and header: mid kToImageSegmentMid, time stamp).
  bool next_segment(ImageSegmentPkt& pkt, std::uint64_t now_us);
  bool busy() const { return segmenter_.busy(); }
  std::uint32_t encode_failures() const { return encode_failures_; }
  std::uint32_t images_offered() const { return next_id_; }

 private:
  ImageSegmenter segmenter_;
  std::vector<std::uint8_t> jpeg_;
  std::uint32_t next_id_ = 0;
  std::uint32_t encode_failures_ = 0;
};

}  // namespace to

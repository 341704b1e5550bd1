#include "to_image.hpp"

#include <algorithm>
#include <cstring>

namespace to {

bool ImageSegmenter::begin(std::uint32_t image_id, const std::uint8_t* jpeg, std::size_t len) {
  if (jpeg == nullptr || len == 0 || len > buf_.size()) {
    ++rejected_;
    return false;
  }
  std::memcpy(buf_.data(), jpeg, len);
  len_ = len;
  image_id_ = image_id;
  count_ = static_cast<std::uint16_t>((len + kSegmentDataBytes - 1) / kSegmentDataBytes);
  next_ = 0;
  ++started_;
  return true;
}

bool ImageSegmenter::next(ImageSegmentPkt& pkt) {
  if (!busy()) return false;
  const std::size_t offset = static_cast<std::size_t>(next_) * kSegmentDataBytes;
  const std::size_t n = std::min(kSegmentDataBytes, len_ - offset);
  pkt.image_id = image_id_;
  pkt.image_bytes = static_cast<std::uint32_t>(len_);
  pkt.segment_index = next_;
  pkt.segment_count = count_;
  pkt.data_bytes = static_cast<std::uint16_t>(n);
  pkt.spare[0] = 0;
  std::memcpy(pkt.data, buf_.data() + offset, n);
  if (n < kSegmentDataBytes) std::memset(pkt.data + n, 0, kSegmentDataBytes - n);
  ++next_;
  return true;
}

namespace {

bool consistent(const SegmentView& p) {
  if (p.data == nullptr || p.segment_capacity == 0 || p.segment_capacity > kSegmentDataBytes) return false;
  if (p.segment_count == 0 || p.segment_count > kMaxSegments) return false;
  if (p.segment_index >= p.segment_count) return false;
  if (p.image_bytes == 0 || p.image_bytes > p.segment_capacity * kMaxSegments) return false;
  const std::size_t expected_count = (p.image_bytes + p.segment_capacity - 1) / p.segment_capacity;
  if (expected_count != p.segment_count) return false;
  const std::size_t offset = static_cast<std::size_t>(p.segment_index) * p.segment_capacity;
  const std::size_t expected_bytes = std::min(p.segment_capacity, p.image_bytes - offset);
  return p.data_bytes == expected_bytes;
}

}  // namespace

ImageReassembler::Slot* ImageReassembler::slot_for(const SegmentView& seg) {
  Slot* free_slot = nullptr;
  Slot* oldest = &slots_[0];
  for (Slot& s : slots_) {
    if (s.used && s.id == seg.image_id) {
      // Same id but a different shape: a new image reusing the id (e.g. after a restart).
      if (s.bytes == seg.image_bytes && s.count == seg.segment_count && s.capacity == seg.segment_capacity) return &s;
      ++lost_;
      s.used = false;
    }
    if (!s.used && free_slot == nullptr) free_slot = &s;
    if (s.age < oldest->age) oldest = &s;
  }
  Slot* s = free_slot;
  if (s == nullptr) {
    s = oldest;
    ++lost_;  // the oldest incomplete image will never finish now
  }
  s->used = true;
  s->id = seg.image_id;
  s->bytes = seg.image_bytes;
  s->count = seg.segment_count;
  s->capacity = seg.segment_capacity;
  s->received = 0;
  s->data.assign(seg.image_bytes, 0);
  return s;
}

SegmentResult ImageReassembler::add(const ImageSegmentPkt& pkt) {
  SegmentView v;
  v.image_id = pkt.image_id;
  v.image_bytes = pkt.image_bytes;
  v.segment_index = pkt.segment_index;
  v.segment_count = pkt.segment_count;
  v.data_bytes = pkt.data_bytes;
  v.segment_capacity = kSegmentDataBytes;
  v.data = pkt.data;
  return add(v);
}

SegmentResult ImageReassembler::add(const SegmentView& seg) {
  if (!consistent(seg)) return SegmentResult::kMalformed;
  Slot* s = slot_for(seg);
  s->age = ++clock_;
  const std::uint64_t bit = 1ull << seg.segment_index;
  if ((s->received & bit) != 0) return SegmentResult::kDuplicate;
  s->received |= bit;
  std::memcpy(s->data.data() + static_cast<std::size_t>(seg.segment_index) * s->capacity, seg.data, seg.data_bytes);
  const std::uint64_t all = s->count == 64 ? ~0ull : ((1ull << s->count) - 1);
  if (s->received != all) return SegmentResult::kStored;
  done_.swap(s->data);
  done_data_ = done_.data();
  done_len_ = done_.size();
  done_id_ = s->id;
  s->used = false;
  ++complete_;
  return SegmentResult::kComplete;
}

void ImageReassembler::flush() {
  for (Slot& s : slots_) {
    if (s.used) ++lost_;
    s.used = false;
  }
}

}  // namespace to

#include <opencv2/imgcodecs.hpp>

#include "msg/to_msgs.hpp"

namespace to {

bool ImageDownlink::offer(const std::uint8_t* gray, int width, int height, int quality) {
  if (gray == nullptr || width <= 0 || height <= 0 || quality < 1 || quality > 100) {
    ++encode_failures_;
    return false;
  }
  try {
    const cv::Mat img(height, width, CV_8UC1, const_cast<std::uint8_t*>(gray));
    jpeg_.reserve(kMaxImageBytes);
    if (!cv::imencode(".jpg", img, jpeg_, {cv::IMWRITE_JPEG_QUALITY, quality})) {
      ++encode_failures_;
      return false;
    }
  } catch (...) {
    ++encode_failures_;
    return false;
  }
  if (!segmenter_.begin(++next_id_, jpeg_.data(), jpeg_.size())) {
    ++encode_failures_;
    return false;
  }
  return true;
}

bool ImageDownlink::next_segment(ImageSegmentPkt& pkt, std::uint64_t now_us) {
  if (!segmenter_.next(pkt)) return false;
  // init_packet zeroes the whole packet, so write the header into a copy of the payload.
  const ImageSegmentPkt payload = pkt;
  fsw::init_tlm(pkt, kToImageSegmentMid);
  std::memcpy(reinterpret_cast<std::uint8_t*>(&pkt) + sizeof(fsw::TlmHeader),
              reinterpret_cast<const std::uint8_t*>(&payload) + sizeof(fsw::TlmHeader),
              sizeof(ImageSegmentPkt) - sizeof(fsw::TlmHeader));
  fsw::set_timestamp_us(&pkt, now_us);
  return true;
}

}  // namespace to

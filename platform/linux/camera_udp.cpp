#include "plat/camera_udp.hpp"

#include <cstring>

#include "fsw/byte_order.hpp"

namespace plat {

using fsw::dev::CameraFrameMeta;
using fsw::dev::DevStatus;

namespace {
constexpr std::uint8_t kMagic[4] = {'Q', 'C', 'A', 'M'};
// Exposure and send times (us on the sender's clock) at or above 2^62 us (about 146,000 years)
// can only be corrupt; refusing them, and holding the receive time below the same bound, keeps
// the clock-offset and exposure arithmetic in on_datagram inside int64_t.
constexpr std::uint64_t kMaxLinkTimeUs = std::uint64_t{1} << 62;
std::uint16_t chunks_for(std::size_t bytes) {
  return static_cast<std::uint16_t>((bytes + kCameraChunkPayload - 1) / kCameraChunkPayload);
}
}  // namespace

UdpCameraSource::UdpCameraSource(const TimeSource& clock, const UdpCameraConfig& cfg)
    : clock_(clock), cfg_(cfg) {}

NetStatus UdpCameraSource::open() {
  const std::size_t n = static_cast<std::size_t>(cfg_.width) * cfg_.height;
  if (n == 0 || chunks_for(n) > kCameraMaxChunks) return NetStatus::kInvalidArg;
  assembling_.assign(n, 0);
  ready_.assign(n, 0);
  got_chunk_.assign(chunks_for(n), 0);
  rx_buf_.assign(kCameraChunkHeader + kCameraChunkPayload + 1, 0);
  const NetStatus st = sock_.open(Endpoint::any(cfg_.port));
  if (st != NetStatus::kOk) return st;
  // A whole frame arrives as one burst between two grabs: hold a few frames' worth. If the
  // kernel caps it lower, incomplete frames are counted rather than lost silently.
  (void)sock_.set_recv_buffer(static_cast<int>(n * 4 + 65536));
  return NetStatus::kOk;
}

void UdpCameraSource::start_frame(std::uint32_t seq, std::uint16_t chunks) {
  if (assembling_active_ && asm_received_ < asm_chunks_) ++counters_.frames_incomplete;
  assembling_active_ = true;
  asm_seq_ = seq;
  asm_chunks_ = chunks;
  asm_received_ = 0;
  std::memset(got_chunk_.data(), 0, got_chunk_.size());
}

void UdpCameraSource::on_datagram(const std::uint8_t* d, std::size_t n, std::uint64_t rx_us) {
  if (n < kCameraChunkHeader || std::memcmp(d, kMagic, 4) != 0 || fsw::load_le16(d + 4) != 1) {
    ++counters_.bad_datagrams;
    return;
  }
  const std::uint16_t idx = fsw::load_le16(d + 6);
  const std::uint16_t count = fsw::load_le16(d + 8);
  const std::uint16_t w = fsw::load_le16(d + 10);
  const std::uint16_t h = fsw::load_le16(d + 12);
  const std::uint16_t pay = fsw::load_le16(d + 14);
  const std::uint32_t seq = fsw::load_le32(d + 16);
  const std::uint64_t exp_mid = fsw::load_le64(d + 24);
  const std::uint64_t sent = fsw::load_le64(d + 32);
  const std::size_t frame_bytes = assembling_.size();
  const std::size_t off = static_cast<std::size_t>(idx) * kCameraChunkPayload;
  // Geometry must match the configured camera exactly (anything else is a misconfigured bench)
  // and the sender's times must be below kMaxLinkTimeUs (anything else is corrupt).
  if (w != cfg_.width || h != cfg_.height || count != got_chunk_.size() || idx >= count ||
      n != kCameraChunkHeader + pay || off + pay > frame_bytes ||
      (idx + 1u < count && pay != kCameraChunkPayload) || (idx + 1u == count && off + pay != frame_bytes) ||
      exp_mid >= kMaxLinkTimeUs || sent >= kMaxLinkTimeUs) {
    ++counters_.bad_datagrams;
    return;
  }
  if (!assembling_active_ || seq != asm_seq_) {
    if (assembling_active_ && seq < asm_seq_ && asm_seq_ - seq < 1000) return;  // late chunk of an old frame
    start_frame(seq, count);
    asm_meta_.sequence = seq;
    asm_meta_.width = w;
    asm_meta_.height = h;
    asm_meta_.exposure_us = fsw::load_le32(d + 20);
    const std::uint64_t rx_held_us = rx_us < kMaxLinkTimeUs ? rx_us : kMaxLinkTimeUs - 1;
    const std::int64_t off_now = static_cast<std::int64_t>(rx_held_us) - static_cast<std::int64_t>(sent);
    if (!have_offset_ || off_now < offset_us_) offset_us_ = off_now;  // smallest delay = offset
    have_offset_ = true;
    const std::int64_t t = static_cast<std::int64_t>(exp_mid) + offset_us_;
    asm_meta_.exposure_mid_us = t > 0 ? static_cast<std::uint64_t>(t) : 0u;
  }
  if (got_chunk_[idx] != 0) return;  // duplicate chunk
  got_chunk_[idx] = 1;
  std::memcpy(assembling_.data() + off, d + kCameraChunkHeader, pay);
  ++asm_received_;
  if (asm_received_ == asm_chunks_) {
    if (ready_valid_) ++counters_.frames_overwritten;
    ready_.swap(assembling_);
    ready_meta_ = asm_meta_;
    ready_valid_ = true;
    assembling_active_ = false;
    ++counters_.frames_completed;
  }
}

DevStatus UdpCameraSource::grab(std::uint8_t* pixels, std::size_t capacity_bytes, CameraFrameMeta& meta) {
  if (!sock_.is_open()) return DevStatus::kNotOpen;
  if (pixels == nullptr || capacity_bytes < ready_.size()) return DevStatus::kError;
  for (std::uint16_t i = 0; i < cfg_.max_datagrams_per_grab; ++i) {
    std::size_t n = 0;
    const NetStatus st = sock_.recv_from(rx_buf_.data(), rx_buf_.size(), n, nullptr);
    if (st == NetStatus::kWouldBlock) break;
    if (st == NetStatus::kTruncated) {
      ++counters_.bad_datagrams;
      continue;
    }
    if (st != NetStatus::kOk) {
      ++counters_.socket_errors;
      break;
    }
    on_datagram(rx_buf_.data(), n, clock_.now_us());
  }
  if (!ready_valid_) return DevStatus::kNoData;
  std::memcpy(pixels, ready_.data(), ready_.size());
  meta = ready_meta_;
  ready_valid_ = false;
  ++counters_.frames_delivered;
  return DevStatus::kOk;
}

NetStatus UdpCameraSender::open(const Endpoint& local, const Endpoint& dest) {
  dest_ = dest;
  return sock_.open(local);
}

NetStatus UdpCameraSender::send_frame(const std::uint8_t* pixels, std::uint16_t width, std::uint16_t height,
                                      const CameraFrameMeta& meta, std::uint64_t send_time_us) {
  const std::size_t bytes = static_cast<std::size_t>(width) * height;
  const std::uint16_t count = chunks_for(bytes);
  if (pixels == nullptr || bytes == 0 || count > kCameraMaxChunks) return NetStatus::kInvalidArg;
  NetStatus worst = NetStatus::kOk;
  for (std::uint16_t i = 0; i < count; ++i) {
    const std::size_t off = static_cast<std::size_t>(i) * kCameraChunkPayload;
    const std::size_t pay = bytes - off < kCameraChunkPayload ? bytes - off : kCameraChunkPayload;
    std::memcpy(buf_, kMagic, 4);
    fsw::store_le16(buf_ + 4, 1);
    fsw::store_le16(buf_ + 6, i);
    fsw::store_le16(buf_ + 8, count);
    fsw::store_le16(buf_ + 10, width);
    fsw::store_le16(buf_ + 12, height);
    fsw::store_le16(buf_ + 14, static_cast<std::uint16_t>(pay));
    fsw::store_le32(buf_ + 16, meta.sequence);
    fsw::store_le32(buf_ + 20, meta.exposure_us);
    fsw::store_le64(buf_ + 24, meta.exposure_mid_us);
    fsw::store_le64(buf_ + 32, send_time_us);
    std::memcpy(buf_ + kCameraChunkHeader, pixels + off, pay);
    const NetStatus st = sock_.send_to(dest_, buf_, kCameraChunkHeader + pay);
    if (st != NetStatus::kOk) worst = st;
  }
  return worst;
}

}  // namespace plat

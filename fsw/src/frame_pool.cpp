#include "fsw/frame_pool.hpp"

namespace fsw {

FramePool::FramePool(const FramePoolConfig& cfg) : cfg_(cfg) {
  if (cfg_.slots == 0) cfg_.slots = 1;
  slots_.reset(new Slot[cfg_.slots]());
  if (cfg_.width != 0 && cfg_.height != 0) pixels_.reset(new std::uint8_t[frame_bytes() * cfg_.slots]());
  else cfg_.width = cfg_.height = 0;
}

bool FramePool::size_for_camera(std::uint16_t width, std::uint16_t height) {
  std::lock_guard<std::mutex> lk(mu_);
  if (pixels_) return width == cfg_.width && height == cfg_.height;
  if (width < 16 || width > 4096 || height < 16 || height > 4096) return false;
  cfg_.width = width;
  cfg_.height = height;
  pixels_.reset(new std::uint8_t[frame_bytes() * cfg_.slots]());
  return true;
}

FramePool::~FramePool() = default;

bool FramePool::acquire(FrameHandle& out, std::uint8_t*& pixels) {
  std::lock_guard<std::mutex> lk(mu_);
  if (!pixels_) {  // not sized yet: no frame can be written
    ++acquire_failures_;
    out = FrameHandle{};
    pixels = nullptr;
    return false;
  }
  for (std::uint16_t i = 0; i < cfg_.slots; ++i) {
    Slot& s = slots_[i];
    if (s.refs != 0) continue;
    s.refs = 1;
    s.published = false;
    s.sequence = next_seq_++;
    if (next_seq_ == 0) next_seq_ = 1;  // 0 stays "invalid" across wrap-around
    s.meta = dev::CameraFrameMeta{};
    out.slot = i;
    out.spare = 0;
    out.sequence = s.sequence;
    pixels = pixels_.get() + frame_bytes() * i;
    return true;
  }
  ++acquire_failures_;
  out = FrameHandle{};
  pixels = nullptr;
  return false;
}

bool FramePool::publish(const FrameHandle& h, const dev::CameraFrameMeta& meta) {
  std::lock_guard<std::mutex> lk(mu_);
  if (h.slot >= cfg_.slots) return false;
  Slot& s = slots_[h.slot];
  if (s.sequence != h.sequence || s.published || s.refs == 0) return false;
  s.published = true;
  s.meta = meta;
  // The writer's reference becomes the pool's "newest" reference; the previous newest loses it.
  if (newest_ >= 0 && slots_[newest_].refs > 0) --slots_[newest_].refs;
  newest_ = h.slot;
  return true;
}

void FramePool::abandon(const FrameHandle& h) {
  std::lock_guard<std::mutex> lk(mu_);
  if (h.slot >= cfg_.slots) return;
  Slot& s = slots_[h.slot];
  if (s.sequence == h.sequence && !s.published && s.refs > 0) --s.refs;
}

bool FramePool::newest(FrameHandle& out) const {
  std::lock_guard<std::mutex> lk(mu_);
  if (newest_ < 0) return false;
  out.slot = static_cast<std::uint16_t>(newest_);
  out.spare = 0;
  out.sequence = slots_[newest_].sequence;
  return true;
}

bool FramePool::retain(const FrameHandle& h) {
  std::lock_guard<std::mutex> lk(mu_);
  if (h.slot >= cfg_.slots) return false;
  Slot& s = slots_[h.slot];
  if (s.sequence != h.sequence || !s.published || s.refs == 0 || s.refs == 0xFFFF) return false;
  ++s.refs;
  return true;
}

void FramePool::release(const FrameHandle& h) {
  std::lock_guard<std::mutex> lk(mu_);
  if (h.slot >= cfg_.slots) return;
  Slot& s = slots_[h.slot];
  if (s.sequence != h.sequence || s.refs == 0) return;
  --s.refs;
}

const std::uint8_t* FramePool::pixels(const FrameHandle& h) const {
  std::lock_guard<std::mutex> lk(mu_);
  if (h.slot >= cfg_.slots || slots_[h.slot].sequence != h.sequence) return nullptr;
  return pixels_.get() + frame_bytes() * h.slot;
}

bool FramePool::meta(const FrameHandle& h, dev::CameraFrameMeta& out) const {
  std::lock_guard<std::mutex> lk(mu_);
  if (h.slot >= cfg_.slots || slots_[h.slot].sequence != h.sequence || !slots_[h.slot].published) return false;
  out = slots_[h.slot].meta;
  return true;
}

std::uint16_t FramePool::free_count() const {
  std::lock_guard<std::mutex> lk(mu_);
  std::uint16_t n = 0;
  for (std::uint16_t i = 0; i < cfg_.slots; ++i) n += slots_[i].refs == 0 ? 1 : 0;
  return n;
}

std::uint32_t FramePool::acquire_failures() const {
  std::lock_guard<std::mutex> lk(mu_);
  return acquire_failures_;
}

}  // namespace fsw

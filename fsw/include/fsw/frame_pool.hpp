// Preallocated pool of camera frame slots shared between the camera app (writer) and the
// vision worker (reader). Bus messages carry a FrameHandle (slot + sequence), never pixels.
//
// Reference counting: acquire() gives the writer a free slot (ref 1). publish() makes it the
// newest frame; the pool itself keeps one reference on the newest frame so a reader can
// always retain it, and drops that reference when a newer frame is published. A reader
// retain()s a handle before touching pixels and release()s it when done. A handle whose slot
// was recycled (sequence mismatch) cannot be retained. Thread-safe; no heap after construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>

#include "fsw/devices.hpp"

namespace fsw {

struct FrameHandle {
  std::uint16_t slot = 0xFFFF;
  std::uint16_t spare = 0;
  std::uint32_t sequence = 0;  // pool-assigned, starts at 1; 0 = invalid
  bool valid() const { return sequence != 0 && slot != 0xFFFF; }
};
static_assert(sizeof(FrameHandle) == 8, "FrameHandle goes in bus packets");

// width/height 0: the pool is sized at start-up by the camera app from its table (the one
// source of the image size), through size_for_camera().
struct FramePoolConfig {
  std::uint16_t slots = 8;
  std::uint16_t width = 0;
  std::uint16_t height = 0;
};

class FramePool {
 public:
  explicit FramePool(const FramePoolConfig& cfg = FramePoolConfig{});
  ~FramePool();
  FramePool(const FramePool&) = delete;
  FramePool& operator=(const FramePool&) = delete;

  // Start-up (the camera app's init, before any frame): takes the slots' memory for
  // width x height frames. True if the pool is now that size: it was unsized, or already sized
  // so; false for a size outside 16..4096 or one that differs from the pool's.
  bool size_for_camera(std::uint16_t width, std::uint16_t height);
  bool sized() const { return pixels_ != nullptr; }

  // Writer side.
  bool acquire(FrameHandle& out, std::uint8_t*& pixels);  // false if every slot is in use (or unsized)
  bool publish(const FrameHandle& h, const dev::CameraFrameMeta& meta);
  void abandon(const FrameHandle& h);  // give back an acquired slot without publishing

  // Reader side.
  bool newest(FrameHandle& out) const;  // handle of newest published frame (not retained)
  bool retain(const FrameHandle& h);    // false if the slot was recycled
  void release(const FrameHandle& h);
  const std::uint8_t* pixels(const FrameHandle& h) const;  // valid only while retained
  bool meta(const FrameHandle& h, dev::CameraFrameMeta& out) const;

  std::uint16_t width() const { return cfg_.width; }
  std::uint16_t height() const { return cfg_.height; }
  std::size_t frame_bytes() const { return static_cast<std::size_t>(cfg_.width) * cfg_.height; }
  std::uint16_t slot_count() const { return cfg_.slots; }
  std::uint16_t free_count() const;
  std::uint32_t acquire_failures() const;

 private:
  struct Slot {
    std::uint32_t sequence;
    std::uint16_t refs;
    bool published;
    dev::CameraFrameMeta meta;
  };
  FramePoolConfig cfg_;
  std::unique_ptr<std::uint8_t[]> pixels_;
  std::unique_ptr<Slot[]> slots_;
  mutable std::mutex mu_;
  std::uint32_t next_seq_ = 1;
  int newest_ = -1;
  std::uint32_t acquire_failures_ = 0;
};

}  // namespace fsw

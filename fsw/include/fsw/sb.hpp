// Software bus: publish/subscribe by message id into bounded pipes.
//
// Every buffer is allocated in the constructor from SbConfig; publish() and receive() never
// allocate and never block the publisher. A message published to a full pipe (or beyond a
// subscription's msg_limit) is dropped for that pipe only and counted per pipe and per id.
//
// Threading: publish() may be called from any thread (the vision worker publishes from its
// own thread). receive() on a given pipe must be called from one thread (the pipe's owner).
// One mutex guards routing and the buffer pool; the critical section is a memcpy of the
// packet plus ring-index updates, so it is short and bounded.
//
// Buffer pool: a published packet is copied once into a pooled buffer; each receiving pipe
// holds a reference. receive() copies it out into the caller's buffer and drops the
// reference. Latest-value subscriptions (depth 1) overwrite the old entry in place.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>

#include "fsw/msg.hpp"

namespace fsw {

struct SbConfig {
  std::uint16_t max_pipes = 32;
  std::uint16_t max_pipe_depth = 64;        // largest depth create_pipe accepts
  std::uint16_t max_subscriptions = 256;    // total (pipe, msg id) routes
  std::uint16_t max_subs_per_msg = 16;      // pipes per message id
  std::uint32_t buffer_count = 1024;        // pooled packet buffers shared by all pipes
  std::uint16_t buffer_size = kMaxPacketSize;  // largest packet accepted
};

enum class SbStatus : std::uint8_t {
  kOk = 0,
  kNoMessage,     // poll found nothing / timed receive timed out
  kBadArgument,   // null pointer, bad pipe id, zero depth...
  kBadPacket,     // header length disagrees with len, or packet larger than buffer_size
  kNoRoute,       // publish: nobody subscribed (not an error; counted)
  kPipeFull,      // publish: at least one pipe dropped it
  kNoBuffer,      // publish: pool exhausted; every subscriber dropped it
  kTooManyPipes,
  kTooManySubs,
  kDuplicate,     // already subscribed
  kBufferTooSmall,  // receive: caller buffer smaller than the packet (packet is dropped)
};
const char* to_string(SbStatus s);

using PipeId = std::uint16_t;
constexpr PipeId kInvalidPipe = 0xFFFF;

struct PipeStats {
  char name[20] = {0};
  std::uint16_t depth = 0;
  std::uint16_t in_use = 0;
  std::uint16_t high_water = 0;
  std::uint32_t drops = 0;
  std::uint32_t received = 0;
};

struct SbTotals {
  std::uint32_t publish_count = 0;
  std::uint32_t no_route_count = 0;
  std::uint32_t drop_count = 0;       // pipe-full + msg-limit + no-buffer drops
  std::uint32_t bad_packet_count = 0;
  std::uint32_t buffers_in_use = 0;
  std::uint32_t buffers_high_water = 0;
};

class SoftwareBus {
 public:
  explicit SoftwareBus(const SbConfig& cfg = SbConfig{});
  ~SoftwareBus();
  SoftwareBus(const SoftwareBus&) = delete;
  SoftwareBus& operator=(const SoftwareBus&) = delete;

  // Start-up only (they take the lock, but do not allocate either).
  SbStatus create_pipe(const char* name, std::uint16_t depth, PipeId& out);
  // msg_limit: how many of this id may sit in the pipe at once (<= depth).
  SbStatus subscribe(PipeId pipe, MsgId mid, std::uint16_t msg_limit);
  // Depth-1 overwrite: the pipe keeps only the newest packet of this id.
  SbStatus subscribe_latest(PipeId pipe, MsgId mid);
  SbStatus unsubscribe(PipeId pipe, MsgId mid);

  // Scheduled path. len must equal the header's total length.
  SbStatus publish(const void* packet, std::size_t len);
  // timeout_us = 0: poll. Otherwise waits up to timeout_us (real time) for a message.
  SbStatus receive(PipeId pipe, void* buffer, std::size_t capacity, std::size_t& len,
                   std::uint32_t timeout_us = 0);

  // Statistics (copies, for housekeeping / the stats packet).
  std::uint16_t pipe_count() const;
  bool pipe_stats(PipeId pipe, PipeStats& out) const;
  SbTotals totals() const;
  std::uint32_t publish_count(MsgId mid) const;
  std::uint32_t drop_count(MsgId mid) const;
  void reset_stats();
  const SbConfig& config() const { return cfg_; }

 private:
  struct Impl;
  SbConfig cfg_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fsw

#include "fsw/sb.hpp"

#include <chrono>
#include <cstring>

namespace fsw {

namespace {
constexpr std::uint16_t kNone = 0xFFFF;
constexpr std::size_t kMidSpace = static_cast<std::size_t>(kMaxMsgId) + 1;
}  // namespace

struct SoftwareBus::Impl {
  struct Sub {
    PipeId pipe;
    MsgId mid;
    std::uint16_t limit;
    std::uint16_t queued;  // entries of this subscription currently in the pipe
    std::uint16_t next;    // next subscription of the same mid
    bool latest;
    bool used;
  };
  struct Entry {
    std::uint32_t buf;
    std::uint16_t sub;
  };
  struct Pipe {
    char name[20];
    std::uint16_t depth;
    std::uint16_t head;
    std::uint16_t count;
    std::uint16_t high_water;
    std::uint32_t drops;
    std::uint32_t received;
    std::uint16_t waiters;
    Entry* ring;
  };

  std::mutex mu;
  std::unique_ptr<Pipe[]> pipes;
  std::unique_ptr<std::condition_variable[]> cvs;
  std::unique_ptr<Entry[]> ring_storage;
  std::uint16_t pipe_count = 0;
  std::unique_ptr<Sub[]> subs;
  std::uint16_t sub_count = 0;
  std::unique_ptr<std::uint16_t[]> route_head;  // per mid: first subscription
  std::unique_ptr<std::uint8_t[]> route_len;
  std::unique_ptr<std::uint32_t[]> mid_publish;
  std::unique_ptr<std::uint32_t[]> mid_drop;
  std::unique_ptr<std::uint16_t[]> mid_seq;
  std::unique_ptr<std::uint8_t[]> buf_data;
  std::unique_ptr<std::uint16_t[]> buf_refs;
  std::unique_ptr<std::uint16_t[]> buf_len;
  std::unique_ptr<std::uint32_t[]> free_stack;
  std::uint32_t free_top = 0;
  SbTotals totals;

  std::uint8_t* buf(std::uint32_t i, std::size_t size) { return buf_data.get() + static_cast<std::size_t>(i) * size; }
  void unref(std::uint32_t b) {
    if (--buf_refs[b] == 0) {
      free_stack[free_top++] = b;
      --totals.buffers_in_use;
    }
  }
};

SoftwareBus::SoftwareBus(const SbConfig& cfg) : cfg_(cfg), impl_(new Impl) {
  Impl& m = *impl_;
  if (cfg_.buffer_size < kCmdHeaderSize) cfg_.buffer_size = kCmdHeaderSize;
  if (cfg_.max_pipe_depth == 0) cfg_.max_pipe_depth = 1;
  m.pipes.reset(new Impl::Pipe[cfg_.max_pipes]());
  m.cvs.reset(new std::condition_variable[cfg_.max_pipes]);
  m.ring_storage.reset(new Impl::Entry[static_cast<std::size_t>(cfg_.max_pipes) * cfg_.max_pipe_depth]());
  for (std::uint16_t p = 0; p < cfg_.max_pipes; ++p) {
    m.pipes[p].ring = m.ring_storage.get() + static_cast<std::size_t>(p) * cfg_.max_pipe_depth;
  }
  m.subs.reset(new Impl::Sub[cfg_.max_subscriptions]());
  m.route_head.reset(new std::uint16_t[kMidSpace]);
  m.route_len.reset(new std::uint8_t[kMidSpace]());
  for (std::size_t i = 0; i < kMidSpace; ++i) m.route_head[i] = kNone;
  m.mid_publish.reset(new std::uint32_t[kMidSpace]());
  m.mid_drop.reset(new std::uint32_t[kMidSpace]());
  m.mid_seq.reset(new std::uint16_t[kMidSpace]());
  m.buf_data.reset(new std::uint8_t[static_cast<std::size_t>(cfg_.buffer_count) * cfg_.buffer_size]());
  m.buf_refs.reset(new std::uint16_t[cfg_.buffer_count]());
  m.buf_len.reset(new std::uint16_t[cfg_.buffer_count]());
  m.free_stack.reset(new std::uint32_t[cfg_.buffer_count]);
  for (std::uint32_t i = 0; i < cfg_.buffer_count; ++i) m.free_stack[i] = cfg_.buffer_count - 1 - i;
  m.free_top = cfg_.buffer_count;
}

SoftwareBus::~SoftwareBus() = default;

SbStatus SoftwareBus::create_pipe(const char* name, std::uint16_t depth, PipeId& out) {
  out = kInvalidPipe;
  if (name == nullptr || depth == 0 || depth > cfg_.max_pipe_depth) return SbStatus::kBadArgument;
  std::lock_guard<std::mutex> lk(impl_->mu);
  Impl& m = *impl_;
  if (m.pipe_count >= cfg_.max_pipes) return SbStatus::kTooManyPipes;
  Impl::Pipe& p = m.pipes[m.pipe_count];
  std::strncpy(p.name, name, sizeof p.name - 1);
  p.name[sizeof p.name - 1] = '\0';
  p.depth = depth;
  out = m.pipe_count++;
  return SbStatus::kOk;
}


SbStatus SoftwareBus::subscribe(PipeId pipe, MsgId mid, std::uint16_t msg_limit) {
  std::lock_guard<std::mutex> lk(impl_->mu);
  Impl& m = *impl_;
  if (pipe >= m.pipe_count || mid > kMaxMsgId || msg_limit == 0) return SbStatus::kBadArgument;
  if (msg_limit > m.pipes[pipe].depth) msg_limit = m.pipes[pipe].depth;
  for (std::uint16_t s = m.route_head[mid]; s != kNone; s = m.subs[s].next) {
    if (m.subs[s].pipe == pipe) return SbStatus::kDuplicate;
  }
  if (m.route_len[mid] >= cfg_.max_subs_per_msg) return SbStatus::kTooManySubs;
  std::uint16_t idx = kNone;
  for (std::uint16_t i = 0; i < cfg_.max_subscriptions; ++i) {
    if (!m.subs[i].used) {
      idx = i;
      break;
    }
  }
  if (idx == kNone) return SbStatus::kTooManySubs;
  Impl::Sub& s = m.subs[idx];
  s = Impl::Sub{pipe, mid, msg_limit, 0, kNone, false, true};
  // Append at the tail so delivery order follows subscription order.
  if (m.route_head[mid] == kNone) {
    m.route_head[mid] = idx;
  } else {
    std::uint16_t t = m.route_head[mid];
    while (m.subs[t].next != kNone) t = m.subs[t].next;
    m.subs[t].next = idx;
  }
  ++m.route_len[mid];
  ++m.sub_count;
  return SbStatus::kOk;
}

SbStatus SoftwareBus::subscribe_latest(PipeId pipe, MsgId mid) {
  const SbStatus st = subscribe(pipe, mid, 1);
  if (st != SbStatus::kOk) return st;
  std::lock_guard<std::mutex> lk(impl_->mu);
  Impl& m = *impl_;
  for (std::uint16_t s = m.route_head[mid]; s != kNone; s = m.subs[s].next) {
    if (m.subs[s].pipe == pipe) m.subs[s].latest = true;
  }
  return SbStatus::kOk;
}

SbStatus SoftwareBus::unsubscribe(PipeId pipe, MsgId mid) {
  std::lock_guard<std::mutex> lk(impl_->mu);
  Impl& m = *impl_;
  if (pipe >= m.pipe_count || mid > kMaxMsgId) return SbStatus::kBadArgument;
  std::uint16_t prev = kNone;
  for (std::uint16_t s = m.route_head[mid]; s != kNone; prev = s, s = m.subs[s].next) {
    if (m.subs[s].pipe != pipe) continue;
    if (prev == kNone) {
      m.route_head[mid] = m.subs[s].next;
    } else {
      m.subs[prev].next = m.subs[s].next;
    }
    // Queued entries keep their buffer; mark the sub index unusable for the entries by
    // leaving it "used" until they drain would complicate things, so drain them now.
    Impl::Pipe& p = m.pipes[pipe];
    std::uint16_t kept = 0;
    for (std::uint16_t i = 0; i < p.count; ++i) {
      const Impl::Entry e = p.ring[(p.head + i) % p.depth];
      if (e.sub == s) {
        m.unref(e.buf);
      } else {
        p.ring[(p.head + kept) % p.depth] = e;
        ++kept;
      }
    }
    p.count = kept;
    m.subs[s].used = false;
    --m.route_len[mid];
    --m.sub_count;
    return SbStatus::kOk;
  }
  return SbStatus::kBadArgument;
}

SbStatus SoftwareBus::publish(const void* packet, std::size_t len) {
  Impl& m = *impl_;
  if (packet == nullptr || len < kPrimaryHeaderSize || len > cfg_.buffer_size || get_total_length(packet) != len) {
    std::lock_guard<std::mutex> lk(m.mu);
    ++m.totals.bad_packet_count;
    return SbStatus::kBadPacket;
  }
  const MsgId mid = get_msg_id(packet);
  std::unique_lock<std::mutex> lk(m.mu);
  ++m.totals.publish_count;
  ++m.mid_publish[mid];
  const std::uint16_t seq = m.mid_seq[mid]++;
  const std::uint16_t head = m.route_head[mid];
  if (head == kNone) {
    ++m.totals.no_route_count;
    return SbStatus::kNoRoute;
  }
  if (m.free_top == 0) {
    const std::uint32_t n = m.route_len[mid];
    m.totals.drop_count += n;
    m.mid_drop[mid] += n;
    for (std::uint16_t s = head; s != kNone; s = m.subs[s].next) ++m.pipes[m.subs[s].pipe].drops;
    return SbStatus::kNoBuffer;
  }
  const std::uint32_t b = m.free_stack[--m.free_top];
  if (++m.totals.buffers_in_use > m.totals.buffers_high_water) m.totals.buffers_high_water = m.totals.buffers_in_use;
  std::uint8_t* dst = m.buf(b, cfg_.buffer_size);
  std::memcpy(dst, packet, len);
  // Telemetry gets the bus's per-id sequence count (as cFE does). Commands keep the sender's
  // count: rewriting it would invalidate their checksum.
  if (!mid_is_cmd(mid)) set_sequence(dst, seq);
  m.buf_len[b] = static_cast<std::uint16_t>(len);
  m.buf_refs[b] = 1;  // publisher's reference, dropped below
  bool dropped = false;
  for (std::uint16_t si = head; si != kNone; si = m.subs[si].next) {
    Impl::Sub& s = m.subs[si];
    Impl::Pipe& p = m.pipes[s.pipe];
    if (s.latest && s.queued > 0) {
      // Overwrite the queued sample in place; it keeps its position in the pipe.
      for (std::uint16_t i = 0; i < p.count; ++i) {
        Impl::Entry& e = p.ring[(p.head + i) % p.depth];
        if (e.sub == si) {
          m.unref(e.buf);
          e.buf = b;
          ++m.buf_refs[b];
          break;
        }
      }
      continue;
    }
    if (p.count >= p.depth || s.queued >= s.limit) {
      ++p.drops;
      ++m.mid_drop[mid];
      ++m.totals.drop_count;
      dropped = true;
      continue;
    }
    p.ring[(p.head + p.count) % p.depth] = Impl::Entry{b, si};
    ++p.count;
    ++s.queued;
    ++m.buf_refs[b];
    if (p.count > p.high_water) p.high_water = p.count;
    if (p.waiters) m.cvs[s.pipe].notify_one();
  }
  m.unref(b);
  return dropped ? SbStatus::kPipeFull : SbStatus::kOk;
}

SbStatus SoftwareBus::receive(PipeId pipe, void* buffer, std::size_t capacity, std::size_t& len,
                              std::uint32_t timeout_us) {
  len = 0;
  Impl& m = *impl_;
  if (buffer == nullptr) return SbStatus::kBadArgument;
  std::unique_lock<std::mutex> lk(m.mu);
  if (pipe >= m.pipe_count) return SbStatus::kBadArgument;
  Impl::Pipe& p = m.pipes[pipe];
  if (p.count == 0 && timeout_us > 0) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::microseconds(timeout_us);
    ++p.waiters;
    while (p.count == 0) {
      if (m.cvs[pipe].wait_until(lk, deadline) == std::cv_status::timeout) break;
    }
    --p.waiters;
  }
  if (p.count == 0) return SbStatus::kNoMessage;
  const Impl::Entry e = p.ring[p.head];
  p.head = static_cast<std::uint16_t>((p.head + 1) % p.depth);
  --p.count;
  --m.subs[e.sub].queued;
  const std::size_t n = m.buf_len[e.buf];
  SbStatus st = SbStatus::kOk;
  if (n > capacity) {
    st = SbStatus::kBufferTooSmall;
    ++p.drops;
  } else {
    std::memcpy(buffer, m.buf(e.buf, cfg_.buffer_size), n);
    len = n;
    ++p.received;
  }
  m.unref(e.buf);
  return st;
}

std::uint16_t SoftwareBus::pipe_count() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  return impl_->pipe_count;
}

bool SoftwareBus::pipe_stats(PipeId pipe, PipeStats& out) const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  if (pipe >= impl_->pipe_count) return false;
  const Impl::Pipe& p = impl_->pipes[pipe];
  std::memcpy(out.name, p.name, sizeof out.name);
  out.depth = p.depth;
  out.in_use = p.count;
  out.high_water = p.high_water;
  out.drops = p.drops;
  out.received = p.received;
  return true;
}

SbTotals SoftwareBus::totals() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  return impl_->totals;
}

std::uint32_t SoftwareBus::publish_count(MsgId mid) const {
  if (mid > kMaxMsgId) return 0;
  std::lock_guard<std::mutex> lk(impl_->mu);
  return impl_->mid_publish[mid];
}

std::uint32_t SoftwareBus::drop_count(MsgId mid) const {
  if (mid > kMaxMsgId) return 0;
  std::lock_guard<std::mutex> lk(impl_->mu);
  return impl_->mid_drop[mid];
}

void SoftwareBus::reset_stats() {
  std::lock_guard<std::mutex> lk(impl_->mu);
  Impl& m = *impl_;
  for (std::uint16_t i = 0; i < m.pipe_count; ++i) {
    m.pipes[i].drops = 0;
    m.pipes[i].received = 0;
    m.pipes[i].high_water = m.pipes[i].count;
  }
  for (std::size_t i = 0; i < kMidSpace; ++i) {
    m.mid_publish[i] = 0;
    m.mid_drop[i] = 0;
  }
  const std::uint32_t in_use = m.totals.buffers_in_use;
  m.totals = SbTotals{};
  m.totals.buffers_in_use = in_use;
  m.totals.buffers_high_water = in_use;
}

const char* to_string(SbStatus s) {
  switch (s) {
    case SbStatus::kOk: return "ok";
    case SbStatus::kNoMessage: return "no message";
    case SbStatus::kBadArgument: return "bad argument";
    case SbStatus::kBadPacket: return "bad packet";
    case SbStatus::kNoRoute: return "no route";
    case SbStatus::kPipeFull: return "pipe full";
    case SbStatus::kNoBuffer: return "no buffer";
    case SbStatus::kTooManyPipes: return "too many pipes";
    case SbStatus::kTooManySubs: return "too many subscriptions";
    case SbStatus::kDuplicate: return "duplicate";
    case SbStatus::kBufferTooSmall: return "buffer too small";
  }
  return "?";
}

}  // namespace fsw

// Event service: short, severity-tagged messages from apps to the ground and the console.
//
// send() formats into a fixed buffer (text <= 122 chars, longer text is truncated), applies
// the per-(app, event id) rate limit, then: publishes an EVS.EVENT telemetry packet, prints
// to the console (unless silenced), and hands the record to registered sinks (tests use a
// capture sink). Thread-safe; no heap.
//
// Rate limit: each (app, event id) may emit `burst` events per `window_us` of mission time;
// further ones in the window are suppressed and counted (total and per filter entry).
#pragma once

#include <cstdarg>
#include <cstdint>
#include <mutex>

#include "fsw/msg.hpp"

namespace fsw {

class SoftwareBus;
class Clock;

enum class EventType : std::uint8_t { kDebug = 1, kInfo = 2, kError = 3, kCritical = 4 };
const char* to_string(EventType t);

constexpr std::size_t kEventTextMax = 122;
constexpr std::size_t kAppNameMax = 20;  // including the terminator

struct EventRecord {
  std::uint64_t time_us = 0;
  EventType type = EventType::kInfo;
  std::uint16_t event_id = 0;
  char app[kAppNameMax] = {0};
  char text[kEventTextMax + 1] = {0};
};

// EVS.EVENT telemetry packet (mid 0x0801).
constexpr MsgId kEventMid = make_tlm_mid(0x001);
#define FSW_EVENT_PACKET(F, A, R, P, M, D) \
  A(char, app, kAppNameMax, "", "app that raised the event") \
  F(std::uint16_t, event_id, "", "event id (per app)") \
  F(std::uint8_t, type, "", "severity: 1 DEBUG, 2 INFO, 3 ERROR, 4 CRITICAL") \
  P(std::uint8_t, spare, 1) \
  A(char, text, kEventTextMax + 2, "", "message text, NUL-terminated, at most 122 characters") /* NUL-terminated, 124 bytes keeps the packet 8-aligned */
FSW_TLM_PACKET(EventPacket, FSW_EVENT_PACKET);

class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void on_event(const EventRecord& ev) = 0;
};

struct EventConfig {
  std::uint16_t burst = 8;              // events per (app, id) per window
  std::uint64_t window_us = 1000000;    // rate-limit window
  bool console = true;
  EventType console_min = EventType::kDebug;  // console filter
};

class EventService {
 public:
  static constexpr std::size_t kMaxSinks = 4;
  static constexpr std::size_t kFilterSlots = 256;

  EventService(SoftwareBus* sb, const Clock* clock, const EventConfig& cfg = EventConfig{});

  // printf-style; returns false if rate-limited (suppressed). Never fails otherwise.
  bool send(const char* app, std::uint16_t event_id, EventType type, const char* fmt, ...)
      __attribute__((format(printf, 5, 6)));
  bool vsend(const char* app, std::uint16_t event_id, EventType type, const char* fmt, va_list ap);

  void set_console(bool on);
  bool add_sink(EventSink* sink);
  void remove_sink(EventSink* sink);
  void set_bus(SoftwareBus* sb) { sb_ = sb; }
  void set_clock(const Clock* c) { clock_ = c; }

  std::uint32_t sent_count() const;
  std::uint32_t suppressed_count() const;
  void reset_counters();
  void reset_filters();  // clears rate-limit state (the EVS "reset filter" command)

  static void describe(MessageDictionary& dict);

 private:
  struct Filter {
    char app[kAppNameMax];
    std::uint16_t event_id;
    bool used;
    std::uint16_t count_in_window;
    std::uint64_t window_start_us;
    std::uint32_t suppressed;
  };
  bool admit(const char* app, std::uint16_t id, std::uint64_t now_us);

  SoftwareBus* sb_;
  const Clock* clock_;
  EventConfig cfg_;
  mutable std::mutex mu_;
  EventSink* sinks_[kMaxSinks] = {nullptr};
  Filter filters_[kFilterSlots];
  std::uint32_t sent_ = 0;
  std::uint32_t suppressed_ = 0;
  EventPacket pkt_;
};

// Test helper: keeps the last N events in a ring.
class EventCapture final : public EventSink {
 public:
  static constexpr std::size_t kCapacity = 128;
  void on_event(const EventRecord& ev) override;
  std::size_t count() const { return total_ < kCapacity ? total_ : kCapacity; }
  std::size_t total() const { return total_; }
  const EventRecord& at(std::size_t i) const;  // 0 = oldest retained
  // Number of retained events with this id (and app if non-null) / containing text.
  std::size_t count_id(std::uint16_t id, const char* app = nullptr) const;
  bool contains(const char* substring) const;
  const EventRecord* last() const { return total_ ? &at(count() - 1) : nullptr; }
  void clear() { total_ = 0; }

 private:
  EventRecord ring_[kCapacity];
  std::size_t total_ = 0;
  mutable std::mutex mu_;
};

}  // namespace fsw

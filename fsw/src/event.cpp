#include "fsw/event.hpp"

#include <cstdio>
#include <cstring>

#include "fsw/clock.hpp"
#include "fsw/sb.hpp"

namespace fsw {

const char* to_string(EventType t) {
  switch (t) {
    case EventType::kDebug: return "DEBUG";
    case EventType::kInfo: return "INFO";
    case EventType::kError: return "ERROR";
    case EventType::kCritical: return "CRITICAL";
  }
  return "?";
}

EventService::EventService(SoftwareBus* sb, const Clock* clock, const EventConfig& cfg)
    : sb_(sb), clock_(clock), cfg_(cfg) {
  std::memset(filters_, 0, sizeof filters_);
  std::memset(&pkt_, 0, sizeof pkt_);
  if (cfg_.burst == 0) cfg_.burst = 1;
}

bool EventService::admit(const char* app, std::uint16_t id, std::uint64_t now_us) {
  // Open addressing on a hash of (app, id); bounded probe over the fixed table.
  std::uint32_t h = 2166136261u;
  for (const char* p = app; *p; ++p) h = (h ^ static_cast<std::uint8_t>(*p)) * 16777619u;
  h = (h ^ id) * 16777619u;
  for (std::size_t probe = 0; probe < kFilterSlots; ++probe) {
    Filter& f = filters_[(h + probe) % kFilterSlots];
    if (!f.used) {
      f.used = true;
      std::strncpy(f.app, app, kAppNameMax - 1);
      f.event_id = id;
      f.count_in_window = 1;
      f.window_start_us = now_us;
      f.suppressed = 0;
      return true;
    }
    if (f.event_id != id || std::strncmp(f.app, app, kAppNameMax - 1) != 0) continue;
    if (now_us - f.window_start_us >= cfg_.window_us || now_us < f.window_start_us) {
      f.window_start_us = now_us;
      f.count_in_window = 0;
    }
    if (f.count_in_window >= cfg_.burst) {
      ++f.suppressed;
      return false;
    }
    ++f.count_in_window;
    return true;
  }
  // Filter table full: let it through rather than lose a possibly critical event.
  return true;
}

bool EventService::send(const char* app, std::uint16_t event_id, EventType type, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const bool ok = vsend(app, event_id, type, fmt, ap);
  va_end(ap);
  return ok;
}

bool EventService::vsend(const char* app, std::uint16_t event_id, EventType type, const char* fmt, va_list ap) {
  if (app == nullptr) app = "?";
  const std::uint64_t now = clock_ ? clock_->now_us() : 0;
  std::lock_guard<std::mutex> lk(mu_);
  if (!admit(app, event_id, now)) {
    ++suppressed_;
    return false;
  }
  EventRecord ev;
  ev.time_us = now;
  ev.type = type;
  ev.event_id = event_id;
  std::strncpy(ev.app, app, kAppNameMax - 1);
  const int n = std::vsnprintf(ev.text, sizeof ev.text, fmt ? fmt : "", ap);
  if (n < 0) std::strncpy(ev.text, "(bad event format)", sizeof ev.text - 1);
  ++sent_;
  if (cfg_.console && static_cast<int>(type) >= static_cast<int>(cfg_.console_min)) {
    std::fprintf(stdout, "EVS %10.6f %-8s %-10s %4u %s\n", static_cast<double>(now) / 1e6, to_string(type), ev.app,
                 event_id, ev.text);
    std::fflush(stdout);
  }
  for (EventSink* s : sinks_) {
    if (s) s->on_event(ev);
  }
  if (sb_) {
    init_tlm(pkt_, kEventMid);
    set_timestamp_us(&pkt_, now);
    std::memcpy(pkt_.app, ev.app, sizeof pkt_.app);
    pkt_.event_id = event_id;
    pkt_.type = static_cast<std::uint8_t>(type);
    std::memcpy(pkt_.text, ev.text, sizeof ev.text);
    // No subscriber is normal (no telemetry output app running); other statuses are counted
    // by the bus itself, and an event about a failed event would recurse.
    (void)sb_->publish(&pkt_, sizeof pkt_);
  }
  return true;
}

void EventService::set_console(bool on) {
  std::lock_guard<std::mutex> lk(mu_);
  cfg_.console = on;
}

bool EventService::add_sink(EventSink* sink) {
  std::lock_guard<std::mutex> lk(mu_);
  for (EventSink*& s : sinks_) {
    if (s == sink) return true;
  }
  for (EventSink*& s : sinks_) {
    if (s == nullptr) {
      s = sink;
      return true;
    }
  }
  return false;
}

void EventService::remove_sink(EventSink* sink) {
  std::lock_guard<std::mutex> lk(mu_);
  for (EventSink*& s : sinks_) {
    if (s == sink) s = nullptr;
  }
}

std::uint32_t EventService::sent_count() const {
  std::lock_guard<std::mutex> lk(mu_);
  return sent_;
}
std::uint32_t EventService::suppressed_count() const {
  std::lock_guard<std::mutex> lk(mu_);
  return suppressed_;
}
void EventService::reset_counters() {
  std::lock_guard<std::mutex> lk(mu_);
  sent_ = 0;
  suppressed_ = 0;
}
void EventService::reset_filters() {
  std::lock_guard<std::mutex> lk(mu_);
  std::memset(filters_, 0, sizeof filters_);
}

void EventService::describe(MessageDictionary& dict) {
  (void)add_tlm<EventPacket>(dict, "EVS.EVENT", kEventMid, "Event message (every app, rate-limited per app and event id)");
}

void EventCapture::on_event(const EventRecord& ev) {
  std::lock_guard<std::mutex> lk(mu_);
  ring_[total_ % kCapacity] = ev;
  ++total_;
}

const EventRecord& EventCapture::at(std::size_t i) const {
  std::lock_guard<std::mutex> lk(mu_);
  const std::size_t n = total_ < kCapacity ? total_ : kCapacity;
  const std::size_t first = total_ - n;
  return ring_[(first + (i < n ? i : n - 1)) % kCapacity];
}

std::size_t EventCapture::count_id(std::uint16_t id, const char* app) const {
  std::size_t c = 0;
  const std::size_t n = count();
  for (std::size_t i = 0; i < n; ++i) {
    const EventRecord& e = at(i);
    if (e.event_id == id && (app == nullptr || std::strcmp(e.app, app) == 0)) ++c;
  }
  return c;
}

bool EventCapture::contains(const char* s) const {
  const std::size_t n = count();
  for (std::size_t i = 0; i < n; ++i) {
    if (std::strstr(at(i).text, s) != nullptr) return true;
  }
  return false;
}

}  // namespace fsw

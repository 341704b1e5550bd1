#include "gnd_console.hpp"

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <fsw/event.hpp>

#include "gnd_codec.hpp"
#include "gnd_segment.hpp"
#include "gnd_tlm_view.hpp"

namespace gnd {

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += ch;
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

bool loopback_host(const std::string& host) {
  const std::string name =
      host.rfind('[', 0) == 0 ? host.substr(0, host.find(']') + 1) : host.substr(0, host.find(':'));
  if (name == "localhost" || name == "[::1]") return true;
  // 127.a.b.c as an address literal only: "127.0.0.1.example.org" is a name like any other.
  if (name.rfind("127.", 0) != 0) return false;
  std::size_t dots = 0;
  for (const char ch : name) {
    if (ch == '.') {
      ++dots;
    } else if (!std::isdigit(static_cast<unsigned char>(ch))) {
      return false;
    }
  }
  return dots == 3;
}

bool StreamQueue::push(const std::string& msg) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_ || q_.size() >= capacity_) {
      ++dropped_;
      return false;
    }
    q_.push_back(msg);
  }
  cv_.notify_one();
  return true;
}

std::size_t StreamQueue::pop_sse(std::string& out, std::size_t max_msgs, int timeout_ms) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return closed_ || !q_.empty(); });
  std::size_t n = 0;
  while (n < max_msgs && !q_.empty()) {
    out += "data: ";
    out += q_.front();
    out += "\n\n";
    q_.pop_front();
    ++n;
  }
  return n;
}

void StreamQueue::close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closed_ = true;
  }
  cv_.notify_all();
}

bool StreamQueue::closed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return closed_;
}

std::uint64_t StreamQueue::dropped() const {
  std::lock_guard<std::mutex> lock(mu_);
  return dropped_;
}

std::size_t StreamQueue::depth() const {
  std::lock_guard<std::mutex> lock(mu_);
  return q_.size();
}

namespace {

// Integers the page's JavaScript numbers hold exactly (2^53) go as numbers; larger ones and
// hex-formatted fields as the text gnd tlm prints.
std::string value_json(const FieldValue& v) {
  if (v.is_text) return json_string(v.text);
  if (v.is_integer) {
    const bool small = v.i64 != 0 ? std::llabs(v.i64) < (1LL << 53) : v.u64 < (1ULL << 53);
    if (value_format(v.name, v.type) == ValueFormat::kHex || !small) return json_string(format_value(v));
    return format_value(v);
  }
  if (!std::isfinite(v.value)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v.value);
  return buf;
}

std::string fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

ConsoleState::ConsoleState(const fsw::MessageDictionary& dict, std::size_t images_kept, std::size_t events_kept)
    : dict_(dict), images_kept_(images_kept), events_kept_(events_kept) {}

std::string ConsoleState::telemetry_json(const fsw::MessageDesc& d, const std::uint8_t* p, std::size_t len,
                                         std::uint64_t rx_unix_us, std::uint32_t count) const {
  std::string o = "{\"k\":\"t\",\"m\":" + std::to_string(d.mid) + ",\"c\":" + std::to_string(count) +
                  ",\"q\":" + std::to_string(fsw::get_sequence(p)) +
                  ",\"t\":" + fixed(static_cast<double>(fsw::get_timestamp_us(p)) * 1e-6, 6) +
                  ",\"rx\":" + fixed(static_cast<double>(rx_unix_us) * 1e-3, 3) + ",\"v\":[";
  bool first = true;
  for (const FieldValue& v : decode_fields(d, p, len)) {
    if (!first) o += ',';
    first = false;
    o += value_json(v);
  }
  return o + "]}";
}

std::string ConsoleState::event_json(const std::uint8_t* p, std::size_t len, std::uint64_t rx_unix_us) const {
  fsw::EventPacket ev{};
  std::memcpy(&ev, p, std::min(len, sizeof ev));
  ev.app[sizeof ev.app - 1] = '\0';
  ev.text[sizeof ev.text - 1] = '\0';
  return "{\"k\":\"e\",\"t\":" + fixed(static_cast<double>(fsw::get_timestamp_us(p)) * 1e-6, 6) +
         ",\"rx\":" + fixed(static_cast<double>(rx_unix_us) * 1e-3, 3) + ",\"app\":" + json_string(ev.app) +
         ",\"id\":" + std::to_string(ev.event_id) + ",\"sev\":" +
         json_string(fsw::to_string(static_cast<fsw::EventType>(ev.type))) + ",\"text\":" + json_string(ev.text) + "}";
}

void ConsoleState::feed_image(const fsw::MessageDesc& d, const std::uint8_t* p, std::size_t len,
                              std::vector<std::string>& out) {
  to::SegmentView seg;
  if (!segment_from_packet(d, p, len, seg)) return;
  Reassembly& ra = reassembly_[d.mid];
  if (!ra.r) ra.r = std::make_unique<to::ImageReassembler>();
  const std::uint32_t lost_before = ra.r->images_lost();
  const bool complete = ra.r->add(seg) == to::SegmentResult::kComplete;
  c_.images_lost += ra.r->images_lost() - lost_before;
  if (!complete) return;
  ConsoleImage img;
  img.number = next_image_number_++;
  img.image_id = ra.r->image_id();
  img.source = d.name;
  img.time_s = static_cast<double>(fsw::get_timestamp_us(p)) * 1e-6;
  img.jpeg.assign(reinterpret_cast<const char*>(ra.r->image()), ra.r->image_bytes());
  ++c_.images;
  out.push_back("{\"k\":\"i\",\"n\":" + std::to_string(img.number) + ",\"id\":" + std::to_string(img.image_id) +
                ",\"src\":" + json_string(img.source) + ",\"t\":" + fixed(img.time_s, 3) +
                ",\"bytes\":" + std::to_string(img.jpeg.size()) + "}");
  images_.push_back(std::move(img));
  while (images_.size() > images_kept_) images_.pop_front();
}

void ConsoleState::ingest(const std::uint8_t* p, std::size_t len, std::uint64_t rx_unix_us,
                          std::vector<std::string>& out) {
  std::lock_guard<std::mutex> lock(mu_);
  ++c_.datagrams;
  if (len < fsw::kTlmHeaderSize) {
    ++c_.malformed;
    return;
  }
  const fsw::MsgId mid = fsw::get_msg_id(p);
  // Events are read as gnd tlm reads them (the text may be shorter than its capacity).
  if (mid == fsw::kEventMid && len >= sizeof(fsw::EventPacket) - sizeof(fsw::EventPacket::text)) {
    ++c_.events;
    std::string e = event_json(p, len, rx_unix_us);
    events_.push_back(e);
    while (events_.size() > events_kept_) events_.pop_front();
    out.push_back(std::move(e));
    return;
  }
  if (fsw::get_total_length(p) != len) {
    ++c_.malformed;
    return;
  }
  const fsw::MessageDesc* d = find_telemetry(dict_, mid);
  if (d == nullptr) {
    ++c_.unknown;
    return;
  }
  ++c_.telemetry;
  const std::uint32_t count = ++counts_[mid];
  std::string t = telemetry_json(*d, p, len, rx_unix_us, count);
  latest_[mid] = t;
  out.push_back(std::move(t));
  feed_image(*d, p, len, out);
}

std::string ConsoleState::snapshot_json() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string o = "{\"latest\":[";
  bool first = true;
  for (const auto& kv : latest_) {
    o += (first ? "" : ",") + kv.second;
    first = false;
  }
  o += "],\"events\":[";
  first = true;
  for (const std::string& e : events_) {
    o += (first ? "" : ",") + e;
    first = false;
  }
  o += "],\"images\":[";
  first = true;
  for (const ConsoleImage& img : images_) {
    o += std::string(first ? "" : ",") + "{\"k\":\"i\",\"n\":" + std::to_string(img.number) +
         ",\"id\":" + std::to_string(img.image_id) + ",\"src\":" + json_string(img.source) +
         ",\"t\":" + fixed(img.time_s, 3) + ",\"bytes\":" + std::to_string(img.jpeg.size()) + "}";
    first = false;
  }
  return o + "]}";
}

bool ConsoleState::image(std::uint32_t number, std::string& jpeg) const {
  std::lock_guard<std::mutex> lock(mu_);
  for (const ConsoleImage& img : images_) {
    if (img.number == number) {
      jpeg = img.jpeg;
      return true;
    }
  }
  return false;
}

ConsoleCounters ConsoleState::counters() const {
  std::lock_guard<std::mutex> lock(mu_);
  return c_;
}

std::string ConsoleState::packet_counts_json() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string o = "{";
  bool first = true;
  for (const auto& kv : counts_) {
    const fsw::MessageDesc* d = find_telemetry(dict_, kv.first);
    if (d == nullptr) continue;
    o += std::string(first ? "" : ",") + json_string(d->name) + ":" + std::to_string(kv.second);
    first = false;
  }
  return o + "}";
}

void ConsoleState::reset() {
  std::lock_guard<std::mutex> lock(mu_);
  latest_.clear();
  counts_.clear();
  events_.clear();
  images_.clear();
  reassembly_.clear();
  c_ = ConsoleCounters{};
}

}  // namespace gnd

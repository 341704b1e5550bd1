// gnd serve's logic without sockets or HTTP: the bounded per-browser stream queue, the
// console state fed by telemetry datagrams (latest packets, event history, reassembled
// diagnostic images) and the JSON the page reads. All bounded: a flood cannot grow memory.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fsw/msg.hpp>

#include "to_image.hpp"

namespace gnd {

// JSON string literal (quotes included) with control characters escaped.
std::string json_string(const std::string& s);

// True for an HTTP Host header naming this machine's loopback: "127.0.0.1:8080",
// "localhost:8080", "[::1]:8080" (the port is not checked).
bool loopback_host(const std::string& host_header);

// One browser's update stream. The ingest thread pushes; the client's HTTP thread pops.
// When the queue is full the new message is dropped and counted (the page shows drops).
class StreamQueue {
 public:
  explicit StreamQueue(std::size_t capacity) : capacity_(capacity) {}
  // False when the message was dropped (queue full or closed).
  bool push(const std::string& msg);
  // Waits up to timeout_ms for at least one message, then appends up to max_msgs of them to
  // out as Server-Sent Events ("data: ...\n\n"). Returns the number appended.
  std::size_t pop_sse(std::string& out, std::size_t max_msgs, int timeout_ms);
  void close();
  bool closed() const;
  std::uint64_t dropped() const;
  std::size_t depth() const;
  std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::string> q_;
  std::uint64_t dropped_ = 0;
  bool closed_ = false;
};

// A reassembled diagnostic image kept for the camera panel.
struct ConsoleImage {
  std::uint32_t number = 0;   // console-wide, increasing (the page's handle)
  std::uint32_t image_id = 0; // the sender's id
  std::string source;         // "VISION.DIAG", "TO.IMAGE_SEGMENT"
  double time_s = 0;          // mission time of the last segment
  std::string jpeg;
};

struct ConsoleCounters {
  std::uint64_t datagrams = 0;
  std::uint64_t telemetry = 0;
  std::uint64_t events = 0;
  std::uint64_t unknown = 0;     // mid not in the dictionary
  std::uint64_t malformed = 0;   // length field disagrees with the datagram
  std::uint64_t images = 0;
  std::uint64_t images_lost = 0;
};

class ConsoleState {
 public:
  ConsoleState(const fsw::MessageDictionary& dict, std::size_t images_kept, std::size_t events_kept);

  // Decodes one datagram received at rx_unix_us; appends the page messages it produces
  // (a telemetry or event message, and an image message when an image completes) to out.
  void ingest(const std::uint8_t* p, std::size_t len, std::uint64_t rx_unix_us, std::vector<std::string>& out);
  // Everything a newly connected page needs: the latest message of each packet, recent
  // events and the kept images' list, as one JSON object.
  std::string snapshot_json() const;
  bool image(std::uint32_t number, std::string& jpeg) const;
  ConsoleCounters counters() const;
  // Per-packet received counts, JSON object {"NAME": count}.
  std::string packet_counts_json() const;
  // Forget everything (replay seek).
  void reset();

 private:
  struct Reassembly {
    std::unique_ptr<to::ImageReassembler> r;
  };
  std::string telemetry_json(const fsw::MessageDesc& d, const std::uint8_t* p, std::size_t len,
                             std::uint64_t rx_unix_us, std::uint32_t count) const;
  std::string event_json(const std::uint8_t* p, std::size_t len, std::uint64_t rx_unix_us) const;
  void feed_image(const fsw::MessageDesc& d, const std::uint8_t* p, std::size_t len, std::vector<std::string>& out);

  const fsw::MessageDictionary& dict_;
  const std::size_t images_kept_;
  const std::size_t events_kept_;
  mutable std::mutex mu_;
  std::map<fsw::MsgId, std::string> latest_;       // one entry per dictionary packet at most
  std::map<fsw::MsgId, std::uint32_t> counts_;
  std::deque<std::string> events_;
  std::deque<ConsoleImage> images_;
  std::map<fsw::MsgId, Reassembly> reassembly_;    // one per image-carrying packet
  std::uint32_t next_image_number_ = 1;
  ConsoleCounters c_;
};

// The dictionary as the page uses it: packets with their columns in decode order (format,
// unit, range, enum labels and bit names read from the field descriptions), commands with
// their arguments, and the abort and hold commands.
std::string page_dictionary_json(const fsw::MessageDictionary& dict);

// Enumeration labels written in a field description: "mode (0 idle,1 takeoff,...)" or
// "0 none, 1 kill line not open" -> {0:"idle",...}; "bit0 valid, bit1 stale" -> bits.
// Fewer than two labels is not an enumeration (empty map).
std::map<int, std::string> description_enum(const std::string& description);
std::map<int, std::string> description_bits(const std::string& description);

}  // namespace gnd

// In-memory fsw::dev::DatagramPort for app tests: a test queues datagrams (deliver), sets the
// queue's drop counter (set_queue_drops) and reads what the app sent (sent_datagrams). No
// network, no timing: a queued datagram is seen by the app's next receive().
#pragma once

#include <cstdint>
#include <cstring>
#include <deque>
#include <vector>

#include "fsw/devices.hpp"

namespace test_support {

class FakeDatagramPort final : public fsw::dev::DatagramPort {
 public:
  struct Sent {
    fsw::dev::DatagramAddress to;
    std::vector<std::uint8_t> bytes;
  };

  fsw::dev::DevStatus open(const fsw::dev::DatagramAddress& bind_to, bool shared) override {
    if (refuse_open) {
      last_error_ = 98;  // EADDRINUSE
      return fsw::dev::DevStatus::kError;
    }
    open_ = true;
    requested_ = bind_to;
    bound_ = bind_to;
    shared_ = shared;
    if (bound_.port == 0) bound_.port = 40000;  // "any free port"
    return fsw::dev::DevStatus::kOk;
  }
  void close() override { open_ = false; }
  bool is_open() const override { return open_; }
  std::uint16_t local_port() const override { return open_ ? bound_.port : 0; }
  int last_error() const override { return last_error_; }
  fsw::dev::DevStatus set_receive_queue(std::uint32_t bytes) override {
    queue_bytes = bytes;
    return fsw::dev::DevStatus::kOk;
  }
  fsw::dev::DevStatus receive(fsw::dev::DatagramSlot* slots, std::size_t count, std::size_t& received) override {
    received = 0;
    if (!open_) return fsw::dev::DevStatus::kNotOpen;
    ++receive_calls;
    while (received < count && !queue_.empty()) {
      fsw::dev::DatagramSlot& s = slots[received];
      const std::vector<std::uint8_t>& d = queue_.front();
      s.truncated = d.size() > s.capacity;
      s.length = s.truncated ? s.capacity : d.size();
      if (s.length > 0) std::memcpy(s.data, d.data(), s.length);
      s.from = fsw::dev::DatagramAddress{0x7F000001u, 50000};
      queue_.pop_front();
      ++received;
      ++counters_.received;
    }
    return received > 0 ? fsw::dev::DevStatus::kOk : fsw::dev::DevStatus::kNoData;
  }
  fsw::dev::DevStatus send(const fsw::dev::DatagramAddress& to, const void* data, std::size_t length) override {
    if (!open_) return fsw::dev::DevStatus::kNotOpen;
    if (refuse_send) {
      ++counters_.send_errors;
      return fsw::dev::DevStatus::kError;
    }
    const std::uint8_t* p = static_cast<const std::uint8_t*>(data);
    sent_datagrams.push_back(Sent{to, std::vector<std::uint8_t>(p, p + length)});
    ++counters_.sent;
    return fsw::dev::DevStatus::kOk;
  }
  fsw::dev::DevStatus queue_drops(std::uint32_t& total) override {
    if (!open_) return fsw::dev::DevStatus::kNotOpen;
    ++drop_reads;
    total = drops_;
    return fsw::dev::DevStatus::kOk;
  }
  const fsw::dev::DatagramCounters& counters() const override { return counters_; }
  void reset_counters() override { counters_ = fsw::dev::DatagramCounters{}; }

  // Test side.
  void deliver(const std::vector<std::uint8_t>& datagram) { queue_.push_back(datagram); }
  void set_queue_drops(std::uint32_t total) { drops_ = total; }
  std::size_t queued() const { return queue_.size(); }
  const fsw::dev::DatagramAddress& requested() const { return requested_; }  // what open() asked for
  bool shared() const { return shared_; }

  bool refuse_open = false;
  bool refuse_send = false;
  std::uint32_t queue_bytes = 0;
  std::uint32_t receive_calls = 0;
  std::uint32_t drop_reads = 0;
  std::vector<Sent> sent_datagrams;

 private:
  bool open_ = false;
  bool shared_ = false;
  int last_error_ = 0;
  std::uint32_t drops_ = 0;
  fsw::dev::DatagramAddress requested_{};
  fsw::dev::DatagramAddress bound_{};
  fsw::dev::DatagramCounters counters_{};
  std::deque<std::vector<std::uint8_t>> queue_;
};

}  // namespace test_support

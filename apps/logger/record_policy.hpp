// Which bus messages the logger records, and how often. Plain logic, no bus.
#pragma once

#include <cstddef>
#include <cstdint>

namespace logger {

class RecordPolicy {
 public:
  static constexpr std::size_t kMaxIds = 32;

  // every_n = 1 records every packet of that id, 10 every tenth. False when full or every_n 0.
  bool add(std::uint16_t msg_id, std::uint32_t every_n);
  // Counts the packet and says whether this one is recorded.
  bool should_record(std::uint16_t msg_id);
  void set_frame_every(std::uint32_t every_n) { frame_every_ = every_n == 0 ? 1 : every_n; }
  bool should_record_frame();
  std::size_t size() const { return count_; }
  std::uint16_t id_at(std::size_t i) const { return entries_[i].id; }
  std::uint32_t ignored() const { return ignored_; }  // packets of ids not in the policy

 private:
  struct Entry {
    std::uint16_t id;
    std::uint32_t every_n;
    std::uint32_t seen;
  };
  Entry entries_[kMaxIds] = {};
  std::size_t count_ = 0;
  std::uint32_t frame_every_ = 1;
  std::uint32_t frames_seen_ = 0;
  std::uint32_t ignored_ = 0;
};

}  // namespace logger

#include "record_policy.hpp"

namespace logger {

bool RecordPolicy::add(std::uint16_t msg_id, std::uint32_t every_n) {
  if (every_n == 0 || count_ >= kMaxIds) return false;
  for (std::size_t i = 0; i < count_; ++i) {
    if (entries_[i].id == msg_id) {
      entries_[i].every_n = every_n;
      return true;
    }
  }
  entries_[count_++] = Entry{msg_id, every_n, 0};
  return true;
}

bool RecordPolicy::should_record(std::uint16_t msg_id) {
  for (std::size_t i = 0; i < count_; ++i) {
    Entry& e = entries_[i];
    if (e.id == msg_id) {
      const bool rec = (e.seen % e.every_n) == 0;  // the first packet is always kept
      ++e.seen;
      return rec;
    }
  }
  ++ignored_;
  return false;
}

bool RecordPolicy::should_record_frame() {
  const bool rec = (frames_seen_ % frame_every_) == 0;
  ++frames_seen_;
  return rec;
}

}  // namespace logger

// gnd serve --replay FILE: a recording (gnd record) played through the console with a time
// slider. The player owns its thread; the console feeds each record to the same ingest path
// as live datagrams.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "gnd_record.hpp"

namespace gnd {

class ReplayPlayer {
 public:
  // Records beyond this are not loaded (a 10-minute flight is well under it).
  static constexpr std::size_t kMaxRecords = 4000000;
  // On a seek, this much of the past before the target is fed again so plots have history.
  static constexpr double kSeekHistoryS = 60.0;

  bool load(const std::string& file, std::string& error);
  // feed(bytes, len, rx_unix_us) for each record in order; reset() before a seek's refill.
  void start(std::function<void(const std::uint8_t*, std::size_t, std::uint64_t)> feed, std::function<void()> reset);
  void stop();
  // Page controls: play, pause, speed (x), seek (seconds from the start).
  bool control(const std::string& action, double value, std::string& error);
  std::string status_json() const;
  double duration_s() const;

 private:
  void run();
  std::size_t index_at(double t_s) const;

  std::vector<Record> records_;
  std::function<void(const std::uint8_t*, std::size_t, std::uint64_t)> feed_;
  std::function<void()> reset_;
  mutable std::mutex mu_;
  std::size_t next_ = 0;      // next record to feed
  bool paused_ = false;
  double speed_ = 1.0;
  double seek_to_s_ = -1;     // pending seek
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace gnd

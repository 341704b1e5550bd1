#include "gnd_serve_replay.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace gnd {

bool ReplayPlayer::load(const std::string& file, std::string& error) {
  RecordReader r;
  if (!r.open(file, &error)) return false;
  Record rec;
  bool truncated = false;
  while (records_.size() < kMaxRecords && r.next(rec, &truncated)) records_.push_back(rec);
  if (records_.empty()) {
    error = file + " holds no records";
    return false;
  }
  return true;
}

double ReplayPlayer::duration_s() const {
  return records_.empty() ? 0 : static_cast<double>(records_.back().rx_unix_us - records_.front().rx_unix_us) * 1e-6;
}

std::size_t ReplayPlayer::index_at(double t_s) const {
  const std::uint64_t at = records_.front().rx_unix_us + static_cast<std::uint64_t>(std::max(0.0, t_s) * 1e6);
  const auto it = std::lower_bound(records_.begin(), records_.end(), at,
                                   [](const Record& r, std::uint64_t t) { return r.rx_unix_us < t; });
  return static_cast<std::size_t>(it - records_.begin());
}

void ReplayPlayer::start(std::function<void(const std::uint8_t*, std::size_t, std::uint64_t)> feed,
                         std::function<void()> reset) {
  feed_ = std::move(feed);
  reset_ = std::move(reset);
  thread_ = std::thread(&ReplayPlayer::run, this);
}

void ReplayPlayer::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

bool ReplayPlayer::control(const std::string& action, double value, std::string& error) {
  std::lock_guard<std::mutex> lock(mu_);
  if (action == "play") {
    paused_ = false;
  } else if (action == "pause") {
    paused_ = true;
  } else if (action == "speed" && value > 0 && value <= 100) {
    speed_ = value;
  } else if (action == "seek" && value >= 0 && value <= duration_s() + 1) {
    seek_to_s_ = value;
  } else {
    error = "replay control: play, pause, speed (0 < x <= 100) or seek (0 .. " + std::to_string(duration_s()) + " s)";
    return false;
  }
  return true;
}

std::string ReplayPlayer::status_json() const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::size_t i = std::min(next_, records_.size() - 1);
  char buf[200];
  std::snprintf(buf, sizeof buf, "{\"pos_s\":%.3f,\"dur_s\":%.3f,\"paused\":%s,\"speed\":%.3g,\"records\":%zu}",
                static_cast<double>(records_[i].rx_unix_us - records_.front().rx_unix_us) * 1e-6, duration_s(),
                paused_ ? "true" : "false", speed_, records_.size());
  return buf;
}

void ReplayPlayer::run() {
  using Clock = std::chrono::steady_clock;
  // The wall-clock instant that corresponds to record `anchor`.
  std::size_t anchor = 0;
  Clock::time_point anchor_wall = Clock::now();
  double anchor_speed = speed_;
  while (!stop_) {
    std::size_t i;
    bool paused;
    double seek;
    double speed;
    {
      std::lock_guard<std::mutex> lock(mu_);
      seek = seek_to_s_;
      seek_to_s_ = -1;
      paused = paused_;
      speed = speed_;
      if (seek >= 0) next_ = index_at(seek);
      i = next_;
    }
    if (seek >= 0) {
      // Refill the page with the history before the target, as fast as it goes.
      reset_();
      for (std::size_t k = index_at(std::max(0.0, seek - kSeekHistoryS)); k < i && !stop_; ++k) {
        feed_(records_[k].bytes.data(), records_[k].bytes.size(), records_[k].rx_unix_us);
      }
    }
    if (paused || i >= records_.size()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      anchor = i;
      anchor_wall = Clock::now();
      continue;
    }
    if (seek >= 0 || speed != anchor_speed) {
      anchor = i;
      anchor_wall = Clock::now();
      anchor_speed = speed;
    }
    const double due_s =
        static_cast<double>(records_[i].rx_unix_us - records_[anchor].rx_unix_us) * 1e-6 / anchor_speed;
    const double ahead_s = due_s - std::chrono::duration<double>(Clock::now() - anchor_wall).count();
    if (ahead_s > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(std::min(ahead_s, 0.05)));
      continue;
    }
    feed_(records_[i].bytes.data(), records_[i].bytes.size(), records_[i].rx_unix_us);
    std::lock_guard<std::mutex> lock(mu_);
    if (next_ == i) next_ = i + 1;
  }
}

}  // namespace gnd

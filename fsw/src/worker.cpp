#include "fsw/worker.hpp"

#include <cstring>

#include "fsw/clock.hpp"
#include "fsw/sb.hpp"

namespace fsw {

bool WorkerOutput::add(const void* packet, std::size_t len) {
  if (packet == nullptr || count_ >= kWorkerOutputPackets || len > kWorkerOutputBytes - used_) return false;
  std::memcpy(data_ + used_, packet, len);
  offset_[count_] = static_cast<std::uint16_t>(used_);
  len_[count_] = static_cast<std::uint16_t>(len);
  used_ += len;
  ++count_;
  return true;
}

const std::uint8_t* WorkerOutput::packet(std::size_t i, std::size_t& len) const {
  if (i >= count_) {
    len = 0;
    return nullptr;
  }
  len = len_[i];
  return data_ + offset_[i];
}

Worker::Worker(WorkerTask& task, SoftwareBus& sb, const Clock& clock, const WorkerConfig& cfg)
    : task_(task), sb_(sb), clock_(clock), cfg_(cfg), lockstep_(clock.is_lockstep()) {}

Worker::~Worker() {
  stop();
  std::lock_guard<std::mutex> lk(mu_);
  if (has_pending_) {
    task_.discard(pending_, pending_len_);
    has_pending_ = false;
  }
}

bool Worker::start() {
  if (lockstep_) return true;
  std::lock_guard<std::mutex> lk(mu_);
  if (running_) return true;
  stop_ = false;
  try {
    thread_ = std::thread(&Worker::thread_main, this);
  } catch (...) {
    return false;
  }
  running_ = true;
  return true;
}

void Worker::stop() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!running_) return;
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lk(mu_);
  running_ = false;
}

bool Worker::post(const void* input, std::size_t len) {
  if (input == nullptr || len > kWorkerInputMax) return false;
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (has_pending_) {
      // Newest input wins; the waiting one will never run.
      task_.discard(pending_, pending_len_);
      ++stats_.skipped;
    }
    std::memcpy(pending_, input, len);
    pending_len_ = len;
    has_pending_ = true;
    ++stats_.posted;
  }
  if (!lockstep_) cv_.notify_one();
  return true;
}

void Worker::publish_outputs(WorkerOutput& out) {
  for (std::size_t i = 0; i < out.count(); ++i) {
    std::size_t len = 0;
    const std::uint8_t* p = out.packet(i, len);
    const SbStatus st = sb_.publish(p, len);
    if (st == SbStatus::kOk || st == SbStatus::kNoRoute) {
      ++stats_.output_packets;
    } else {
      ++stats_.publish_errors;
    }
  }
  out.clear();
}

void Worker::thread_main() {
  std::unique_lock<std::mutex> lk(mu_);
  while (!stop_) {
    cv_.wait(lk, [this] { return stop_ || has_pending_; });
    if (stop_) break;
    std::memcpy(current_, pending_, pending_len_);
    current_len_ = pending_len_;
    has_pending_ = false;
    stats_.busy = true;
    const std::uint64_t started_us = clock_.now_us();
    stats_.run_started_us = started_us;
    lk.unlock();
    std::uint32_t exceptions = 0;
    // The task runs without the lock, so post() from the scheduled path never waits on it.
    const std::uint64_t t0 = RealClock::monotonic_ns();
    out_.clear();
    try {
      task_.run(current_, current_len_, started_us, out_);
    } catch (...) {
      out_.clear();  // a throwing task loses this run's output, never the thread
      ++exceptions;
    }
    const std::uint64_t dt_us = (RealClock::monotonic_ns() - t0) / 1000u;
    // Publish without the worker lock: post() must never wait behind the bus.
    std::uint32_t ok = 0, bad = 0;
    for (std::size_t i = 0; i < out_.count(); ++i) {
      std::size_t len = 0;
      const std::uint8_t* p = out_.packet(i, len);
      const SbStatus st = sb_.publish(p, len);
      if (st == SbStatus::kOk || st == SbStatus::kNoRoute) {
        ++ok;
      } else {
        ++bad;
      }
    }
    out_.clear();
    lk.lock();
    stats_.last_run_us = dt_us;
    if (dt_us > stats_.max_run_us) stats_.max_run_us = dt_us;
    ++stats_.runs;
    stats_.output_packets += ok;
    stats_.publish_errors += bad;
    stats_.exceptions += exceptions;
    stats_.busy = false;
  }
}

void Worker::step(std::uint64_t now_us) {
  if (!lockstep_) return;
  std::unique_lock<std::mutex> lk(mu_);
  if (holding_ && now_us >= release_at_us_) {
    publish_outputs(out_);
    holding_ = false;
    stats_.busy = false;
  }
  if (holding_ || !has_pending_) return;
  std::memcpy(current_, pending_, pending_len_);
  current_len_ = pending_len_;
  has_pending_ = false;
  stats_.busy = true;
  stats_.run_started_us = now_us;
  out_.clear();
  lk.unlock();
  std::uint32_t exceptions = 0;
  try {
    task_.run(current_, current_len_, now_us, out_);
  } catch (...) {
    out_.clear();
    ++exceptions;
  }
  lk.lock();
  stats_.exceptions += exceptions;
  ++stats_.runs;
  const std::uint64_t lat = out_.latency_us() ? out_.latency_us() : cfg_.lockstep_latency_us;
  release_at_us_ = now_us + lat;
  holding_ = true;
  if (lat == 0) {
    publish_outputs(out_);
    holding_ = false;
    stats_.busy = false;
  }
}

WorkerStats Worker::stats() const {
  std::lock_guard<std::mutex> lk(mu_);
  return stats_;
}

}  // namespace fsw

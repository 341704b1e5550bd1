// Bounded waiting for tests that depend on another thread, another process or the kernel
// (loopback delivery can be deferred to ksoftirqd on a busy machine).
//
// A loaded machine may only make such a test slower, never make it fail: wait for the
// condition itself with a generous wall-clock bound, never for a fixed time, and never assert
// that something happened within N ms.
#pragma once

#include <chrono>
#include <cstdint>
#include <thread>

namespace test_support {

// Ten seconds: two orders of magnitude above anything these tests wait for on an idle
// machine, far below the suites' CTest timeouts.
constexpr std::uint32_t kGenerousTimeoutMs = 10000;

// Polls pred until it holds (true) or timeout_ms of wall time have passed (false).
template <class Pred>
bool wait_until(Pred pred, std::uint32_t timeout_ms = kGenerousTimeoutMs, std::uint32_t poll_us = 500) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return pred();
    std::this_thread::sleep_for(std::chrono::microseconds(poll_us));
  }
  return true;
}

}  // namespace test_support

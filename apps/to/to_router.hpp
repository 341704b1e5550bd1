// Telemetry output routing: which message ids go to the ground and how often.
// Pure logic: the app shell feeds it (mid, time) and sends what it allows.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include <fsw/msg.hpp>

namespace to {

struct Route {
  fsw::MsgId mid = 0;
  std::uint32_t min_interval_us = 0;  // 0: every packet; else at most one per interval
};

struct RouteStats {
  fsw::MsgId mid = 0;
  std::uint32_t sent = 0;
  std::uint32_t rate_dropped = 0;  // suppressed by the rate limit (not an error)
};

class TelemetryRouter {
 public:
  static constexpr std::size_t kMaxRoutes = 64;

  // Replaces the route set (start-up or table activation). False if too many or a
  // duplicate / non-telemetry id: the previous set is kept.
  bool set_routes(const Route* routes, std::size_t count);
  // True if this packet should go to the ground now; updates the route's counters.
  bool admit(fsw::MsgId mid, std::uint64_t now_us);
  bool routed(fsw::MsgId mid) const { return mid <= fsw::kMaxMsgId && index_[mid] != kNone; }
  std::size_t route_count() const { return count_; }
  const RouteStats& stats(std::size_t i) const { return stats_[i]; }
  std::uint32_t unrouted() const { return unrouted_; }
  void reset_counters();

 private:
  static constexpr std::uint8_t kNone = 0xFF;
  std::array<Route, kMaxRoutes> routes_{};
  std::array<RouteStats, kMaxRoutes> stats_{};
  std::array<std::uint64_t, kMaxRoutes> last_sent_us_{};
  std::array<bool, kMaxRoutes> ever_sent_{};
  std::array<std::uint8_t, fsw::kMaxMsgId + 1> index_{};
  std::size_t count_ = 0;
  std::uint32_t unrouted_ = 0;
  bool index_ready_ = false;
};

}  // namespace to

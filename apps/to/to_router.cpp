#include "to_router.hpp"

namespace to {

bool TelemetryRouter::set_routes(const Route* routes, std::size_t count) {
  if (count > kMaxRoutes || (count > 0 && routes == nullptr)) return false;
  std::array<std::uint8_t, fsw::kMaxMsgId + 1> index;
  index.fill(kNone);
  for (std::size_t i = 0; i < count; ++i) {
    const fsw::MsgId mid = routes[i].mid;
    if (mid > fsw::kMaxMsgId || fsw::mid_is_cmd(mid) || index[mid] != kNone) return false;
    index[mid] = static_cast<std::uint8_t>(i);
  }
  index_ = index;
  index_ready_ = true;
  for (std::size_t i = 0; i < count; ++i) {
    routes_[i] = routes[i];
    stats_[i] = RouteStats{routes[i].mid, 0, 0};
    last_sent_us_[i] = 0;
    ever_sent_[i] = false;
  }
  count_ = count;
  return true;
}

bool TelemetryRouter::admit(fsw::MsgId mid, std::uint64_t now_us) {
  if (!index_ready_ || !routed(mid)) {
    ++unrouted_;
    return false;
  }
  const std::uint8_t i = index_[mid];
  const Route& r = routes_[i];
  if (ever_sent_[i] && r.min_interval_us > 0 && now_us - last_sent_us_[i] < r.min_interval_us) {
    ++stats_[i].rate_dropped;
    return false;
  }
  ever_sent_[i] = true;
  last_sent_us_[i] = now_us;
  ++stats_[i].sent;
  return true;
}

void TelemetryRouter::reset_counters() {
  for (std::size_t i = 0; i < count_; ++i) stats_[i] = RouteStats{routes_[i].mid, 0, 0};
  unrouted_ = 0;
}

}  // namespace to

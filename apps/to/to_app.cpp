#include "to_app.hpp"

#include <cstdio>
#include <cstring>

namespace to {

namespace {

bool ends_with_hk(const char* name) {
  const std::size_t n = std::strlen(name);
  return n > 3 && std::strcmp(name + n - 3, ".HK") == 0;
}

}  // namespace

ToApp::ToApp() : ParamApp("to", {kToTableSchema, kToCmdMid, "TO_CMD", 8, 0, true}) {}

std::unique_ptr<fsw::App> make_to_app() { return std::unique_ptr<fsw::App>(new ToApp()); }

void ToApp::register_app_messages(fsw::MessageDictionary& dict) const {
  fsw::add_tlm<ToHkPkt>(dict, "TO.HK", kToHkMid, "Telemetry output housekeeping");
  fsw::add_tlm<ImageSegmentPkt>(dict, "TO.IMAGE_SEGMENT", kToImageSegmentMid,
                                "One segment of a downlinked diagnostic JPEG (gnd images reassembles)");
}

void ToApp::register_tables(fsw::TableCatalog& cat) const { cat.add(&kToTableSchema); }

void ToApp::on_reset_counters() {
  router_.reset_counters();
  forwarded_ = 0;
  send_errors_ = 0;
  pipe_packets_ = 0;
}

// The schema's rule has checked the dotted quad; this is the parse the downlink will use.
bool ToApp::params_valid(const ToParams& p, char* why, std::size_t cap) const {
  fsw::dev::DatagramAddress ep;
  if (fsw::dev::parse_ipv4(p.ground_address, p.ground_port, ep)) return true;
  std::snprintf(why, cap, "ground_address does not parse");
  return false;
}

// At init start() builds the routes; a ground table re-routes at once: the routes it no longer
// has stop reaching the pipe, the new ones are subscribed, and the new address is used.
void ToApp::apply_params(const ToParams& p, const ToParams* previous) {
  (void)fsw::dev::parse_ipv4(p.ground_address, p.ground_port, ground_);  // params_valid() parsed it
  if (previous == nullptr) return;
  for (std::size_t i = 0; i < router_.route_count(); ++i) {
    const fsw::MsgId mid = router_.stats(i).mid;
    bool kept = false;
    for (std::size_t j = 0; j < p.route_count && !kept; ++j) kept = p.routes[j].mid == mid;
    if (!kept) (void)ctx_->sb->unsubscribe(tlm_pipe_, mid);
  }
  build_routes();
  event(kEvtTableActivated, fsw::EventType::kInfo, "ground table applied: %s:%u, %zu routes", p.ground_address,
        p.ground_port, router_.route_count());
}

fsw::Status ToApp::start(fsw::AppContext& ctx) {
  if (ctx.sb->create_pipe("TO_TLM", params().pipe_depth, tlm_pipe_) != fsw::SbStatus::kOk) return fsw::Status::kError;
  // Source port: any free one; the ground listens on ground_port.
  link_ = ctx.devices.telemetry_downlink;
  const fsw::dev::DevStatus st =
      link_ != nullptr ? link_->open(fsw::dev::DatagramAddress{0, 0}, false) : fsw::dev::DevStatus::kNotOpen;
  if (st != fsw::dev::DevStatus::kOk) {
    event(kEvtSocketError, fsw::EventType::kError, "cannot open the telemetry downlink: %s (errno %d)",
          link_ != nullptr ? fsw::dev::to_string(st) : "no downlink device", link_ != nullptr ? link_->last_error() : 0);
  }
  build_routes();
  event(kEvtStarted, fsw::EventType::kInfo, "to sending to %s:%u, %zu routes", params().ground_address,
        params().ground_port, router_.route_count());
  return fsw::Status::kOk;
}

void ToApp::build_routes() {
  // Table routes first (they win), then every *.HK in the dictionary if asked. Called again
  // when the dictionary grows, so apps started after to are covered too.
  std::size_t n = 0;
  for (std::size_t i = 0; i < params().route_count && n < routes_.size(); ++i) routes_[n++] = params().routes[i];
  if (params().downlink_all_hk && ctx_->dict != nullptr) {
    const std::uint32_t hk_interval = interval_from_rate(params().hk_max_rate_hz);
    for (std::size_t i = 0; i < ctx_->dict->size() && n < routes_.size(); ++i) {
      const fsw::MessageDesc& d = ctx_->dict->at(i);
      if (d.kind != fsw::MsgKind::kTelemetry || !ends_with_hk(d.name)) continue;
      bool dup = false;
      for (std::size_t j = 0; j < n && !dup; ++j) dup = routes_[j].mid == d.mid;
      if (!dup) routes_[n++] = Route{d.mid, hk_interval};
    }
    dict_size_seen_ = ctx_->dict->size();
  }
  if (!router_.set_routes(routes_.data(), n)) {
    event(kEvtRouteError, fsw::EventType::kError, "route table refused (%zu routes)", n);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const fsw::SbStatus s = ctx_->sb->subscribe(tlm_pipe_, routes_[i].mid, params().pipe_depth);
    if (s != fsw::SbStatus::kOk && s != fsw::SbStatus::kDuplicate) {
      event(kEvtRouteError, fsw::EventType::kError, "cannot subscribe 0x%04X: %s", routes_[i].mid,
            fsw::to_string(s));
    }
  }
}

void ToApp::forward_packets(std::uint64_t now_us) {
  for (std::uint32_t i = 0; i < params().max_packets_per_cycle; ++i) {
    std::size_t len = 0;
    if (ctx_->sb->receive(tlm_pipe_, buf_.data(), buf_.size(), len, 0) != fsw::SbStatus::kOk) break;
    ++pipe_packets_;
    if (len < fsw::kPrimaryHeaderSize || !router_.admit(fsw::get_msg_id(buf_.data()), now_us)) continue;
    if (link_ == nullptr || !link_->is_open()) continue;
    if (link_->send(ground_, buf_.data(), len) == fsw::dev::DevStatus::kOk) {
      ++forwarded_;
    } else {
      ++send_errors_;
    }
  }
}

void ToApp::publish_hk(std::uint64_t now_us) {
  fsw::init_tlm(hk_, kToHkMid);
  fsw::set_timestamp_us(&hk_, now_us);
  fill_hk_common(hk_.common, table().crc());
  hk_.packets_forwarded = forwarded_;
  std::uint32_t rate_dropped = 0;
  for (std::size_t i = 0; i < router_.route_count(); ++i) rate_dropped += router_.stats(i).rate_dropped;
  hk_.rate_dropped = rate_dropped;
  hk_.unrouted = router_.unrouted();
  hk_.send_errors = send_errors_;
  hk_.pipe_packets = pipe_packets_;
  hk_.route_count = static_cast<std::uint16_t>(router_.route_count());
  hk_.ground_port = ground_.port;
  hk_.ground_address = ground_.ipv4;
  hk_.socket_open = (link_ != nullptr && link_->is_open()) ? 1 : 0;
  ctx_->sb->publish(&hk_, sizeof hk_);
}

void ToApp::step(std::uint64_t now_us) {
  if (ctx_->dict != nullptr && ctx_->dict->size() != dict_size_seen_ && params().downlink_all_hk) build_routes();
  forward_packets(now_us);
}

void ToApp::shutdown() {
  if (link_ != nullptr) link_->close();
}

}  // namespace to

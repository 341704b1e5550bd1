#include "to_app.hpp"

#include <cstring>

namespace to {

namespace {



bool ends_with_hk(const char* name) {
  const std::size_t n = std::strlen(name);
  return n > 3 && std::strcmp(name + n - 3, ".HK") == 0;
}

}  // namespace

ToApp::ToApp() : fsw::App("to"), table_(kToTableSchema) {}

std::unique_ptr<fsw::App> make_to_app() { return std::unique_ptr<fsw::App>(new ToApp()); }

void ToApp::register_messages(fsw::MessageDictionary& dict) const {
  // Refused descriptions are counted by the dictionary; the executive then does not start us.
  fsw::add_common_commands(dict, name(), kToCmdMid, "Reset the command counters and to's own counters");
  fsw::add_tlm<ToHkPkt>(dict, "TO.HK", kToHkMid, "Telemetry output housekeeping");
  fsw::add_tlm<ImageSegmentPkt>(dict, "TO.IMAGE_SEGMENT", kToImageSegmentMid, "One segment of a downlinked diagnostic JPEG (gnd images reassembles)");
}

void ToApp::register_tables(fsw::TableCatalog& cat) const { cat.add(&kToTableSchema); }

std::size_t ToApp::command_length(std::uint8_t fc) const {
  return (fc == kFcNoop || fc == kFcResetCounters) ? sizeof(ToNoArgCmd) : 0;
}

void ToApp::on_reset_counters() {
  router_.reset_counters();
  forwarded_ = 0;
  send_errors_ = 0;
  pipe_packets_ = 0;
}

bool ToApp::load_table() {
  fsw::TableStatus st;
  if (table_text_ != nullptr) {
    st = table_.load_string(table_text_, "to.toml(test)", ctx_->events, name());
  } else {
    char path[256];
    if (!table_path(kToTableSchema.file, path, sizeof path)) return false;
    st = table_.load(path, ctx_->events, name());
  }
  if (st != fsw::TableStatus::kOk || !table_.activate()) return false;
  params_ = read_params(table_.active());
  return fsw::dev::parse_ipv4(params_.ground_address, params_.ground_port, ground_);
}

fsw::Status ToApp::init(fsw::AppContext& ctx) {
  ctx_ = &ctx;
  set_command_mid(kToCmdMid);
  if (!load_table()) return fsw::Status::kError;
  if (ctx.sb->create_pipe("TO_CMD", 8, cmd_pipe_) != fsw::SbStatus::kOk ||
      ctx.sb->subscribe(cmd_pipe_, kToCmdMid, 8) != fsw::SbStatus::kOk ||
      ctx.sb->create_pipe("TO_TLM", params_.pipe_depth, tlm_pipe_) != fsw::SbStatus::kOk) {
    return fsw::Status::kError;
  }
  // Source port: any free one; the ground listens on ground_port.
  link_ = ctx.devices.telemetry_downlink;
  const fsw::dev::DevStatus st =
      link_ != nullptr ? link_->open(fsw::dev::DatagramAddress{0, 0}, false) : fsw::dev::DevStatus::kNotOpen;
  if (st != fsw::dev::DevStatus::kOk) {
    event(kEvtSocketError, fsw::EventType::kError, "cannot open the telemetry downlink: %s (errno %d)",
          link_ != nullptr ? fsw::dev::to_string(st) : "no downlink device", link_ != nullptr ? link_->last_error() : 0);
  }
  build_routes();
  event(kEvtStarted, fsw::EventType::kInfo, "to sending to %s:%u, %zu routes",
        params_.ground_address, params_.ground_port, router_.route_count());
  return fsw::Status::kOk;
}

void ToApp::build_routes() {
  // Table routes first (they win), then every *.HK in the dictionary if asked. Called again
  // when the dictionary grows, so apps started after to are covered too.
  std::size_t n = 0;
  for (std::size_t i = 0; i < params_.route_count && n < routes_.size(); ++i) routes_[n++] = params_.routes[i];
  if (params_.downlink_all_hk && ctx_->dict != nullptr) {
    const std::uint32_t hk_interval = interval_from_rate(params_.hk_max_rate_hz);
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
    const fsw::SbStatus s = ctx_->sb->subscribe(tlm_pipe_, routes_[i].mid, params_.pipe_depth);
    if (s != fsw::SbStatus::kOk && s != fsw::SbStatus::kDuplicate) {
      event(kEvtRouteError, fsw::EventType::kError, "cannot subscribe 0x%04X: %s", routes_[i].mid,
            fsw::to_string(s));
    }
  }
}

void ToApp::forward_packets(std::uint64_t now_us) {
  for (std::uint32_t i = 0; i < params_.max_packets_per_cycle; ++i) {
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
  fill_hk_common(hk_.common, table_.crc());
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

void ToApp::take_ground_table() {
  // The safe point: the start of a cycle, so no packet is routed under half a table. A table
  // the running app cannot apply is refused whole and the active one stays.
  if (!table_.pending()) return;
  const ToParams next = read_params(table_.pending_image());
  fsw::dev::DatagramAddress ep;
  const char* why = nullptr;
  if (!fsw::dev::parse_ipv4(next.ground_address, next.ground_port, ep)) {
    why = "ground_address does not parse";
  } else if (next.pipe_depth != params_.pipe_depth) {
    why = "pipe_depth is fixed at start-up (restart to change it)";
  }
  if (why != nullptr) {
    table_.discard_pending();
    event(kEvtTableRefused, fsw::EventType::kError, "ground table refused: %s; keeping crc 0x%08X", why, table_.crc());
    return;
  }
  if (!table_.activate()) return;
  // Routes the new table no longer has stop reaching the pipe at all.
  for (std::size_t i = 0; i < router_.route_count(); ++i) {
    const fsw::MsgId mid = router_.stats(i).mid;
    bool kept = false;
    for (std::size_t j = 0; j < next.route_count && !kept; ++j) kept = next.routes[j].mid == mid;
    if (!kept) (void)ctx_->sb->unsubscribe(tlm_pipe_, mid);
  }
  params_ = next;
  ground_ = ep;
  build_routes();
  event(kEvtTableActivated, fsw::EventType::kInfo, "table activated, crc 0x%08X: %s:%u, %zu routes", table_.crc(),
        params_.ground_address, params_.ground_port, router_.route_count());
}

void ToApp::cycle(std::uint64_t now_us) {
  take_ground_table();
  process_commands(cmd_pipe_);
  if (ctx_->dict != nullptr && ctx_->dict->size() != dict_size_seen_ && params_.downlink_all_hk) build_routes();
  if (now_us >= next_hk_us_) {
    next_hk_us_ = now_us + params_.hk_period_us;
    publish_hk(now_us);
  }
  forward_packets(now_us);
}

void ToApp::shutdown() {
  if (link_ != nullptr) link_->close();
}

}  // namespace to

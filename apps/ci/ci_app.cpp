#include "ci_app.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace ci {

namespace {


std::uint32_t* reason_slot(CiHkPkt& hk, Reject r) {
  switch (r) {
    case Reject::kTooShort: return &hk.rej_too_short;
    case Reject::kTooLong: return &hk.rej_too_long;
    case Reject::kBadHeader: return &hk.rej_bad_header;
    case Reject::kLengthMismatch: return &hk.rej_length_mismatch;
    case Reject::kUnknownMsgId: return &hk.rej_unknown_msg_id;
    case Reject::kBadChecksum: return &hk.rej_bad_checksum;
    case Reject::kNotAuthenticated: return &hk.rej_not_authenticated;
    case Reject::kUnknownKey: return &hk.rej_unknown_key;
    case Reject::kBadMac: return &hk.rej_bad_mac;
    case Reject::kReplay: return &hk.rej_replay;
    case Reject::kBadFunctionCode: return &hk.rej_bad_function_code;
    case Reject::kBadArgLength: return &hk.rej_bad_arg_length;
    default: return nullptr;
  }
}

}  // namespace

CiApp::CiApp()
    : ParamApp("ci", {kCiTableSchema, kCiCmdMid, "CI_CMD"}), validator_(catalog_, keys_, nullptr) {}

std::unique_ptr<fsw::App> make_ci_app() { return std::unique_ptr<fsw::App>(new CiApp()); }

void CiApp::register_app_messages(fsw::MessageDictionary& dict) const {
  fsw::add_tlm<CiHkPkt>(dict, "CI.HK", kCiHkMid, "Command ingest housekeeping: rejection counters by reason");
}

void CiApp::register_tables(fsw::TableCatalog& cat) const { cat.add(&kCiTableSchema); }

void CiApp::on_reset_counters() {
  validator_.reset_counters();
  packets_received_ = 0;
  publish_errors_ = 0;
  socket_errors_ = 0;
  budget_hits_ = 0;
  kernel_drops_base_ = kernel_drops_total_;
  kernel_drops_reported_ = 0;
}

bool CiApp::params_valid(const CiParams& p, char* why, std::size_t cap) const {
#ifdef FSW_FLIGHT_BUILD
  if (std::strcmp(p.mode, "flight") != 0) {
    std::snprintf(why, cap, "flight build refuses ci mode '%s'", p.mode);
    return false;
  }
#else
  (void)p;
  (void)why;
  (void)cap;
#endif
  return true;
}

// At init the socket, keys and validator are set up by start() from params(). A ground table
// reaches here only with tunable changes (the base refused any start-up-only one): the new
// receive queue size is applied to the open socket; the packet bound and the housekeeping
// period are read from params() every cycle.
void CiApp::apply_params(const CiParams& p, const CiParams* previous) {
  if (previous == nullptr) return;
  if (p.socket_rcvbuf_bytes != previous->socket_rcvbuf_bytes && link_ != nullptr && link_->is_open() &&
      link_->set_receive_queue(p.socket_rcvbuf_bytes) != fsw::dev::DevStatus::kOk) {
    event(kEvtSocketError, fsw::EventType::kInfo, "receive queue of %u bytes refused; keeping the old size",
          p.socket_rcvbuf_bytes);
  }
  event(kEvtTableActivated, fsw::EventType::kInfo, "ground table applied: %u datagrams per cycle",
        p.max_packets_per_cycle);
}

void CiApp::load_keys() {
  std::string err;
  const std::string path = params().key_file[0] == '\0' ? default_key_path() : expand_home(params().key_file);
  const KeyFileStatus st = params().create_dev_key ? load_or_create_dev_key(path, keys_, &err)
                                                  : load_key_file(path, keys_, &err);
  if (st != KeyFileStatus::kOk) {
    keys_.clear();
    event(kEvtKeyError, params().allow_unauthenticated ? fsw::EventType::kInfo : fsw::EventType::kError,
          "no command key: %s", err.c_str());
  }
}

void CiApp::open_socket() {
  if (link_ == nullptr) return;
  fsw::dev::DatagramAddress addr;
  if (!fsw::dev::parse_ipv4(params().bind_address, params().port, addr)) return;
  // Exclusive: a second process must not be able to share (and steal from) the command
  // port; a busy port is reported and retried once a second instead.
  const fsw::dev::DevStatus st = link_->open(addr, false);
  if (st != fsw::dev::DevStatus::kOk) {
    ++socket_errors_;
    event(kEvtSocketError, fsw::EventType::kError, "cannot bind command port %s:%u: %s (errno %d)",
          params().bind_address, params().port, fsw::dev::to_string(st), link_->last_error());
    return;
  }
  kernel_drops_total_ = 0;
  kernel_drops_base_ = 0;
  kernel_drops_reported_ = 0;
  // A bigger receive queue rides out floods and bursts between 50 Hz cycles; failure is
  // harmless (the default queue still works), so it is only reported.
  if (link_->set_receive_queue(params().socket_rcvbuf_bytes) != fsw::dev::DevStatus::kOk) {
    event(kEvtSocketError, fsw::EventType::kInfo, "receive queue of %u bytes refused; using the default",
          params().socket_rcvbuf_bytes);
  }
}

fsw::Status CiApp::start(fsw::AppContext& ctx) {
  if (!crypto_init()) return fsw::Status::kError;
  load_keys();
  ValidatorConfig vc;
  vc.max_packet_bytes = params().max_packet_bytes;
  vc.allow_unauthenticated = params().allow_unauthenticated;
  vc.counter_fsync = params().counter_fsync;
  const std::string counter_path =
      params().counter_file[0] == '\0' ? default_flight_counter_path() : expand_home(params().counter_file);
  counter_file_.reset(new CounterFile(counter_path));
  validator_.set_counter_file(counter_file_.get());
  std::string err;
  if (!validator_.init(vc, &err)) {
    event(kEvtCounterError, fsw::EventType::kCritical, "%s: signed commands refused", err.c_str());
  }
  if (persister_.start(counter_file_.get(), params().counter_fsync)) {
    validator_.set_persister(&persister_);
  } else {
    event(kEvtCounterError, fsw::EventType::kError, "counter writer thread not started: writing inline");
  }
  link_ = ctx.devices.command_uplink;
  if (link_ == nullptr) {
    event(kEvtSocketError, fsw::EventType::kError, "no command uplink device: ground commands cannot arrive");
  }
  for (std::size_t i = 0; i < kRxBatch; ++i) {
    slots_[i].data = rx_[i].data();
  }
  open_socket();
  if (params().allow_unauthenticated) {
    event(kEvtBenchUnauthenticated, fsw::EventType::kInfo,
          "BENCH: unauthenticated commands accepted (mode %s)", params().mode);
  }
  event(kEvtStarted, fsw::EventType::kInfo, "ci listening on %s:%u, %zu key(s), auth %s",
        params().bind_address, bound_port(), keys_.size(),
        params().allow_unauthenticated ? "optional (bench)" : "required");
  return fsw::Status::kOk;
}

void CiApp::refresh_catalog() {
  // Apps register their messages before the first cycle; rebuilding when the dictionary
  // grew keeps ci independent of start-up order. Bounded by the dictionary's capacity.
  if (ctx_->dict == nullptr || ctx_->dict->size() == catalog_dict_size_) return;
  catalog_ = CommandCatalog{};
  const std::size_t failed = catalog_.add_all(*ctx_->dict);
  catalog_dict_size_ = ctx_->dict->size();
  if (failed > 0) {
    event(kEvtCatalogOverflow, fsw::EventType::kError, "%zu commands not in the ingest catalog", failed);
  }
}

void CiApp::handle_verdict(const Verdict& v, const std::uint8_t* datagram, std::size_t len) {
  // The tag names the command as the ground sent it (id, function code, sequence count), so
  // gnd matches this verdict to its own command; a datagram too short for a header has none.
  char tag[fsw::kCommandRefTextMax + 1] = {0};
  fsw::CommandRef ref;
  if (fsw::command_ref_of(datagram, len, ref)) (void)fsw::format_command_ref(ref, tag, sizeof tag);
  if (v.ok()) {
    if (ctx_->sb->publish(cmd_.data(), v.command_bytes) != fsw::SbStatus::kOk) {
      // kNoRoute (nobody subscribed) lands here too: the command did not reach an app.
      ++publish_errors_;
      event(kEvtPublishError, fsw::EventType::kError, "%scommand 0x%04X fc %u not delivered by the bus", tag,
            v.mid, v.function_code);
    }
    return;
  }
  event(static_cast<std::uint16_t>(kEvtRejectBase + static_cast<std::uint16_t>(v.reason)),
        fsw::EventType::kError, "%suplink rejected: %s (mid 0x%04X fc %u, %zu bytes)", tag, describe(v.reason),
        v.mid, v.function_code, len);
}

void CiApp::prepare_batch(std::size_t count) {
  // One spare byte per slot exposes a datagram longer than max_packet_bytes.
  for (std::size_t i = 0; i < count; ++i) {
    slots_[i].capacity = params().max_packet_bytes + 1;
    slots_[i].length = 0;
    slots_[i].truncated = false;
  }
}

void CiApp::read_queue_drops() {
  if (link_ == nullptr || !link_->is_open()) return;
  std::uint32_t total = 0;
  if (link_->queue_drops(total) == fsw::dev::DevStatus::kOk) kernel_drops_total_ = total;
}

void CiApp::ingest_datagrams() {
  if (link_ == nullptr || !link_->is_open()) return;
  std::uint32_t n = 0;
  while (n < params().max_packets_per_cycle) {
    const std::size_t want = std::min<std::size_t>(kRxBatch, params().max_packets_per_cycle - n);
    prepare_batch(want);
    std::size_t got = 0;
    const fsw::dev::DevStatus st = link_->receive(slots_.data(), want, got);
    if (st != fsw::dev::DevStatus::kOk) {
      if (st != fsw::dev::DevStatus::kNoData) ++socket_errors_;
      break;
    }
    for (std::size_t i = 0; i < got; ++i) {
      ++packets_received_;
      // A truncated datagram holds max_packet_bytes + 1 bytes: the validator calls it too long.
      const std::size_t len = slots_[i].truncated ? params().max_packet_bytes + 1 : slots_[i].length;
      const Verdict v = validator_.validate(rx_[i].data(), len, cmd_.data(), cmd_.size());
      handle_verdict(v, rx_[i].data(), len);
    }
    n += static_cast<std::uint32_t>(got);
    if (got < want) break;  // queue empty
  }
  if (n >= params().max_packets_per_cycle) ++budget_hits_;
}

void CiApp::publish_hk(std::uint64_t now_us) {
  fsw::init_tlm(hk_, kCiHkMid);
  fsw::set_timestamp_us(&hk_, now_us);
  fill_hk_common(hk_.common, table().crc());
  const IngestCounters& c = validator_.counters();
  hk_.packets_received = packets_received_;
  hk_.commands_accepted = c.accepted;
  hk_.commands_rejected = c.rejected;
  for (std::size_t r = 1; r < kRejectReasons; ++r) {
    std::uint32_t* slot = reason_slot(hk_, static_cast<Reject>(r));
    if (slot != nullptr) *slot = c.by_reason[r];
  }
  hk_.publish_errors = publish_errors_;
  hk_.socket_errors = socket_errors_;
  hk_.counter_persist_errors = c.counter_persist_errors + persister_.failures();
  hk_.cycle_budget_hits = budget_hits_;
  hk_.last_auth_counter = validator_.last_counter();
  hk_.port = bound_port();
  hk_.auth_required = params().allow_unauthenticated ? 0 : 1;
  hk_.socket_open = (link_ != nullptr && link_->is_open()) ? 1 : 0;
  hk_.keys_loaded = static_cast<std::uint8_t>(keys_.size());
  // Read now, not from the next datagram: a burst is reported in the period it happened.
  read_queue_drops();
  hk_.kernel_drops = kernel_drops_total_ - kernel_drops_base_;
  if (hk_.kernel_drops != kernel_drops_reported_) {
    // At most once per housekeeping period: a flood must not also flood the event log.
    event(kEvtKernelDrops, fsw::EventType::kError,
          "uplink queue overflowed: kernel dropped %u datagram(s) since the last report (%u in all)",
          hk_.kernel_drops - kernel_drops_reported_, hk_.kernel_drops);
    kernel_drops_reported_ = hk_.kernel_drops;
  }
  ctx_->sb->publish(&hk_, sizeof hk_);
}

void CiApp::step(std::uint64_t now_us) {
  refresh_catalog();
  if (link_ != nullptr && !link_->is_open() && now_us >= next_socket_retry_us_) {
    next_socket_retry_us_ = now_us + 1000000;  // retry once a second, not every cycle
    open_socket();
  }
  ingest_datagrams();
}

void CiApp::shutdown() {
  if (link_ != nullptr) link_->close();
  persister_.stop();  // flushes the last accepted counter
}

}  // namespace ci

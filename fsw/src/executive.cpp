#include "fsw/executive.hpp"

#include <cerrno>
#include <csignal>
#include <sys/stat.h>
#include <initializer_list>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <toml++/toml.h>

namespace fsw {

// ---------------- AppRegistry ----------------
bool AppRegistry::add(const char* name, AppFactory f) {
  if (name == nullptr || f == nullptr || count_ >= kCapacity) return false;
  if (find(name) != nullptr) return false;
  names_[count_] = name;
  factories_[count_] = f;
  ++count_;
  return true;
}

AppFactory AppRegistry::find(const char* name) const {
  if (name == nullptr) return nullptr;
  for (std::size_t i = 0; i < count_; ++i) {
    if (std::strcmp(names_[i], name) == 0) return factories_[i];
  }
  return nullptr;
}

// ---------------- the executive's own app ----------------
namespace {

void describe_table_service(MessageDictionary& dict) {
  (void)add_tlm<TablesHkPacket>(dict, "TABLES.HK", kTablesHkMid, "Status of every registered table (executive table service), each exec cycle");
  (void)add_cmd<ExecTableFileCmd>(dict, "EXEC.TABLE_LOAD", kExecCmdMid, kExecFcTableLoad, "Parse + validate a table file into the table's inactive buffer and hold it for TABLE_ACTIVATE");
  (void)add_cmd<ExecTableCmd>(dict, "EXEC.TABLE_ACTIVATE", kExecCmdMid, kExecFcTableActivate, "Release the loaded table: the owning app swaps it in at its next cycle");
  (void)add_cmd<ExecTableFileCmd>(dict, "EXEC.TABLE_DUMP", kExecCmdMid, kExecFcTableDump, "Write the active table as TOML into the dump directory; the event reports its CRC");
}

// String arguments must be NUL-terminated inside their field.
bool terminated(const char* field, std::size_t cap) { return std::memchr(field, '\0', cap) != nullptr; }

void describe_exec(MessageDictionary& dict) {
  (void)add_tlm<ExecHkPacket>(dict, "EXEC.HK", kExecHkMid, "Executive housekeeping");
  (void)add_tlm<SbStatsPacket>(dict, "SB.STATS", kSbStatsMid, "Software bus statistics: per pipe depth, high-water mark, drops; per msg id counts");
  static const char* const kNames[] = {"EXEC.NOOP", "EXEC.RESET_COUNTERS", "EXEC.RESET_SCHED_STATS",
                                       "EXEC.RESET_EVENT_FILTERS"};
  static const char* const kDesc[] = {"No-op: increments the command counter, raises an INFO event",
                                      "Reset exec command counters, event counters and bus statistics",
                                      "Reset scheduler statistics (lateness, slips, max times)",
                                      "Clear event rate-limit filters"};
  for (std::uint8_t fc = 0; fc < 4; ++fc) {
    (void)add_cmd<CommonCmd>(dict, kNames[fc], kExecCmdMid, fc, kDesc[fc]);
  }
  describe_table_service(dict);
}

class ExecApp final : public App {
 public:
  explicit ExecApp(Executive& exec) : App("exec"), exec_(exec) {}
  void register_messages(MessageDictionary& dict) const override { describe_exec(dict); }
  Status init(AppContext& ctx) override {
    set_command_mid(kExecCmdMid);
    if (ctx.sb->create_pipe("EXEC_CMD", 8, pipe_) != SbStatus::kOk) return Status::kError;
    if (ctx.sb->subscribe(pipe_, kExecCmdMid, 8) != SbStatus::kOk) return Status::kError;
    return Status::kOk;
  }
  void cycle(std::uint64_t now_us) override {
    process_commands(pipe_);
    report_activations();
    send_hk(now_us);
    send_table_hk(now_us);
    send_sb_stats(now_us);
    Scheduler* s = exec_.scheduler();
    if (s != nullptr) {
      init_tlm(sched_, kSchedHkMid);
      set_timestamp_us(&sched_, now_us);
      s->fill_hk(sched_);
      (void)ctx_->sb->publish(&sched_, sizeof sched_);
    }
  }

 protected:
  std::size_t command_length(std::uint8_t fc) const override {
    switch (fc) {
      case kExecFcResetSchedStats:
      case kExecFcResetEventFilters: return kCmdHeaderSize;
      case kExecFcTableLoad:
      case kExecFcTableDump: return sizeof(ExecTableFileCmd);
      case kExecFcTableActivate: return sizeof(ExecTableCmd);
      default: return 0;
    }
  }
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override {
    if (fc == kExecFcTableLoad) return table_load(packet);
    if (fc == kExecFcTableActivate) return table_activate(packet);
    if (fc == kExecFcTableDump) return table_dump(packet);
    (void)len;
    if (fc == kExecFcResetSchedStats && exec_.scheduler()) {
      exec_.scheduler()->reset_stats();
      event(46, EventType::kInfo, "scheduler statistics reset");
      return true;
    }
    if (fc == kExecFcResetEventFilters) {
      ctx_->events->reset_filters();
      event(47, EventType::kInfo, "event filters reset");
      return true;
    }
    return false;
  }
  void on_reset_counters() override {
    ctx_->events->reset_counters();
    ctx_->sb->reset_stats();
  }

 private:
  // Resolve the table argument; raises the event and returns -1 if unknown.
  int find_table(const char* arg, std::size_t cap) {
    const int idx = terminated(arg, cap) ? exec_.table_registry().find(arg) : -1;
    if (idx < 0) {
      event(kEvtExecTableUnknown, EventType::kError, "table command: no table or app named '%.*s'",
            static_cast<int>(kTableNameMax - 1), arg);
    }
    return idx;
  }

  bool table_load(const void* packet) {
    ExecTableFileCmd c;
    std::memcpy(&c, packet, sizeof c);
    const int idx = find_table(c.table, sizeof c.table);
    if (idx < 0) return false;
    char path[256];
    const ExecOptions& o = exec_.options();
    if (!terminated(c.file, sizeof c.file) ||
        !resolve_table_load_path(c.file, o.tables_dir, o.staging_dir, path, sizeof path)) {
      event(kEvtExecTableBadPath, EventType::kError,
            "table load: file '%.48s' refused (NAME.toml or staging/NAME.toml only)", c.file);
      return false;
    }
    TableRegistry& reg = exec_.table_registry();
    Table& t = *reg.table_at(static_cast<std::size_t>(idx));
    // Parsing allocates (toml++): a ground-commanded maintenance action, not the fixed-rate
    // path. It fills only the inactive buffer; the owning app's live parameters are untouched.
    const TableStatus st = t.stage(path, ctx_->events, reg.app_at(static_cast<std::size_t>(idx)));
    awaiting_[idx] = false;
    if (st != TableStatus::kOk) {
      event(kEvtExecTableLoadFailed, EventType::kError, "table %s: load of %.48s failed: %s; active unchanged",
            t.schema().name, c.file, to_string(st));
      return false;
    }
    event(kEvtExecTableLoaded, EventType::kInfo, "table %s: %.48s validated and staged; send TABLE_ACTIVATE",
          t.schema().name, c.file);
    return true;
  }

  bool table_activate(const void* packet) {
    ExecTableCmd c;
    std::memcpy(&c, packet, sizeof c);
    const int idx = find_table(c.table, sizeof c.table);
    if (idx < 0) return false;
    TableRegistry& reg = exec_.table_registry();
    Table& t = *reg.table_at(static_cast<std::size_t>(idx));
    if (!t.request_activate()) {
      event(kEvtExecTableActivateFailed, EventType::kError, "table %s: activate refused, no validated load pending",
            t.schema().name);
      return false;
    }
    awaiting_[idx] = true;
    waited_[idx] = 0;
    activations_before_[idx] = t.activation_count();
    crc_before_[idx] = t.crc();
    // The verdict event comes cycles later, outside dispatch: it carries this command's tag
    // itself so the ground can match it to the TABLE_ACTIVATE it sent.
    if (!command_ref_of(packet, sizeof c, request_ref_[idx])) request_ref_[idx] = CommandRef{};
    event(kEvtExecTableActivateRequested, EventType::kInfo, "table %s: activation requested, %s swaps at its next cycle",
          t.schema().name, reg.app_at(static_cast<std::size_t>(idx)));
    return true;
  }

  bool table_dump(const void* packet) {
    ExecTableFileCmd c;
    std::memcpy(&c, packet, sizeof c);
    const int idx = find_table(c.table, sizeof c.table);
    if (idx < 0) return false;
    Table& t = *exec_.table_registry().table_at(static_cast<std::size_t>(idx));
    char name[kExecFileArgMax + 8];
    if (!terminated(c.file, sizeof c.file)) c.file[0] = '\0';
    if (c.file[0] == '\0') {
      std::snprintf(name, sizeof name, "%s.toml", t.schema().name);
    } else {
      std::snprintf(name, sizeof name, "%s", c.file);
    }
    char path[256];
    const char* dir = exec_.options().dump_dir;
    if (!resolve_table_dump_path(name, dir, path, sizeof path)) {
      event(kEvtExecTableBadPath, EventType::kError, "table dump: file '%.48s' refused (NAME.toml only)", name);
      return false;
    }
    if (::mkdir(dir, 0755) != 0 && errno != EEXIST) {
      event(kEvtExecTableDumpFailed, EventType::kError, "table %s: cannot create dump dir %.60s", t.schema().name, dir);
      return false;
    }
    if (!t.dump(path)) {
      event(kEvtExecTableDumpFailed, EventType::kError, "table %s: dump to %.60s failed", t.schema().name, path);
      return false;
    }
    event(kEvtExecTableDumped, EventType::kInfo, "table %s dumped to %.60s, crc 0x%08X", t.schema().name, path,
          t.crc());
    return true;
  }

  // Confirms on the ground link that the owning app really swapped the table in.
  void report_activations() {
    const TableRegistry& reg = exec_.table_registry();
    for (std::size_t i = 0; i < reg.size() && i < TableRegistry::kCapacity; ++i) {
      const Table& t = *reg.table_at(i);
      if (!awaiting_[i]) continue;
      if (t.pending()) {
        if (++waited_[i] == kExecActivateWaitCycles) {
          char tag[kCommandRefTextMax + 1];
          (void)format_command_ref(request_ref_[i], tag, sizeof tag);
          event(kEvtExecTableActivateStuck, EventType::kError,
                "%stable %s: activation still pending after %u exec cycles; %s does not activate at its cycle", tag,
                t.schema().name, static_cast<unsigned>(kExecActivateWaitCycles), reg.app_at(i));
        }
        continue;
      }
      awaiting_[i] = false;
      char tag[kCommandRefTextMax + 1];
      (void)format_command_ref(request_ref_[i], tag, sizeof tag);
      // The pending image is gone: either the app swapped it in (its activation count rose)
      // or it refused it (discard_pending) and the old image is still the active one.
      if (t.activation_count() == activations_before_[i]) {
        event(kEvtExecTableRefused, EventType::kError, "%stable %s refused by %s; active crc 0x%08X unchanged", tag,
              t.schema().name, reg.app_at(i), t.crc());
        continue;
      }
      event(kEvtExecTableActivated, EventType::kInfo, "%stable %s activated by %s, crc 0x%08X (was 0x%08X)", tag,
            t.schema().name, reg.app_at(i), t.crc(), crc_before_[i]);
    }
  }

  void send_table_hk(std::uint64_t now_us) {
    const TableRegistry& reg = exec_.table_registry();
    std::memset(&tbl_, 0, sizeof tbl_);
    init_tlm(tbl_, kTablesHkMid);
    set_timestamp_us(&tbl_, now_us);
    const std::size_t n = reg.size() < kTablesHkMax ? reg.size() : kTablesHkMax;
    tbl_.count = static_cast<std::uint16_t>(reg.size());
    tbl_.shown = static_cast<std::uint16_t>(n);
    std::size_t at = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Table& t = *reg.table_at(i);
      if (at < sizeof tbl_.names) {
        const int w = std::snprintf(tbl_.names + at, sizeof tbl_.names - at, "%s%s", i ? "," : "", t.schema().name);
        at += w > 0 ? static_cast<std::size_t>(w) : 0;
      }
      tbl_.active_crc[i] = t.crc();
      tbl_.loads[i] = t.load_count();
      tbl_.rejects[i] = t.reject_count();
      tbl_.activations[i] = t.activation_count();
      tbl_.last_result[i] = static_cast<std::uint8_t>(t.last_result());
      tbl_.staged[i] = t.staged() ? 1 : 0;
      tbl_.pending[i] = t.pending() ? 1 : 0;
      tbl_.has_active[i] = t.has_active() ? 1 : 0;
    }
    (void)ctx_->sb->publish(&tbl_, sizeof tbl_);
  }

  void send_hk(std::uint64_t now_us) {
    init_tlm(hk_, kExecHkMid);
    set_timestamp_us(&hk_, now_us);
    fill_hk_common(hk_.common);
    hk_.uptime_us = now_us;
    hk_.apps_started = static_cast<std::uint16_t>(exec_.apps_started());
    hk_.apps_failed = static_cast<std::uint16_t>(exec_.apps_failed());
    hk_.events_sent = ctx_->events->sent_count();
    hk_.events_suppressed = ctx_->events->suppressed_count();
    (void)ctx_->sb->publish(&hk_, sizeof hk_);
  }
  void send_sb_stats(std::uint64_t now_us) {
    SoftwareBus& sb = *ctx_->sb;
    init_tlm(sbs_, kSbStatsMid);
    set_timestamp_us(&sbs_, now_us);
    const SbTotals t = sb.totals();
    sbs_.publish_count = t.publish_count;
    sbs_.no_route_count = t.no_route_count;
    sbs_.drop_count = t.drop_count;
    sbs_.bad_packet_count = t.bad_packet_count;
    sbs_.buffers_in_use = t.buffers_in_use;
    sbs_.buffers_high_water = t.buffers_high_water;
    const std::uint16_t np = sb.pipe_count();
    sbs_.pipe_count = np;
    for (std::uint16_t p = 0; p < np && p < kSbStatsPipes; ++p) {
      PipeStats ps;
      if (!sb.pipe_stats(p, ps)) continue;
      sbs_.pipe_depth[p] = ps.depth;
      sbs_.pipe_in_use[p] = ps.in_use;
      sbs_.pipe_high_water[p] = ps.high_water;
      sbs_.pipe_drops[p] = ps.drops;
    }
    // Scan the dictionary's ids (bounded by its capacity) rather than all 8192 ids.
    std::uint16_t n = 0;
    const MessageDictionary& d = exec_.dict();
    for (std::size_t i = 0; i < d.size() && n < kSbStatsMids; ++i) {
      const MsgId mid = d.at(i).mid;
      bool dup = false;
      for (std::uint16_t j = 0; j < n && !dup; ++j) dup = sbs_.mid[j] == mid;
      if (dup) continue;
      const std::uint32_t c = sb.publish_count(mid);
      if (c == 0) continue;
      // Insertion keeps mid[] ascending.
      std::uint16_t at = n;
      while (at > 0 && sbs_.mid[at - 1] > mid) {
        sbs_.mid[at] = sbs_.mid[at - 1];
        sbs_.mid_publish_count[at] = sbs_.mid_publish_count[at - 1];
        sbs_.mid_drop_count[at] = sbs_.mid_drop_count[at - 1];
        --at;
      }
      sbs_.mid[at] = mid;
      sbs_.mid_publish_count[at] = c;
      sbs_.mid_drop_count[at] = sb.drop_count(mid);
      ++n;
    }
    sbs_.mid_count = n;
    (void)sb.publish(&sbs_, sizeof sbs_);
  }

  Executive& exec_;
  PipeId pipe_ = kInvalidPipe;
  ExecHkPacket hk_{};
  SbStatsPacket sbs_{};
  SchedHkPacket sched_{};
  TablesHkPacket tbl_{};
  bool awaiting_[TableRegistry::kCapacity] = {false};  // activation requested, not yet confirmed
  std::uint16_t waited_[TableRegistry::kCapacity] = {0};  // exec cycles spent awaiting
  std::uint32_t activations_before_[TableRegistry::kCapacity] = {0};  // activation_count() at the request
  std::uint32_t crc_before_[TableRegistry::kCapacity] = {0};          // active crc at the request
  CommandRef request_ref_[TableRegistry::kCapacity];                  // the TABLE_ACTIVATE command
};

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

}  // namespace

// ---------------- Executive ----------------
Executive::Executive(const AppRegistry& registry, const ExecOptions& opt) : registry_(registry), opt_(opt) {
  if (opt_.lockstep) {
    auto* lc = new LockstepClock(0);
    lockstep_clock_ = lc;
    clock_owner_.reset(lc);
  } else {
    clock_owner_.reset(new RealClock());
  }
  clock_ = clock_owner_.get();
  sb_.reset(new SoftwareBus(opt_.sb));
  events_.reset(new EventService(sb_.get(), clock_, opt_.events));
  dict_.reset(new MessageDictionary());
  sched_table_.reset(new ScheduleTable());
  ctx_.sb = sb_.get();
  ctx_.events = events_.get();
  ctx_.clock = clock_;
  ctx_.tables_dir = opt_.tables_dir;
  ctx_.workers = this;
  ctx_.dict = dict_.get();
}

Executive::~Executive() { shutdown(); }

void Executive::set_world(LockstepWorld* w) {
  world_ = w;
  if (sched_) sched_->set_world(w);
}

Status Executive::read_startup(char names[][kAppNameMax], std::size_t& n) {
  n = 0;
  char path[256];
  std::snprintf(path, sizeof path, "%s/%s", opt_.tables_dir, opt_.startup_file);
  toml::table doc;
  try {
    doc = toml::parse_file(std::string_view(path));
  } catch (const toml::parse_error& e) {
    events_->send("EXEC", kEvtExecStartupTable, EventType::kCritical, "start-up table %s: %.80s", path,
                  std::string(e.description()).c_str());
    return Status::kError;
  } catch (...) {
    events_->send("EXEC", kEvtExecStartupTable, EventType::kCritical, "start-up table %s unreadable", path);
    return Status::kError;
  }
  for (const auto& kv : doc) {
    const std::string_view k = kv.first.str();
    if (k != "app" && k != "frame_pool") {
      events_->send("EXEC", kEvtExecStartupTable, EventType::kCritical, "start-up table %s: unknown key '%.40s'", path,
                    std::string(k).c_str());
      return Status::kError;
    }
  }
  // Unknown keys inside the sub-tables are typos (e.g. "enabeld"): refuse to guess.
  const auto only_keys = [&](const toml::table& t, std::initializer_list<std::string_view> allowed, const char* where) {
    for (const auto& kv : t) {
      bool ok = false;
      for (std::string_view a : allowed) ok = ok || kv.first.str() == a;
      if (!ok) {
        events_->send("EXEC", kEvtExecStartupTable, EventType::kCritical, "start-up table %s: unknown key '%s.%.40s'",
                      path, where, std::string(kv.first.str()).c_str());
        return false;
      }
    }
    return true;
  };
  if (doc.contains("frame_pool") && !doc["frame_pool"].is_table()) {
    events_->send("EXEC", kEvtExecStartupTable, EventType::kCritical, "start-up table %s: frame_pool must be a table", path);
    return Status::kError;
  }
  if (const toml::table* fp = doc["frame_pool"].as_table()) {
    if (!only_keys(*fp, {"slots", "width", "height"}, "frame_pool")) return Status::kError;
    const std::int64_t slots = fp->get("slots") ? (*fp)["slots"].value_or<std::int64_t>(-1) : opt_.frames.slots;
    const std::int64_t w = fp->get("width") ? (*fp)["width"].value_or<std::int64_t>(-1) : opt_.frames.width;
    const std::int64_t h = fp->get("height") ? (*fp)["height"].value_or<std::int64_t>(-1) : opt_.frames.height;
    // width/height are optional: left out, the camera app sizes the pool from its table.
    const bool size_ok = (w == 0 && h == 0) || (w >= 16 && w <= 4096 && h >= 16 && h <= 4096);
    if (slots < 1 || slots > 64 || !size_ok) {
      events_->send("EXEC", kEvtExecStartupTable, EventType::kCritical,
                    "start-up table %s: frame_pool needs slots 1..64 and width/height 16..4096 (or neither)", path);
      return Status::kError;
    }
    opt_.frames.slots = static_cast<std::uint16_t>(slots);
    opt_.frames.width = static_cast<std::uint16_t>(w);
    opt_.frames.height = static_cast<std::uint16_t>(h);
  }
  const toml::array* apps = doc["app"].as_array();
  if (apps == nullptr || !apps->is_array_of_tables()) {
    events_->send("EXEC", kEvtExecStartupTable, EventType::kCritical, "start-up table %s: needs [[app]] entries", path);
    return Status::kError;
  }
  for (std::size_t i = 0; i < apps->size() && n < kExecMaxApps; ++i) {
    const toml::table& t = *(*apps)[i].as_table();
    if (!only_keys(t, {"name", "enabled"}, "app")) return Status::kError;
    if (t.contains("enabled") && !t["enabled"].is_boolean()) {
      events_->send("EXEC", kEvtExecStartupTable, EventType::kCritical, "start-up table %s: app[%zu].enabled must be a bool",
                    path, i);
      return Status::kError;
    }
    const std::optional<std::string> name = t["name"].value<std::string>();
    if (!name || name->empty() || name->size() >= kAppNameMax) {
      events_->send("EXEC", kEvtExecStartupTable, EventType::kError, "start-up table: app[%zu] has no valid name", i);
      continue;
    }
    if (!t["enabled"].value_or(true)) continue;
    std::snprintf(names[n++], kAppNameMax, "%s", name->c_str());
  }
  if (apps->size() > kExecMaxApps) {
    events_->send("EXEC", kEvtExecStartupTable, EventType::kError, "start-up table: only the first %zu apps start",
                  kExecMaxApps);
  }
  return Status::kOk;
}

void Executive::note_failed(const char* name) {
  if (failed_count_ >= kExecMaxApps) return;  // start_app is called at most kExecMaxApps times
  std::snprintf(failed_names_[failed_count_], kAppNameMax, "%s", name);
  ++failed_count_;
}

void Executive::start_app(const char* name) {
  if (app_count_ >= kExecMaxApps) return;
  const AppFactory f = registry_.find(name);
  if (f == nullptr) {
    note_failed(name);
    events_->send("EXEC", kEvtExecAppUnknown, EventType::kError, "app '%s' is not in the registry; not started", name);
    return;
  }
  std::unique_ptr<App> app;
  // Tables the app constructs (or creates in init) register under its name for EXEC.TABLE_*.
  TableRegistrationScope table_scope(table_registry_, name);
  try {
    app = f();
  } catch (...) {
    app.reset();
  }
  if (!app) {
    note_failed(name);
    events_->send("EXEC", kEvtExecAppFailed, EventType::kError, "app '%s' could not be created; not started", name);
    return;
  }
  const std::size_t dict_rejects_before = dict_->rejected_count();
  app->register_messages(*dict_);
  app->register_tables(catalog_);
  app->attach(ctx_);
  Status st = Status::kError;
  if (dict_->rejected_count() != dict_rejects_before) {
    // A clashing message id would route one app's packets to another: never start it.
    events_->send("EXEC", kEvtExecAppFailed, EventType::kError, "app '%s': message %s refused (%s)", name,
                  dict_->last_rejected_name(), to_string(dict_->last_rejected_status()));
    // (not initialised, so not scheduled; the common failure path below cleans up)
  } else {
    try {
      st = app->init(ctx_);
    } catch (...) {
      st = Status::kError;
    }
  }
  if (st != Status::kOk) {
    note_failed(name);
    if (dict_->rejected_count() == dict_rejects_before) {
      events_->send("EXEC", kEvtExecAppFailed, EventType::kError, "app '%s' init failed; not scheduled", name);
    }
    app->shutdown();
    table_registry_.remove_app(name);  // never scheduled: nothing would ever activate them
    if (failed_app_count_ < kExecMaxApps) failed_apps_[failed_app_count_++] = std::move(app);
    return;
  }
  const std::size_t slots = sched_->bind(app.get());
  ++started_count_;
  events_->send("EXEC", kEvtExecAppStarted, EventType::kInfo, "app '%s' started (%zu schedule entr%s)", name, slots,
                slots == 1 ? "y" : "ies");
  apps_[app_count_++] = std::move(app);
}

Status Executive::start() {
  EventService::describe(*dict_);
  Scheduler::describe(*dict_);
  char path[256];
  char err[200];
  std::snprintf(path, sizeof path, "%s/%s", opt_.tables_dir, opt_.schedule_file);
  if (!load_schedule(path, *sched_table_, events_.get(), err, sizeof err)) return Status::kError;
  char names[kExecMaxApps][kAppNameMax];
  std::size_t n = 0;
  if (read_startup(names, n) != Status::kOk) return Status::kError;
  frames_.reset(new FramePool(opt_.frames));
  ctx_.frames = frames_.get();
  sched_.reset(new Scheduler(*sched_table_, *clock_, events_.get(), opt_.sched));
  sched_->set_world(world_);
  exec_app_.reset(new ExecApp(*this));
  exec_app_->register_messages(*dict_);
  exec_app_->attach(ctx_);
  if (exec_app_->init(ctx_) != Status::kOk) {
    events_->send("EXEC", kEvtExecAppFailed, EventType::kCritical, "executive app init failed");
    return Status::kError;
  }
  sched_->bind(exec_app_.get());
  for (std::size_t i = 0; i < n; ++i) start_app(names[i]);
  sched_->report_unbound();
  events_->send("EXEC", kEvtExecStarted, EventType::kInfo, "started %zu app(s), %zu failed, %s clock", started_count_,
                failed_count_, opt_.lockstep ? "lockstep" : "real");
  return Status::kOk;
}

Worker* Executive::create_worker(WorkerTask& task, const WorkerConfig& cfg) {
  if (worker_count_ >= kSchedMaxWorkers || !sched_) return nullptr;
  std::unique_ptr<Worker> w(new Worker(task, *sb_, *clock_, cfg));
  if (!w->start()) return nullptr;
  if (!sched_->add_worker(w.get())) return nullptr;
  workers_[worker_count_] = std::move(w);
  return workers_[worker_count_++].get();
}

void Executive::run_real(const std::atomic<bool>* stop) {
  if (!sched_ || opt_.lockstep) return;
  sched_->run_real(stop ? *stop : g_stop);
}

std::uint64_t Executive::run_lockstep(std::uint64_t duration_us, Scheduler::StopPredicate stop, void* user) {
  if (!sched_ || !opt_.lockstep) return 0;
  return sched_->run_lockstep(duration_us, stop, user);
}

void Executive::shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  for (std::size_t i = 0; i < worker_count_; ++i) workers_[i]->stop();
  for (std::size_t i = app_count_; i > 0; --i) apps_[i - 1]->shutdown();
  if (sched_) {
    events_->send("EXEC", kEvtExecShutdown, EventType::kInfo, "shutdown at %.3f s after %llu minor frames",
                  static_cast<double>(clock_->now_us()) / 1e6,
                  static_cast<unsigned long long>(sched_->minor_cycles()));
  }
  // Workers reference app-owned tasks: destroy them before the apps.
  for (std::size_t i = 0; i < worker_count_; ++i) workers_[i].reset();
  worker_count_ = 0;
}

App* Executive::find_app(const char* name) const {
  for (std::size_t i = 0; i < app_count_; ++i) {
    if (std::strcmp(apps_[i]->name(), name) == 0) return apps_[i].get();
  }
  return nullptr;
}

void Executive::install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  (void)sigaction(SIGINT, &sa, nullptr);
  (void)sigaction(SIGTERM, &sa, nullptr);
}

std::atomic<bool>& Executive::signal_stop_flag() { return g_stop; }

void describe_all(const AppRegistry& registry, MessageDictionary& dict, TableCatalog& cat) {
  EventService::describe(dict);
  Scheduler::describe(dict);
  describe_exec(dict);
  for (std::size_t i = 0; i < registry.size(); ++i) {
    std::unique_ptr<App> app = registry.factory_at(i)();
    if (!app) continue;
    app->register_messages(dict);
    app->register_tables(cat);
  }
}

}  // namespace fsw

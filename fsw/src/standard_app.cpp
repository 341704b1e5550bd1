#include "fsw/standard_app.hpp"

#include <cstring>

namespace fsw {

StandardApp::StandardApp(const char* name, const AppSpec& spec)
    : App(name),
      table_(spec.table),
      cmd_mid_(spec.cmd_mid),
      cmd_pipe_name_(spec.cmd_pipe),
      cmd_depth_(spec.cmd_depth),
      hk_every_cycles_(spec.hk_every_cycles),
      hk_before_step_(spec.hk_before_step) {}

void StandardApp::register_messages(MessageDictionary& dict) const {
  add_common_commands(dict, name(), cmd_mid_, reset_counters_description());
  register_app_messages(dict);
}

Status StandardApp::init(AppContext& ctx) {
  set_command_mid(cmd_mid_);
  if (ctx.sb == nullptr || ctx.sb->create_pipe(cmd_pipe_name_, cmd_depth_, cmd_pipe_) != SbStatus::kOk ||
      ctx.sb->subscribe(cmd_pipe_, cmd_mid_, cmd_depth_) != SbStatus::kOk) {
    return Status::kError;
  }
  // A start-up table that fails validation has raised event 30 (file, key, rule) already.
  if (!load_startup_table(ctx)) return Status::kError;
  char why[96] = {0};
  if (!read_candidate(table_.pending_image(), why, sizeof why)) {
    table_.discard_pending();
    event(kEvtTableRefused, EventType::kError, "start-up table %s refused: %s", table_.schema().file, why);
    return Status::kError;
  }
  if (!table_.activate()) return Status::kError;
  commit_candidate(true);
  if (!read_hk_period()) {
    event(kEvtTableRefused, EventType::kError, "table %s: no hk_period_us and no housekeeping cycle count",
          table_.schema().file);
    return Status::kError;
  }
  return start(ctx);
}

bool StandardApp::load_startup_table(AppContext& ctx) {
  if (table_text_ != nullptr) {
    char label[96];
    std::snprintf(label, sizeof label, "%s(text)", table_.schema().file);
    return table_.load_string(table_text_, label, ctx.events, name()) == TableStatus::kOk;
  }
  char path[160];
  if (!table_path(table_.schema().file, path, sizeof path)) return false;
  return table_.load(path, ctx.events, name()) == TableStatus::kOk;
}

bool StandardApp::read_hk_period() {
  if (hk_every_cycles_ != 0) return true;
  std::int64_t us = 0;
  if (!param_read_int(table_.active(), "hk_period_us", us) || us <= 0) return false;
  hk_period_us_ = static_cast<std::uint64_t>(us);
  return true;
}

void StandardApp::take_pending_table() {
  // The safe point: the start of a cycle, before commands or inputs, so no cycle sees half a
  // table. A held table stays pending (the executive reports one that is never taken).
  if (!table_.pending()) return;
  const TableActivation policy = table_.schema().activation;
  if (policy == TableActivation::kWhenDisarmed && armed()) return;
  char why[96] = {0};
  const char* fixed = startup_only_change(table_.active(), table_.pending_image());
  if (policy == TableActivation::kOnGround && !on_ground()) {
    // Refused, not held: a table must not take effect by itself at some later landing.
    std::snprintf(why, sizeof why, "%s takes a table only on the ground; activate it again after landing", name());
  } else if (fixed != nullptr) {
    std::snprintf(why, sizeof why, "%s is fixed at start-up (restart to change it)", fixed);
  } else if (!read_candidate(table_.pending_image(), why, sizeof why)) {
    if (why[0] == '\0') std::snprintf(why, sizeof why, "parameters inconsistent");
  } else if (table_.activate()) {
    commit_candidate(false);
    (void)read_hk_period();  // hk_period_us is validated by the schema: the old one stays otherwise
    event(kEvtTableActivated, EventType::kInfo, "table activated, crc 0x%08X", table_.crc());
    return;
  }
  table_.discard_pending();
  event(kEvtTableRefused, EventType::kError, "ground table refused: %s; keeping crc 0x%08X", why, table_.crc());
}

void StandardApp::cycle(std::uint64_t now_us) {
  take_pending_table();
  (void)process_commands(cmd_pipe_);
  if (hk_before_step_ && hk_due(now_us, cycles_ + 1)) publish_hk(now_us);
  step(now_us);
  ++cycles_;
  if (!hk_before_step_ && hk_due(now_us, cycles_)) publish_hk(now_us);
}

bool StandardApp::hk_due(std::uint64_t now_us, std::uint32_t cycle_count) {
  if (hk_every_cycles_ != 0) return cycle_count % hk_every_cycles_ == 0;
  if (now_us < next_hk_us_) return false;
  next_hk_us_ = now_us + hk_period_us_;
  return true;
}

}  // namespace fsw

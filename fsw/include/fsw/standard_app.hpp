// The standard app base: what every app with commands, housekeeping and a table does the same
// way, written once.
//
//   class FooApp final : public fsw::ParamApp<Params> {
//    public:
//     FooApp() : ParamApp("foo", {kTableSchema, kCmdMid, "FOO_CMD"}) {}
//    private:
//     void apply_params(const Params& p, const Params* previous) override;  // re-derive state
//     fsw::Status start(fsw::AppContext& ctx) override;  // own pipes, devices (optional)
//     void step(std::uint64_t now_us) override;          // the scheduled work
//     void publish_hk(std::uint64_t now_us) override;    // fill and publish your HK packet
//   };
//
// The base owns:
// - the dictionary rows of NOOP and RESET_COUNTERS ("<APP>.NOOP", "<APP>.RESET_COUNTERS");
//   the app adds its own messages in register_app_messages(). (The HK common block's rows
//   come with FSW_HK_PACKET, fsw/app.hpp.)
// - init: the command pipe (spec.cmd_pipe, subscribed to spec.cmd_mid), the start-up table
//   (tables/<schema.file>, validated; a table that fails, or that params_valid() refuses, fails
//   init with an ERROR event), then the app's start().
// - cycle: (1) the table safe point, (2) at most 8 commands (NOOP, RESET_COUNTERS and the
//   length/checksum/id checks of fsw::App; other function codes reach handle_command()),
//   (3) step(now_us), (4) publish_hk() when due (before step() with spec.hk_before_step).
// - housekeeping timing: every spec.hk_every_cycles cycles if non-zero (set_hk_every_cycles()
//   changes it), else every `hk_period_us` microseconds, read from the active table (the
//   schema must then declare an integer hk_period_us).
// - table activation, by the policy the schema states (TableSchema::activation):
//     kAnyCycle      a validated ground table is taken at the start of the next cycle;
//     kWhenDisarmed  it is held (stays pending) while armed() is true, taken once disarmed;
//     kOnGround      it is refused while on_ground() is false (activate it again after landing:
//                    nothing stays pending to take effect by itself at a later landing).
//   A refused table -- flight for kOnGround, a change to a start-up-only parameter
//   (fsw::kStartupOnly), or params_valid() says no -- is dropped with an ERROR event (id 9)
//   naming the reason or the key, and the active table stays. Taken: apply_params() runs (the app re-derives what depends on the values,
//   e.g. an integrator rescaled to a new gain), then an INFO event (id 8) with the new CRC.
// No heap: the table swap, the typed copy and the checks work on storage taken at start-up.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "fsw/app.hpp"
#include "fsw/params.hpp"
#include "fsw/table.hpp"

namespace fsw {

constexpr std::uint16_t kEvtTableActivated = 8;  // base event: ground table taken (INFO)
constexpr std::uint16_t kEvtTableRefused = 9;    // base event: table refused at activation/init (ERROR)

struct AppSpec {
  const TableSchema& table;
  MsgId cmd_mid;
  const char* cmd_pipe;               // pipe name, e.g. "HB_CMD"
  std::uint16_t cmd_depth = 8;        // command pipe depth and subscription limit
  std::uint32_t hk_every_cycles = 0;  // 0: every hk_period_us (table key) instead
  // Publish housekeeping before step() instead of after it: for an app whose step forwards bus
  // packets (to), so its own HK reports the counters at the cycle start and leaves this cycle.
  bool hk_before_step = false;
};

class StandardApp : public App {
 public:
  Status init(AppContext& ctx) final;
  void cycle(std::uint64_t now_us) final;
  // The common commands' rows, then the app's own (register_app_messages).
  void register_messages(MessageDictionary& dict) const final;
  const Table& table() const { return table_; }
  // Load the start-up table from this text instead of tables/<schema.file> (tests and
  // benchmarks); call before init(). The text must outlive init().
  void use_table_text(const char* toml) { table_text_ = toml; }

 protected:
  StandardApp(const char* name, const AppSpec& spec);

  // The app's own messages (telemetry and its function codes >= 2).
  virtual void register_app_messages(MessageDictionary& dict) const {}
  // What RESET_COUNTERS zeroes, for the dictionary (the base's counters, then on_reset_counters()).
  virtual const char* reset_counters_description() const { return "Reset the command counters and the app's own counters"; }
  // The app's own start-up after the command pipe and the table (pipes, devices, init event).
  virtual Status start(AppContext& ctx) { return Status::kOk; }
  virtual void step(std::uint64_t now_us) = 0;
  virtual void publish_hk(std::uint64_t now_us) {}
  // The conditions the activation policies name; only the policy's one is asked.
  virtual bool armed() const { return false; }
  virtual bool on_ground() const { return true; }

  void set_hk_every_cycles(std::uint32_t n) { hk_every_cycles_ = n; }
  // For an app's own table commands (load into the pending buffer, dump): the base still
  // decides when a pending table is taken.
  Table& mutable_table() { return table_; }
  PipeId command_pipe() const { return cmd_pipe_; }
  std::uint32_t cycles() const { return cycles_; }

 private:
  // Copy a validated image into the candidate parameters and check them; false: refused
  // (why says why). commit_candidate() makes them the app's parameters.
  virtual bool read_candidate(const TableImage& img, char* why, std::size_t cap) = 0;
  virtual void commit_candidate(bool at_init) = 0;

  void take_pending_table();
  bool load_startup_table(AppContext& ctx);
  bool read_hk_period();
  // Housekeeping due in the cycle that will have run cycle_count cycles (moves the period on).
  bool hk_due(std::uint64_t now_us, std::uint32_t cycle_count);

  Table table_;
  MsgId cmd_mid_;
  const char* cmd_pipe_name_;
  std::uint16_t cmd_depth_;
  std::uint32_t hk_every_cycles_;
  bool hk_before_step_;
  const char* table_text_ = nullptr;
  std::uint64_t hk_period_us_ = 0;
  std::uint64_t next_hk_us_ = 0;
  std::uint32_t cycles_ = 0;
  PipeId cmd_pipe_ = kInvalidPipe;
};

// StandardApp with typed parameters P: a struct with a read_params(const TableImage&, P&)
// found by argument-dependent lookup (FSW_PARAM_READER defines it next to the schema).
template <class P>
class ParamApp : public StandardApp {
 public:
  const P& params() const { return params_; }

 protected:
  ParamApp(const char* name, const AppSpec& spec) : StandardApp(name, spec) {}
  // Checks across values the schema's rules cannot express (e.g. a logic's own consistency);
  // false refuses the table (write why, <= cap).
  virtual bool params_valid(const P& p, char* why, std::size_t cap) const { return true; }
  // The new parameters are params() already; previous is the replaced set (nullptr at init).
  virtual void apply_params(const P& p, const P* previous) = 0;

 private:
  bool read_candidate(const TableImage& img, char* why, std::size_t cap) final {
    if (!read_params(img, candidate_)) {
      std::snprintf(why, cap, "table does not match the parameter declaration");
      return false;
    }
    return params_valid(candidate_, why, cap);
  }
  void commit_candidate(bool at_init) final {
    previous_ = params_;
    params_ = candidate_;
    apply_params(params_, at_init ? nullptr : &previous_);
  }

  P params_{};
  P candidate_{};
  P previous_{};
};

}  // namespace fsw

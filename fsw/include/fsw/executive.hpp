// Executive: builds the configuration from tables/startup.toml and tables/schedule.toml,
// starts the apps, runs the schedule on the chosen clock and shuts down cleanly.
//
// Start-up: every app listed (and enabled) in startup.toml is created from the AppRegistry,
// its messages and tables are registered into the dictionary/catalog, then init() runs. An
// app whose init fails (or that is not in the registry) is reported by an ERROR event and
// not scheduled; the others run. Schedule entries naming apps that did not start are
// skipped with an INFO event.
//
// The executive's own app "exec" (commands 0x1800, EXEC.HK 0x0800, SB.STATS 0x0803,
// SCHED.HK 0x0802) is always created; schedule it at 1 Hz to get its telemetry.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "fsw/app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/frame_pool.hpp"
#include "fsw/msg.hpp"
#include "fsw/sb.hpp"
#include "fsw/scheduler.hpp"
#include "fsw/table.hpp"
#include "fsw/worker.hpp"

namespace fsw {

using AppFactory = std::unique_ptr<App> (*)();

class AppRegistry {
 public:
  static constexpr std::size_t kCapacity = 32;
  bool add(const char* name, AppFactory f);  // false if full or duplicate
  AppFactory find(const char* name) const;
  std::size_t size() const { return count_; }
  const char* name_at(std::size_t i) const { return names_[i]; }
  AppFactory factory_at(std::size_t i) const { return factories_[i]; }

 private:
  const char* names_[kCapacity] = {nullptr};
  AppFactory factories_[kCapacity] = {nullptr};
  std::size_t count_ = 0;
};

struct ExecOptions {
  const char* tables_dir = "tables";
  const char* startup_file = "startup.toml";    // relative to tables_dir
  const char* schedule_file = "schedule.toml";  // relative to tables_dir
  // Table service (EXEC.TABLE_*): "staging/NAME.toml" loads from staging_dir; dumps are
  // written into dump_dir (created on first dump).
  const char* staging_dir = "staging";
  const char* dump_dir = "dump";
  bool lockstep = false;
  EventConfig events;
  SbConfig sb;
  FramePoolConfig frames;  // startup.toml [frame_pool] overrides
  SchedulerOptions sched;
};

constexpr std::size_t kExecMaxApps = 24;

// EXEC.HK (0x0800)
constexpr MsgId kExecCmdMid = make_cmd_mid(0x000);
constexpr MsgId kExecHkMid = make_tlm_mid(0x000);
constexpr MsgId kSbStatsMid = make_tlm_mid(0x003);
constexpr std::uint8_t kExecFcResetSchedStats = 2;
constexpr std::uint8_t kExecFcResetEventFilters = 3;
// Table service: the table argument is a table (schema) name or an app name (its first table).
constexpr std::uint8_t kExecFcTableLoad = 4;      // ExecTableFileCmd: validate + stage
constexpr std::uint8_t kExecFcTableActivate = 5;  // ExecTableCmd: owning app swaps at its next cycle
constexpr std::uint8_t kExecFcTableDump = 6;      // ExecTableFileCmd: active table -> dump_dir/file
constexpr MsgId kTablesHkMid = make_tlm_mid(0x004);
constexpr std::size_t kExecFileArgMax = 64;

#define FSW_EXEC_TABLE_CMD(F, A, R, P, M, D) \
  A(char, table, kTableNameMax, "", "table name or owning app name") /* NUL-terminated */
FSW_CMD_PACKET(ExecTableCmd, FSW_EXEC_TABLE_CMD);
#define FSW_EXEC_TABLE_FILE_CMD(F, A, R, P, M, D) \
  A(char, table, kTableNameMax, "", "table name or owning app name") \
  A(char, file, kExecFileArgMax, "", "load: NAME.toml (tables dir) or staging/NAME.toml; dump: NAME.toml in the dump dir, empty = <table>.toml")
FSW_CMD_PACKET(ExecTableFileCmd, FSW_EXEC_TABLE_FILE_CMD);

// TABLES.HK (0x0804): status of every registered table (index order), each exec cycle. One
// packet for all tables so the telemetry output's per-id rate limit cannot hide any of them.
constexpr std::size_t kTablesHkMax = 24;        // tables reported (the registry holds more)
constexpr std::size_t kTablesHkNamesMax = 400;  // "name0,name1,..." in index order
#define FSW_TABLES_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint16_t, count, "", "tables registered") \
  F(std::uint16_t, shown, "", "entries filled (at most 24)") /* entries filled below (min(count, kTablesHkMax)) */ \
  P(std::uint32_t, spare, 1) \
  A(char, names, kTablesHkNamesMax, "", "table names, comma-separated, in entry order") \
  A(std::uint32_t, active_crc, kTablesHkMax, "", "CRC-32 of each active table") \
  A(std::uint32_t, loads, kTablesHkMax, "", "validated loads per table") /* validated loads (start-up, app and ground) */ \
  A(std::uint32_t, rejects, kTablesHkMax, "", "loads rejected by validation per table") \
  A(std::uint32_t, activations, kTablesHkMax, "", "activations by the owning app per table") \
  A(std::uint8_t, last_result, kTablesHkMax, "", "TableStatus of the last load (0 ok, 9 rule; docs/tables.md)") \
  A(std::uint8_t, staged, kTablesHkMax, "", "1: ground load validated, waiting for TABLE_ACTIVATE") \
  A(std::uint8_t, pending, kTablesHkMax, "", "1: activation requested, waiting for the app's cycle") \
  A(std::uint8_t, has_active, kTablesHkMax, "", "1: the table has an active image")
FSW_TLM_PACKET(TablesHkPacket, FSW_TABLES_HK_PACKET);
static_assert(sizeof(TablesHkPacket) <= kMaxPacketSize, "TABLES.HK must fit a bus packet");

#define FSW_EXEC_HK_PACKET(F, A, R, P, M, D) \
  M(AppHkCommon, common) \
  D(common.cmd_count, "", "commands accepted") \
  D(common.cmd_error_count, "", "commands rejected") \
  D(common.table_crc, "", "unused (0)") \
  F(std::uint64_t, uptime_us, "us", "mission time") \
  F(std::uint16_t, apps_started, "", "apps whose init succeeded") \
  F(std::uint16_t, apps_failed, "", "apps that failed to start (not scheduled)") \
  F(std::uint32_t, events_sent, "", "events emitted") \
  F(std::uint32_t, events_suppressed, "", "events suppressed by rate limit") \
  P(std::uint32_t, spare, 1)
FSW_TLM_PACKET(ExecHkPacket, FSW_EXEC_HK_PACKET);

constexpr std::size_t kSbStatsPipes = 32;
constexpr std::size_t kSbStatsMids = 48;
#define FSW_SB_STATS_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, publish_count, "", "packets published") \
  F(std::uint32_t, no_route_count, "", "published with no subscriber") \
  F(std::uint32_t, drop_count, "", "deliveries dropped (pipe full, limit, no buffer)") \
  F(std::uint32_t, bad_packet_count, "", "publish calls rejected for bad length") \
  F(std::uint32_t, buffers_in_use, "", "pool buffers in use") \
  F(std::uint32_t, buffers_high_water, "", "pool buffers high-water mark") \
  F(std::uint16_t, pipe_count, "", "pipes created") \
  F(std::uint16_t, mid_count, "", "valid entries in mid[]") \
  P(std::uint32_t, spare, 1) \
  A(std::uint16_t, pipe_depth, kSbStatsPipes, "", "depth per pipe (pipe id order)") \
  A(std::uint16_t, pipe_in_use, kSbStatsPipes, "", "messages queued per pipe") \
  A(std::uint16_t, pipe_high_water, kSbStatsPipes, "", "high-water mark per pipe") \
  A(std::uint32_t, pipe_drops, kSbStatsPipes, "", "drops per pipe") \
  A(std::uint16_t, mid, kSbStatsMids, "", "message ids with traffic, ascending") \
  A(std::uint32_t, mid_publish_count, kSbStatsMids, "", "publish count per listed mid") \
  A(std::uint32_t, mid_drop_count, kSbStatsMids, "", "drop count per listed mid")
FSW_TLM_PACKET(SbStatsPacket, FSW_SB_STATS_PACKET);

enum ExecEventId : std::uint16_t {
  kEvtExecAppStarted = 40,
  kEvtExecAppFailed = 41,
  kEvtExecAppUnknown = 42,
  kEvtExecStartupTable = 43,
  kEvtExecShutdown = 44,
  kEvtExecStarted = 45,
  // 46, 47: scheduler statistics / event filters reset
  kEvtExecTableLoaded = 48,
  kEvtExecTableLoadFailed = 49,
  kEvtExecTableActivateRequested = 50,
  kEvtExecTableActivateFailed = 51,
  kEvtExecTableActivated = 52,
  kEvtExecTableDumped = 53,
  kEvtExecTableDumpFailed = 54,
  kEvtExecTableUnknown = 55,
  kEvtExecTableBadPath = 56,
  kEvtExecTableActivateStuck = 57,  // requested activation not taken after kExecActivateWaitCycles
  kEvtExecTableRefused = 58,        // the owning app discarded the requested table; the active one stays
};
// Exec cycles after TABLE_ACTIVATE without the owning app swapping before an ERROR event
// (an app that only activates its table in init never takes a ground activation).
constexpr std::uint16_t kExecActivateWaitCycles = 5;

class Executive : public WorkerHost {
 public:
  Executive(const AppRegistry& registry, const ExecOptions& opt);
  ~Executive() override;

  void set_devices(const DeviceSet& d) { ctx_.devices = d; }  // before start()
  void set_world(LockstepWorld* w);
  // Reads the start-up and schedule tables, creates + inits apps, builds the scheduler.
  // kError only if the schedule or start-up table itself is unusable.
  Status start();
  // Real clock until stop (or SIGINT/SIGTERM when install_signal_handlers() was called).
  void run_real(const std::atomic<bool>* stop = nullptr);
  std::uint64_t run_lockstep(std::uint64_t duration_us, Scheduler::StopPredicate stop = nullptr,
                             void* user = nullptr);
  void shutdown();  // idempotent: stops workers, calls every app's shutdown()

  Worker* create_worker(WorkerTask& task, const WorkerConfig& cfg) override;

  SoftwareBus& sb() { return *sb_; }
  EventService& events() { return *events_; }
  Clock& clock() { return *clock_; }
  LockstepClock* lockstep_clock() { return lockstep_clock_; }
  FramePool& frames() { return *frames_; }
  MessageDictionary& dict() { return *dict_; }
  TableCatalog& tables() { return catalog_; }
  TableRegistry& table_registry() { return table_registry_; }
  const ExecOptions& options() const { return opt_; }
  Scheduler* scheduler() { return sched_.get(); }
  AppContext& context() { return ctx_; }
  App* find_app(const char* name) const;
  std::size_t apps_started() const { return started_count_; }
  std::size_t apps_failed() const { return failed_count_; }
  // Name of the i-th app of the start-up list that did not start (i < apps_failed()), else "".
  const char* failed_app_name(std::size_t i) const { return i < failed_count_ ? failed_names_[i] : ""; }

  static void install_signal_handlers();
  static std::atomic<bool>& signal_stop_flag();

 private:
  Status read_startup(char names[][kAppNameMax], std::size_t& n);
  void start_app(const char* name);
  void note_failed(const char* name);

  const AppRegistry& registry_;
  ExecOptions opt_;
  std::unique_ptr<Clock> clock_owner_;
  Clock* clock_ = nullptr;
  LockstepClock* lockstep_clock_ = nullptr;
  std::unique_ptr<SoftwareBus> sb_;
  std::unique_ptr<EventService> events_;
  std::unique_ptr<FramePool> frames_;
  std::unique_ptr<MessageDictionary> dict_;
  TableCatalog catalog_;
  // Declared before the apps so it outlives the Tables that unregister in their destructors.
  TableRegistry table_registry_;
  std::unique_ptr<ScheduleTable> sched_table_;
  std::unique_ptr<Scheduler> sched_;
  std::unique_ptr<App> exec_app_;
  std::unique_ptr<App> apps_[kExecMaxApps];
  std::size_t app_count_ = 0;
  // Apps whose init failed: never scheduled, but kept alive until shutdown because init may
  // already have handed the bus, a worker or the frame pool pointers into them.
  std::unique_ptr<App> failed_apps_[kExecMaxApps];
  std::size_t failed_app_count_ = 0;
  std::size_t started_count_ = 0;
  std::size_t failed_count_ = 0;
  char failed_names_[kExecMaxApps][kAppNameMax] = {};
  std::unique_ptr<Worker> workers_[kSchedMaxWorkers];
  std::size_t worker_count_ = 0;
  LockstepWorld* world_ = nullptr;
  AppContext ctx_;
  bool shut_down_ = false;
};

// Offline helper for fsw_dict: instantiate every registered app (without init) and collect
// its messages and table schemas, plus the framework's own.
void describe_all(const AppRegistry& registry, MessageDictionary& dict, TableCatalog& cat);

}  // namespace fsw

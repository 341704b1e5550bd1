// Static cyclic scheduler driven by tables/schedule.toml.
//
// A major frame is `minor_frames` minor frames of `minor_period_us` each (200 Hz to start).
// Each schedule entry names an app, its time budget and either a rate (slots spread evenly:
// frame(i) = offset + floor(i * minor_frames / n), n = rate_hz * major period) or an explicit
// list of frames. Inside a minor frame, apps run in table order.
//
// Time model (real clock): minor frame k starts at t0 + k * minor_period_us (absolute; the
// schedule never drifts). The scheduler sleeps until that instant, records the wake-up
// lateness, runs the frame's apps and measures each app's execution time against its
// budget (overrun: counted + ERROR event, rate-limited).
// Catch-up rule: after a frame, if the clock is already past the start of frame k+2 (i.e. at
// least one whole frame was lost), the frames that can no longer start on time are skipped:
// k jumps to floor((now - t0) / minor_period_us), each skipped frame is a slip, counted for
// every rate group that had apps in it, and one ERROR event reports the slip. A frame that is
// late by less than one period is run late (counted in the lateness statistics, not a slip).
//
// Lockstep: before each minor frame the scheduler calls world->advance_to(t_frame), sets the
// lockstep clock to t_frame, steps the workers, then runs the apps. No sleeping, no slips;
// execution times are measured but never reported as overruns unless
// lockstep_check_budgets is set (wall time is not deterministic).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/msg.hpp"

namespace fsw {

class App;
class Worker;
class SoftwareBus;

constexpr std::size_t kSchedMaxEntries = 24;
constexpr std::size_t kSchedMaxFrames = 400;
constexpr std::size_t kSchedMaxPerSlot = 16;
constexpr std::size_t kSchedMaxGroups = 8;
constexpr std::size_t kSchedMaxWorkers = 4;

struct ScheduleEntry {
  char app[kAppNameMax] = {0};
  std::uint32_t budget_us = 0;
  std::uint32_t rate_mhz = 0;  // runs per second * 1000 (derived from the frame list)
  std::uint16_t group = 0;     // rate-group index (entries with equal rate share one)
  std::uint16_t runs_per_major = 0;
};

struct ScheduleTable {
  std::uint32_t minor_period_us = 5000;
  std::uint16_t minor_frames = 200;
  std::uint16_t entry_count = 0;
  ScheduleEntry entries[kSchedMaxEntries];
  // slot_entries[f][0..slot_count[f]) = entry indices run in minor frame f, in table order
  std::uint8_t slot_count[kSchedMaxFrames] = {0};
  std::uint8_t slot_entries[kSchedMaxFrames][kSchedMaxPerSlot] = {{0}};
  std::uint16_t group_count = 0;
  std::uint32_t group_rate_mhz[kSchedMaxGroups] = {0};
};

// Parses and validates a schedule table. On failure: false, an ERROR event if events is
// set, and a reason in err (file, key, rule).
bool load_schedule(const char* path, ScheduleTable& out, EventService* events, char* err,
                   std::size_t err_cap);
bool parse_schedule(const char* toml_text, const char* source_name, ScheduleTable& out,
                    EventService* events, char* err, std::size_t err_cap);

// Simulated world stepped by the lockstep scheduler (implemented in platform/sim).
class LockstepWorld {
 public:
  virtual ~LockstepWorld() = default;
  // Advance the world to mission time t_us (called before the minor frame at t_us runs).
  virtual void advance_to(std::uint64_t t_us) = 0;
};

// Wake-up lateness histogram: 1 us bins to 1023 us, then 64 us bins to ~66 ms.
class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = 2048;
  void add(std::uint64_t us);
  std::uint64_t percentile(double p) const;  // bin upper bound, us
  std::uint64_t max() const { return max_; }
  std::uint64_t count() const { return count_; }
  void reset();

 private:
  std::uint32_t bins_[kBins] = {0};
  std::uint64_t count_ = 0;
  std::uint64_t max_ = 0;
};

struct AppRunStats {
  std::uint32_t runs = 0;
  std::uint32_t overruns = 0;
  std::uint32_t max_time_us = 0;
  std::uint32_t last_time_us = 0;
  std::uint32_t exceptions = 0;  // cycle() threw (a defect in the app)
};

struct GroupStats {
  std::uint32_t cycles = 0;
  std::uint32_t slips = 0;
  LatencyHistogram latency;
};

// SCHED.HK (mid 0x0802)
constexpr MsgId kSchedHkMid = make_tlm_mid(0x002);
#define FSW_SCHED_HK_PACKET(F, A, R, P, M, D) \
  F(std::uint32_t, minor_cycles, "", "minor frames run") \
  F(std::uint32_t, major_cycles, "", "major frames completed") \
  F(std::uint32_t, slips, "", "minor frames skipped by the catch-up rule") \
  F(std::uint32_t, overruns, "", "app budget overruns, all apps") \
  F(std::uint32_t, max_latency_us, "us", "max minor-frame wake-up lateness") \
  F(std::uint32_t, p99_latency_us, "us", "99th percentile wake-up lateness") \
  F(std::uint16_t, group_count, "", "rate groups in use") \
  F(std::uint16_t, entry_count, "", "schedule entries in use") \
  P(std::uint32_t, spare, 1) \
  A(std::uint32_t, group_rate_mhz, kSchedMaxGroups, "mHz", "rate of each rate group") \
  A(std::uint32_t, group_cycles, kSchedMaxGroups, "", "RgCycles: frames in which the group ran") \
  A(std::uint32_t, group_slips, kSchedMaxGroups, "", "RgCycleSlips: group frames skipped") \
  A(std::uint32_t, group_max_latency_us, kSchedMaxGroups, "us", "max wake-up lateness per group") \
  A(std::uint32_t, group_p99_latency_us, kSchedMaxGroups, "us", "p99 wake-up lateness per group") \
  A(std::uint32_t, app_runs, kSchedMaxEntries, "", "runs per schedule entry (table order)") \
  A(std::uint32_t, app_overruns, kSchedMaxEntries, "", "budget overruns per entry") \
  A(std::uint32_t, app_max_time_us, kSchedMaxEntries, "us", "RgMaxTime: max execution time per entry") \
  A(std::uint32_t, app_budget_us, kSchedMaxEntries, "us", "time budget per entry")
FSW_TLM_PACKET(SchedHkPacket, FSW_SCHED_HK_PACKET);

struct SchedulerOptions {
  bool lockstep_check_budgets = false;
  // Real clock: > 0 runs the scheduler thread SCHED_FIFO at this priority (1..99) for
  // low wake-up jitter; if the OS refuses, an ERROR event says so and the run continues
  // at normal priority. The timer slack is always set to 1 ns in run_real().
  int rt_priority = 0;
};

enum SchedEventId : std::uint16_t {
  kEvtSchedOverrun = 20,
  kEvtSchedSlip = 21,
  kEvtSchedSkipApp = 22,
  kEvtSchedTable = 23,
  kEvtSchedPriority = 24,
  kEvtSchedAppException = 25,
  kEvtSchedClockStep = 26,
};

class Scheduler {
 public:
  Scheduler(const ScheduleTable& table, Clock& clock, EventService* events,
            const SchedulerOptions& opt = SchedulerOptions{});

  // Bind a started app to every entry with its name. Entries left unbound are skipped
  // (one INFO event each from report_unbound()).
  std::size_t bind(App* app);
  void report_unbound();
  bool add_worker(Worker* w);
  void set_world(LockstepWorld* w) { world_ = w; }

  // Run minor frame number k (absolute index) at its nominal time; used by both loops.
  void run_frame(std::uint64_t k, std::uint64_t latency_us);

  // Real clock: run until stop becomes true. t0 = clock now at entry (aligned to us).
  // A clock that jumps forward is a stall: the lost frames are skipped (slips), never run in
  // a burst. A clock found behind the next frame's time by more than two periods has stepped
  // back: the schedule is re-based one period from now (counted, event), never waited out.
  void run_real(const std::atomic<bool>& stop);
  // Lockstep: run frames until simulated time reaches end (relative to the first frame),
  // or stop(user) returns true after a frame. Returns the number of frames run.
  using StopPredicate = bool (*)(void* user);
  std::uint64_t run_lockstep(std::uint64_t duration_us, StopPredicate stop = nullptr,
                             void* user = nullptr);

  const ScheduleTable& table() const { return table_; }
  const AppRunStats& app_stats(std::size_t entry) const { return app_stats_[entry]; }
  const GroupStats& group_stats(std::size_t g) const { return group_stats_[g]; }
  std::uint64_t minor_cycles() const { return minor_cycles_; }
  std::uint64_t slips() const { return slips_; }
  std::uint64_t clock_steps_back() const { return clock_steps_back_; }
  const LatencyHistogram& latency() const { return latency_; }
  std::uint64_t next_frame() const { return next_frame_; }
  void fill_hk(SchedHkPacket& pkt) const;
  void reset_stats();
  static void describe(MessageDictionary& dict);

 private:
  void run_entry(std::size_t e, std::uint64_t now_us);
  void record_slips(std::uint64_t first, std::uint64_t count);
  void set_realtime();

  ScheduleTable table_;
  Clock& clock_;
  EventService* events_;
  SchedulerOptions opt_;
  LockstepWorld* world_ = nullptr;
  App* bound_[kSchedMaxEntries] = {nullptr};
  Worker* workers_[kSchedMaxWorkers] = {nullptr};
  std::size_t worker_count_ = 0;
  AppRunStats app_stats_[kSchedMaxEntries];
  GroupStats group_stats_[kSchedMaxGroups];
  LatencyHistogram latency_;
  std::uint64_t minor_cycles_ = 0;
  std::uint64_t slips_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t next_frame_ = 0;
  std::uint64_t t0_us_ = 0;
  std::uint64_t clock_steps_back_ = 0;
};

}  // namespace fsw

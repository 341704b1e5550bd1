#include "fsw/scheduler.hpp"

#include <cmath>
#include <cerrno>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <time.h>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <toml++/toml.h>

#include "fsw/app.hpp"
#include "fsw/worker.hpp"

namespace fsw {

// ---------------- LatencyHistogram ----------------
void LatencyHistogram::add(std::uint64_t us) {
  std::size_t bin = us < 1024 ? static_cast<std::size_t>(us) : 1024 + static_cast<std::size_t>((us - 1024) / 64);
  if (bin >= kBins) bin = kBins - 1;
  ++bins_[bin];
  ++count_;
  if (us > max_) max_ = us;
}

std::uint64_t LatencyHistogram::percentile(double p) const {
  if (count_ == 0) return 0;
  const double want = std::ceil(p / 100.0 * static_cast<double>(count_));
  std::uint64_t target = want < 1 ? 1 : static_cast<std::uint64_t>(want);
  std::uint64_t acc = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    acc += bins_[b];
    if (acc >= target) {
      const std::uint64_t upper = b < 1024 ? b : 1024 + (b - 1024) * 64 + 63;
      return upper < max_ ? upper : max_;
    }
  }
  return max_;
}

void LatencyHistogram::reset() {
  std::memset(bins_, 0, sizeof bins_);
  count_ = 0;
  max_ = 0;
}

// ---------------- schedule table parsing ----------------
namespace {

bool fail(char* err, std::size_t cap, EventService* ev, const char* src, const char* key, const char* rule) {
  if (err && cap) std::snprintf(err, cap, "%s: key '%s': %s", src, key, rule);
  if (ev) ev->send("SCHED", kEvtSchedTable, EventType::kError, "schedule rejected: key '%s' %s file %s", key, rule, src);
  return false;
}

bool get_int(const toml::node* n, std::int64_t& out) {
  if (n == nullptr || !n->is_integer()) return false;
  out = n->as_integer()->get();
  return true;
}

bool get_num(const toml::node* n, double& out) {
  if (n == nullptr) return false;
  if (n->is_integer()) {
    out = static_cast<double>(n->as_integer()->get());
    return true;
  }
  if (n->is_floating_point()) {
    out = n->as_floating_point()->get();
    return std::isfinite(out);
  }
  return false;
}

bool add_to_slot(ScheduleTable& t, std::size_t frame, std::uint8_t entry) {
  if (t.slot_count[frame] >= kSchedMaxPerSlot) return false;
  for (std::uint8_t i = 0; i < t.slot_count[frame]; ++i) {
    if (t.slot_entries[frame][i] == entry) return true;
  }
  t.slot_entries[frame][t.slot_count[frame]++] = entry;
  return true;
}

bool parse_entry(const toml::table& e, std::size_t idx, ScheduleTable& out, EventService* ev, const char* src, char* err,
                 std::size_t cap) {
  char key[64];
  for (const auto& kv : e) {
    const std::string_view k = kv.first.str();
    if (k != "app" && k != "rate_hz" && k != "offset" && k != "frames" && k != "budget_us") {
      std::snprintf(key, sizeof key, "entry[%zu].%.*s", idx, static_cast<int>(k.size()), k.data());
      return fail(err, cap, ev, src, key, "unknown key");
    }
  }
  ScheduleEntry& se = out.entries[idx];
  std::snprintf(key, sizeof key, "entry[%zu].app", idx);
  const toml::node* app = e.get("app");
  if (app == nullptr) return fail(err, cap, ev, src, key, "missing required key");
  if (!app->is_string()) return fail(err, cap, ev, src, key, "must be a string");
  const std::string& name = app->as_string()->get();
  if (name.empty() || name.size() >= kAppNameMax) return fail(err, cap, ev, src, key, "length must be 1..19");
  std::memcpy(se.app, name.c_str(), name.size() + 1);
  for (std::size_t j = 0; j < idx; ++j) {
    if (std::strcmp(out.entries[j].app, se.app) == 0) return fail(err, cap, ev, src, key, "app listed twice");
  }
  std::int64_t budget = 0;
  std::snprintf(key, sizeof key, "entry[%zu].budget_us", idx);
  if (!get_int(e.get("budget_us"), budget)) return fail(err, cap, ev, src, key, "required integer");
  if (budget < 1 || budget > static_cast<std::int64_t>(out.minor_period_us)) {
    return fail(err, cap, ev, src, key, "must be in [1, minor period] us");
  }
  se.budget_us = static_cast<std::uint32_t>(budget);
  const toml::node* frames = e.get("frames");
  const toml::node* rate = e.get("rate_hz");
  const std::uint8_t ei = static_cast<std::uint8_t>(idx);
  std::uint16_t runs = 0;
  if ((frames != nullptr) == (rate != nullptr)) {
    std::snprintf(key, sizeof key, "entry[%zu].rate_hz", idx);
    return fail(err, cap, ev, src, key, "give exactly one of rate_hz or frames");
  }
  if (frames != nullptr) {
    std::snprintf(key, sizeof key, "entry[%zu].frames", idx);
    if (!frames->is_array() || frames->as_array()->empty()) return fail(err, cap, ev, src, key, "must be a non-empty array");
    const toml::array& a = *frames->as_array();
    if (a.size() > out.minor_frames) return fail(err, cap, ev, src, key, "more frames than the major frame has");
    for (std::size_t i = 0; i < a.size(); ++i) {
      std::int64_t f = 0;
      if (!get_int(&a[i], f) || f < 0 || f >= out.minor_frames) {
        return fail(err, cap, ev, src, key, "elements must be integers in [0, minor_frames)");
      }
      if (!add_to_slot(out, static_cast<std::size_t>(f), ei)) return fail(err, cap, ev, src, key, "slot holds > 16 apps");
    }
    runs = static_cast<std::uint16_t>(a.size());
  } else {
    std::snprintf(key, sizeof key, "entry[%zu].rate_hz", idx);
    double hz = 0;
    if (!get_num(rate, hz)) return fail(err, cap, ev, src, key, "must be a number");
    const double major_s = static_cast<double>(out.minor_period_us) * out.minor_frames / 1e6;
    const double n_runs = hz * major_s;
    const double rounded = std::round(n_runs);
    if (hz <= 0 || rounded < 1 || rounded > out.minor_frames || std::fabs(n_runs - rounded) > 1e-6) {
      return fail(err, cap, ev, src, key, "rate x major frame must be a whole number of runs in [1, minor_frames]");
    }
    std::int64_t offset = 0;
    const toml::node* off = e.get("offset");
    if (off != nullptr) {
      std::snprintf(key, sizeof key, "entry[%zu].offset", idx);
      if (!get_int(off, offset) || offset < 0 || offset >= out.minor_frames) {
        return fail(err, cap, ev, src, key, "must be an integer in [0, minor_frames)");
      }
    }
    runs = static_cast<std::uint16_t>(rounded);
    for (std::uint32_t i = 0; i < runs; ++i) {
      // Spread evenly: the integer pattern floor(i * N / n) (e.g. 30 Hz in 200 frames gives
      // steps of 6 or 7 frames, 30 or 35 ms, mean 33.3 ms).
      const std::size_t f = (static_cast<std::size_t>(offset) + (static_cast<std::size_t>(i) * out.minor_frames) / runs) %
                            out.minor_frames;
      if (!add_to_slot(out, f, ei)) return fail(err, cap, ev, src, key, "slot holds > 16 apps");
    }
  }
  se.runs_per_major = runs;
  const double major_s = static_cast<double>(out.minor_period_us) * out.minor_frames / 1e6;
  se.rate_mhz = static_cast<std::uint32_t>(std::lround(runs / major_s * 1000.0));
  // Rate groups: entries with the same rate share one group.
  std::uint16_t g = 0;
  for (; g < out.group_count; ++g) {
    if (out.group_rate_mhz[g] == se.rate_mhz) break;
  }
  if (g == out.group_count) {
    if (out.group_count >= kSchedMaxGroups) return fail(err, cap, ev, src, key, "more than 8 distinct rates");
    out.group_rate_mhz[out.group_count++] = se.rate_mhz;
  }
  se.group = g;
  return true;
}

}  // namespace

bool parse_schedule(const char* text, const char* src, ScheduleTable& out, EventService* ev, char* err, std::size_t cap) {
  out = ScheduleTable{};
  if (src == nullptr) src = "schedule";
  if (text == nullptr || text[0] == '\0') return fail(err, cap, ev, src, "-", "empty file");
  toml::table doc;
  try {
    doc = toml::parse(std::string_view(text), std::string_view(src));
  } catch (const toml::parse_error& e) {
    char rule[96];
    std::snprintf(rule, sizeof rule, "syntax error line %u: %.60s", static_cast<unsigned>(e.source().begin.line),
                  std::string(e.description()).c_str());
    return fail(err, cap, ev, src, "-", rule);
  } catch (...) {
    return fail(err, cap, ev, src, "-", "parser failure");
  }
  for (const auto& kv : doc) {
    const std::string_view k = kv.first.str();
    if (k != "minor_frame_hz" && k != "minor_frames" && k != "entry") {
      char key[64];
      std::snprintf(key, sizeof key, "%.*s", static_cast<int>(k.size()), k.data());
      return fail(err, cap, ev, src, key, "unknown key");
    }
  }
  std::int64_t hz = 0;
  if (!get_int(doc.get("minor_frame_hz"), hz)) return fail(err, cap, ev, src, "minor_frame_hz", "required integer");
  if (hz < 1 || hz > 2000 || 1000000 % hz != 0) {
    return fail(err, cap, ev, src, "minor_frame_hz", "must be in [1, 2000] and divide 1e6 us");
  }
  out.minor_period_us = static_cast<std::uint32_t>(1000000 / hz);
  std::int64_t frames = 0;
  if (!get_int(doc.get("minor_frames"), frames)) return fail(err, cap, ev, src, "minor_frames", "required integer");
  if (frames < 1 || frames > static_cast<std::int64_t>(kSchedMaxFrames)) {
    return fail(err, cap, ev, src, "minor_frames", "must be in [1, 400]");
  }
  out.minor_frames = static_cast<std::uint16_t>(frames);
  const toml::node* entries = doc.get("entry");
  if (entries == nullptr) return fail(err, cap, ev, src, "entry", "at least one [[entry]] required");
  if (!entries->is_array_of_tables()) return fail(err, cap, ev, src, "entry", "must be an array of tables [[entry]]");
  const toml::array& a = *entries->as_array();
  if (a.size() > kSchedMaxEntries) return fail(err, cap, ev, src, "entry", "more than 24 entries");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!parse_entry(*a[i].as_table(), i, out, ev, src, err, cap)) return false;
    out.entry_count = static_cast<std::uint16_t>(i + 1);
  }
  // Table order inside a slot: add_to_slot appends entry by entry, so slot lists are already
  // in table order for rate entries; explicit frame lists are merged the same way.
  return true;
}

bool load_schedule(const char* path, ScheduleTable& out, EventService* ev, char* err, std::size_t cap) {
  std::FILE* f = path ? std::fopen(path, "rb") : nullptr;
  if (f == nullptr) return fail(err, cap, ev, path ? path : "?", "-", "cannot open file");
  static thread_local char buf[kTableMaxFileBytes + 2];
  const std::size_t n = std::fread(buf, 1, kTableMaxFileBytes + 1, f);
  std::fclose(f);
  if (n > kTableMaxFileBytes) return fail(err, cap, ev, path, "-", "file larger than 64 KiB");
  buf[n] = '\0';
  return parse_schedule(buf, path, out, ev, err, cap);
}

// ---------------- Scheduler ----------------
Scheduler::Scheduler(const ScheduleTable& table, Clock& clock, EventService* events, const SchedulerOptions& opt)
    : table_(table), clock_(clock), events_(events), opt_(opt) {}

std::size_t Scheduler::bind(App* app) {
  if (app == nullptr) return 0;
  std::size_t n = 0;
  for (std::size_t e = 0; e < table_.entry_count; ++e) {
    if (std::strcmp(table_.entries[e].app, app->name()) == 0) {
      bound_[e] = app;
      ++n;
    }
  }
  return n;
}

void Scheduler::report_unbound() {
  for (std::size_t e = 0; e < table_.entry_count; ++e) {
    if (bound_[e] == nullptr && events_) {
      events_->send("SCHED", kEvtSchedSkipApp, EventType::kInfo, "schedule entry '%s' skipped: app not started",
                    table_.entries[e].app);
    }
  }
}

bool Scheduler::add_worker(Worker* w) {
  if (w == nullptr || worker_count_ >= kSchedMaxWorkers) return false;
  workers_[worker_count_++] = w;
  return true;
}

namespace {
// CPU time this thread has used, in ns (0 if the clock cannot be read).
std::uint64_t thread_cpu_ns() {
  timespec ts{};
  if (::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0;
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}
}  // namespace

void Scheduler::run_entry(std::size_t e, std::uint64_t now_us) {
  App* app = bound_[e];
  if (app == nullptr) return;
  const bool check = !clock_.is_lockstep() || opt_.lockstep_check_budgets;
  // The budget is wall time (the slot's deadline); the thread's CPU time is read as well so an
  // overrun report says whether the app worked that long or was preempted (on a loaded
  // machine without --rt-priority another process can hold the core for a whole time slice).
  const std::uint64_t c0 = check ? thread_cpu_ns() : 0;
  const std::uint64_t t0 = RealClock::monotonic_ns();
  // Apps must not throw; this is the last line of defence so one faulty app cannot take the
  // schedule down. Zero-cost when nothing is thrown.
  try {
    app->cycle(now_us);
  } catch (...) {
    ++app_stats_[e].exceptions;
    if (events_) {
      events_->send("SCHED", kEvtSchedAppException, EventType::kCritical, "app %s threw out of cycle()",
                    table_.entries[e].app);
    }
  }
  const std::uint64_t dt_us = (RealClock::monotonic_ns() - t0) / 1000u;
  AppRunStats& s = app_stats_[e];
  ++s.runs;
  s.last_time_us = static_cast<std::uint32_t>(dt_us);
  if (!check) return;
  if (dt_us > s.max_time_us) s.max_time_us = static_cast<std::uint32_t>(dt_us);
  if (dt_us > table_.entries[e].budget_us) {
    ++s.overruns;
    ++overruns_;
    if (events_) {
      const std::uint64_t c1 = thread_cpu_ns();
      const std::uint64_t cpu_us = (c0 != 0 && c1 >= c0) ? (c1 - c0) / 1000u : 0;
      const bool preempted = cpu_us <= table_.entries[e].budget_us;
      events_->send("SCHED", kEvtSchedOverrun, EventType::kError, "overrun: %s ran %llu us (CPU %llu us%s), budget %u us",
                    table_.entries[e].app, static_cast<unsigned long long>(dt_us),
                    static_cast<unsigned long long>(cpu_us), preempted ? ": preempted, not working" : "",
                    table_.entries[e].budget_us);
    }
  }
}

void Scheduler::run_frame(std::uint64_t k, std::uint64_t latency_us) {
  const std::size_t f = static_cast<std::size_t>(k % table_.minor_frames);
  latency_.add(latency_us);
  std::uint32_t groups_seen = 0;
  for (std::uint8_t i = 0; i < table_.slot_count[f]; ++i) {
    const std::uint16_t g = table_.entries[table_.slot_entries[f][i]].group;
    if ((groups_seen & (1u << g)) == 0) {
      groups_seen |= 1u << g;
      ++group_stats_[g].cycles;
      group_stats_[g].latency.add(latency_us);
    }
  }
  // Counted before the apps run, so housekeeping sent from this frame includes it.
  ++minor_cycles_;
  const std::uint64_t now = clock_.now_us();
  for (std::uint8_t i = 0; i < table_.slot_count[f]; ++i) run_entry(table_.slot_entries[f][i], now);
}

void Scheduler::record_slips(std::uint64_t first, std::uint64_t count) {
  slips_ += count;
  // Bounded: at most one major frame is inspected per group; beyond that every group with a
  // slot in the major frame has slipped at least runs_per_major times per lost major frame.
  const std::uint64_t scan = count < table_.minor_frames ? count : table_.minor_frames;
  const std::uint64_t whole_majors = count / table_.minor_frames;
  for (std::uint64_t i = 0; i < scan; ++i) {
    const std::size_t f = static_cast<std::size_t>((first + i) % table_.minor_frames);
    std::uint32_t seen = 0;
    for (std::uint8_t j = 0; j < table_.slot_count[f]; ++j) {
      const std::uint16_t g = table_.entries[table_.slot_entries[f][j]].group;
      if ((seen & (1u << g)) == 0) {
        seen |= 1u << g;
        ++group_stats_[g].slips;
      }
    }
  }
  if (whole_majors > 1) {
    for (std::uint16_t g = 0; g < table_.group_count; ++g) {
      // Approximate the lost majors beyond the first with the group's slot count per major.
      std::uint32_t per_major = 0;
      for (std::size_t e = 0; e < table_.entry_count; ++e) {
        if (table_.entries[e].group == g && table_.entries[e].runs_per_major > per_major) {
          per_major = table_.entries[e].runs_per_major;
        }
      }
      group_stats_[g].slips += static_cast<std::uint32_t>((whole_majors - 1) * per_major);
    }
  }
  if (events_) {
    events_->send("SCHED", kEvtSchedSlip, EventType::kError, "slip: %llu minor frame(s) skipped from frame %llu",
                  static_cast<unsigned long long>(count), static_cast<unsigned long long>(first));
  }
}

void Scheduler::set_realtime() {
  // Default timer slack (50 us) would be added to every absolute sleep.
  (void)prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  if (opt_.rt_priority <= 0) return;
  sched_param sp{};
  sp.sched_priority = opt_.rt_priority > 99 ? 99 : opt_.rt_priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (rc != 0 && events_) {
    events_->send("SCHED", kEvtSchedPriority, EventType::kError, "SCHED_FIFO priority %d refused (errno %d); normal priority",
                  sp.sched_priority, rc);
  }
}

void Scheduler::run_real(const std::atomic<bool>& stop) {
  set_realtime();
  const std::uint64_t period = table_.minor_period_us;
  t0_us_ = clock_.now_us() + period;  // first frame one period from now: a clean start
  std::uint64_t k = 0;
  while (!stop.load(std::memory_order_acquire)) {
    std::uint64_t t_k = t0_us_ + k * period;
    const std::uint64_t before = clock_.now_us();
    if (t_k > before + 2 * period) {
      // Stepped back: frame k is re-based to one period from now. Unsigned arithmetic wraps
      // consistently, so t0 + k * period is exactly the new frame time.
      ++clock_steps_back_;
      if (events_) {
        events_->send("SCHED", kEvtSchedClockStep, EventType::kError,
                      "clock stepped back %llu us before frame %llu: schedule re-based, not waited out",
                      static_cast<unsigned long long>(t_k - before - period), static_cast<unsigned long long>(k));
      }
      t0_us_ = before + period - k * period;
      t_k = before + period;
    }
    clock_.sleep_until_us(t_k);
    const std::uint64_t now = clock_.now_us();
    run_frame(k, now > t_k ? now - t_k : 0);
    ++k;
    const std::uint64_t after = clock_.now_us();
    if (after >= t0_us_ + (k + 1) * period) {
      const std::uint64_t resume = (after - t0_us_) / period;
      record_slips(k, resume - k);
      k = resume;
    }
    next_frame_ = k;
  }
}

std::uint64_t Scheduler::run_lockstep(std::uint64_t duration_us, StopPredicate stop, void* user) {
  const std::uint64_t period = table_.minor_period_us;
  if (next_frame_ == 0) t0_us_ = clock_.now_us();
  const std::uint64_t frames = duration_us / period;
  std::uint64_t ran = 0;
  for (; ran < frames; ++ran) {
    const std::uint64_t t = t0_us_ + next_frame_ * period;
    if (world_) world_->advance_to(t);
    clock_.sleep_until_us(t);  // lockstep: sets the time
    for (std::size_t w = 0; w < worker_count_; ++w) workers_[w]->step(t);
    run_frame(next_frame_, 0);
    ++next_frame_;
    if (stop && stop(user)) {
      ++ran;
      break;
    }
  }
  return ran;
}

void Scheduler::fill_hk(SchedHkPacket& p) const {
  p.minor_cycles = static_cast<std::uint32_t>(minor_cycles_);
  p.major_cycles = static_cast<std::uint32_t>(minor_cycles_ / table_.minor_frames);
  p.slips = static_cast<std::uint32_t>(slips_);
  p.overruns = static_cast<std::uint32_t>(overruns_);
  p.max_latency_us = static_cast<std::uint32_t>(latency_.max());
  p.p99_latency_us = static_cast<std::uint32_t>(latency_.percentile(99.0));
  p.group_count = table_.group_count;
  p.entry_count = table_.entry_count;
  for (std::size_t g = 0; g < kSchedMaxGroups; ++g) {
    p.group_rate_mhz[g] = table_.group_rate_mhz[g];
    p.group_cycles[g] = group_stats_[g].cycles;
    p.group_slips[g] = group_stats_[g].slips;
    p.group_max_latency_us[g] = static_cast<std::uint32_t>(group_stats_[g].latency.max());
    p.group_p99_latency_us[g] = static_cast<std::uint32_t>(group_stats_[g].latency.percentile(99.0));
  }
  for (std::size_t e = 0; e < kSchedMaxEntries; ++e) {
    p.app_runs[e] = app_stats_[e].runs;
    p.app_overruns[e] = app_stats_[e].overruns;
    p.app_max_time_us[e] = app_stats_[e].max_time_us;
    p.app_budget_us[e] = table_.entries[e].budget_us;
  }
}

void Scheduler::reset_stats() {
  for (auto& s : app_stats_) s = AppRunStats{};
  for (auto& g : group_stats_) {
    g.cycles = 0;
    g.slips = 0;
    g.latency.reset();
  }
  latency_.reset();
  slips_ = 0;
  clock_steps_back_ = 0;
  overruns_ = 0;
}

void Scheduler::describe(MessageDictionary& dict) {
  (void)add_tlm<SchedHkPacket>(dict, "SCHED.HK", kSchedHkMid, "Scheduler housekeeping: frames, slips, wake-up lateness, per-app execution times");
}

}  // namespace fsw

// build/bin/bench_sim: the simulated world as its own real-time process on the HIL bench.
//
//   bench_sim --prepare-tables tables build/hil/tables
//       copy the flight tables with the bench's settings (ci accepts plain commands from the
//       bench, to routes the packets the report needs); fsw --tables build/hil/tables --hil ...
//   bench_sim --scenario FILE [--links tables/hil/bench.toml] [--report R.json] [--summary]
//       run the world, link it to fsw --hil, play the operator (TAKEOFF, then START), and
//       write the same report as make sim (platform/sim/sil/sil_report.hpp).
#include <pthread.h>
#include <sched.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <atomic>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <sstream>
#include <string>

#include "apps/autonomy/autonomy_app.hpp"
#include "apps/autonomy/mission_types.hpp"
#include "bench_runner.hpp"
#include "plat/thread_acct.hpp"
#include "driver_set.hpp"
#include "hil_ground.hpp"
#include "sil_report.hpp"
#include "sil_tables.hpp"
#include "sim_bench_world.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// Table text edits and the scenario's overrides are the SIL runner's own
// (platform/sim/sil/sil_tables.hpp), so a bench run flies the configuration make sim flies.
using sil::read_file;
using sil::set_key;

// Appends items to a one-line TOML array "key = [a, b]" (keeps what is there).
void append_array(std::string& toml, const std::string& key, const std::string& items) {
  const std::size_t k = toml.find("\n" + key);
  const std::size_t at = k == std::string::npos ? (toml.compare(0, key.size(), key) == 0 ? 0 : std::string::npos) : k + 1;
  if (at == std::string::npos) {
    toml += key + " = [" + items + "]\n";
    return;
  }
  const std::size_t close = toml.find(']', at);
  const std::size_t open = toml.find('[', at);
  if (open == std::string::npos || close == std::string::npos) return;
  const bool empty = toml.find_first_not_of(" \t", open + 1) == close;
  toml.insert(close, (empty ? "" : ", ") + items);
}

int prepare_tables(const std::string& src, const std::string& dst, const sim::Scenario* sc) {
  if (std::system(("mkdir -p '" + dst + "'").c_str()) != 0) return 1;
  DIR* d = opendir(src.c_str());
  if (d == nullptr) {
    std::fprintf(stderr, "bench_sim: cannot open %s\n", src.c_str());
    return 1;
  }
  int rc = 0;
  for (dirent* e = readdir(d); e != nullptr; e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() < 6 || name.compare(name.size() - 5, 5, ".toml") != 0) continue;
    std::string text;
    if (!read_file(src + "/" + name, text)) {
      rc = 1;
      continue;
    }
    if (sc != nullptr && sil::apply_scenario_overrides(name, text, *sc)) {
      // camera, autonomy (search pattern, mission) and vision mode, exactly as in SIL
    } else if (name == "ci.toml") {
      set_key(text, "mode", "\"bench\"");
      set_key(text, "allow_unauthenticated", "true");
    } else if (name == "to.toml") {
      const unsigned want[3] = {autonomy::kAutonomyStatusMid, touchdown::kTouchdownStatusMid,
                                static_cast<unsigned>(autonomy::vision_waypoint_mid())};
      for (unsigned mid : want) {
        char id[16];
        std::snprintf(id, sizeof id, "0x%04X", mid);
        if (text.find(id) != std::string::npos) continue;  // already routed (keep its rate)
        append_array(text, "route_mids", id);
        append_array(text, "route_max_rate_hz", "0.0");
      }
    }
    std::ofstream out(dst + "/" + name, std::ios::binary);
    out << text;
    if (!out) rc = 1;
  }
  closedir(d);
  std::printf("bench_sim: bench tables in %s\n", dst.c_str());
  return rc;
}

struct Run {
  plat::SimBenchWorld* w = nullptr;
  plat::HilGround* g = nullptr;
  sil::SilReport* rep = nullptr;
  double takeoff_at_s = 1.0;
  double start_delay_s = 1.0;
  double settle_s = 1.0;
  std::uint64_t duration_us = 0;
  bool takeoff_sent = false, start_sent = false, ended = false;
  std::uint64_t end_at_us = 0, hold_since_us = 0, next_trace_us = 0, next_poll_us = 0;
  int last_mode = -1;
  std::size_t modes_reported = 0;
  bool td_fired = false;
  plat::MotorCutPath cut_path = plat::MotorCutPath::kNotCut;
  bool real_time_held = false;
  plat::BenchRunner* runner = nullptr;
  // The scenario's [[faults]] on the bench's links (bench clock): the first cut, the last
  // restore, and the first motor cut after a cut that found the motors armed.
  std::uint64_t link_cut_at_us = 0, link_restored_at_us = 0, motors_cut_at_us = 0;
  bool link_ever_cut = false, link_ever_restored = false, armed_at_cut = false, motors_cut_after_cut = false;
  sil::FlightWatch watch;  // truth along the run, scored as in SIL (run_scoring.hpp)
};

const char* cut_links_text(const plat::BenchLinkCut& c) {
  if (c.pose && c.imu) return c.camera ? "pose, IMU and camera" : "pose and IMU";
  if (c.pose) return c.camera ? "pose and camera" : "pose";
  if (c.imu) return c.camera ? "IMU and camera" : "IMU";
  return c.camera ? "camera" : "none";
}

// The scenario's link faults (the world's schedule says which are active) cut the bench's
// own links: nothing is sent on a cut link, as with a pulled cable. Edges are printed and the
// time from the first cut to the motor cut is measured on the bench clock.
void apply_link_faults(Run& r, std::uint64_t t) {
  sim::World& w = r.w->world();
  const sim::FaultSchedule& f = w.faults();
  plat::BenchLinkCut want;
  want.pose = f.pose_link_cut();
  want.imu = f.imu_link_cut();
  want.camera = f.camera_link_cut();
  const plat::BenchLinkCut& had = r.runner->link_cut();
  if (want.pose != had.pose || want.imu != had.imu || want.camera != had.camera) {
    if (want.any()) {
      std::printf("bench_sim: %7.2f s  link cut: %s (scenario fault)\n", t * 1e-6, cut_links_text(want));
      if (!r.link_ever_cut) {
        r.link_ever_cut = true;
        r.link_cut_at_us = t;
        r.armed_at_cut = w.armed();
      }
    } else {
      std::printf("bench_sim: %7.2f s  link restored\n", t * 1e-6);
      r.link_ever_restored = true;
      r.link_restored_at_us = t;
    }
    std::fflush(stdout);
    r.runner->set_link_cut(want);
  }
  if (r.link_ever_cut && r.armed_at_cut && !r.motors_cut_after_cut && !w.armed()) {
    r.motors_cut_after_cut = true;
    r.motors_cut_at_us = t;
    std::printf("bench_sim: %7.2f s  motors cut %.2f s after the link cut\n", t * 1e-6,
                (t - r.link_cut_at_us) * 1e-6);
    std::fflush(stdout);
  }
}

// The operator script and the end rules follow the SIL runner's (platform/sim/sil), so the
// bench run is judged like make sim.
bool after_step(void* user, std::uint64_t t) {
  Run& r = *static_cast<Run*>(user);
  sim::World& w = r.w->world();
  if (t >= r.next_poll_us) {
    r.g->set_time(t);
    (void)r.g->poll();
    r.next_poll_us = t + 5000;
  }
  const sim::VehicleState& v = w.truth();
  r.watch.on_step(t, w.armed(), v.p_w, v.q_wb);
  if (t >= r.next_trace_us) {
    sil::TracePoint p;
    p.t_s = t * 1e-6;
    for (int i = 0; i < 3; ++i) p.truth_m[i] = v.p_w[i];
    r.rep->trajectory.push_back(p);
    r.next_trace_us = t + 100000;
  }
  // Phases from every mode change read (a mode held for one autonomy tick is still shown).
  const plat::HilTelemetry& tm = r.g->telemetry();
  for (; r.modes_reported < tm.mode_mark_count(); ++r.modes_reported) {
    const plat::HilTelemetry::ModeMark& mk = tm.mode_mark(r.modes_reported);
    const char* name = autonomy::to_string(static_cast<autonomy::Mode>(mk.mode));
    r.rep->phases.push_back({mk.t_us * 1e-6, name});
    std::printf("bench_sim: %7.2f s  autonomy %s\n", mk.t_us * 1e-6, name);
    std::fflush(stdout);
    w.note_phase(name);  // [[faults]] triggered by a phase start now, as in SIL
  }
  apply_link_faults(r, t);
  if (tm.have_status() && tm.status().mode != r.last_mode) {
    r.last_mode = tm.status().mode;
    r.hold_since_us = t;
  }
  // The monitor's "fired" is latched per packet by HilTelemetry, so a window shorter than one
  // telemetry burst is still seen.
  const plat::TouchdownWitness& tw = tm.witness();
  if (tw.fired_seen && !r.td_fired) {
    r.td_fired = true;
    // fire_time_us is on the flight software's clock; both processes started within ~0.5 s,
    // so compare on the bench clock at reception instead (conservative).
    r.watch.on_touchdown_fired(w.first_touchdown_us(), tw.seen_at_us);
  }
  if (!r.takeoff_sent && t >= static_cast<std::uint64_t>(r.takeoff_at_s * 1e6)) {
    r.takeoff_sent = r.g->send_autonomy_command(autonomy::kFcTakeoff);
    std::printf("bench_sim: %7.2f s  operator: TAKEOFF %s\n", t * 1e-6, r.takeoff_sent ? "sent" : "send failed");
  }
  if (r.takeoff_sent && !r.start_sent && r.g->have_status() &&
      static_cast<autonomy::Mode>(r.g->status().mode) == autonomy::Mode::kHold &&
      t - r.hold_since_us >= static_cast<std::uint64_t>(r.start_delay_s * 1e6)) {
    r.start_sent = r.g->send_autonomy_command(autonomy::kFcStart);
    std::printf("bench_sim: %7.2f s  operator: START %s\n", t * 1e-6, r.start_sent ? "sent" : "send failed");
  }
  if (!r.ended && r.g->have_status()) {
    if (sil::mission_over(r.g->status(), r.start_sent, r.watch)) {
      r.ended = true;
      r.end_at_us = t + static_cast<std::uint64_t>(r.settle_s * 1e6);
    }
  }
  return (r.ended && t >= r.end_at_us) || t >= r.duration_us;
}

// The run's score (the SIL runner's scoring, platform/sim/sil/run_scoring.hpp) from the world
// and the last AUTONOMY.STATUS the bench's ground received.
void classify(Run& r, const sim::Scenario& sc) {
  sil::SilReport& rep = *r.rep;
  sim::World& w = r.w->world();
  const autonomy::AutonomyStatusPkt& s = r.g->status();
  const sil::RunEnd end = sil::end_of_run(w, sc, r.g->have_status() ? &s : nullptr);
  static_cast<sil::RunScore&>(rep) = sil::score_run(r.watch, end);
  rep.autonomy_outcome = autonomy::to_string(end.autonomy_outcome);
  rep.waypoints = s.waypoints;
  rep.waypoints_received = r.g->waypoints_seen();
  rep.telemetry_packets = r.g->packets();
  const plat::HilTelemetry& tm = r.g->telemetry();
  rep.telemetry_drops = tm.status_gaps() + tm.touchdown_gaps();
  r.cut_path = plat::attribute_motor_cut(tm.witness(), r.watch.was_armed(), w.armed());
}

// Where late steps' time went (docs/operations.md, "Bench stalls"): the histogram separates
// small jitter from stalls; each of the worst stalls is split into wake-up delay, own work by
// stage, and the kernel's view (CPU time, runnable-but-waiting time, faults, preemptions).
void print_stalls(const plat::BenchRunner& runner) {
  const plat::StallMonitor& m = runner.stalls();
  std::printf("bench_sim: step lateness (ms):");
  for (std::size_t i = 0; i < plat::StallMonitor::kBuckets; ++i) {
    const std::uint64_t up = plat::StallMonitor::bucket_upper_us(i);
    if (up > 0) std::printf(" <=%llu: %u", static_cast<unsigned long long>(up / 1000), m.bucket(i));
    else std::printf(" >100: %u", m.bucket(i));
  }
  std::printf(" (of %llu)\n", static_cast<unsigned long long>(m.iterations()));
  std::printf("bench_sim: stage max (us): fsw_frames %llu, world %llu, links %llu, ground_hook %llu; wake-up late max %llu us; "
              "major faults %lld\n",
              static_cast<unsigned long long>(m.stage_max_us(plat::LoopStage::kFswFrames)),
              static_cast<unsigned long long>(m.stage_max_us(plat::LoopStage::kWorld)),
              static_cast<unsigned long long>(m.stage_max_us(plat::LoopStage::kLinks)),
              static_cast<unsigned long long>(m.stage_max_us(plat::LoopStage::kHook)),
              static_cast<unsigned long long>(m.oversleep_max_us()), static_cast<long long>(m.major_faults_total()));
  std::printf("bench_sim: stalls >= 10 ms: %u (machine: waited_for_cpu %u, late_wakeup %u; bench: own_work %u, blocked %u; "
              "unknown %u)%s\n",
              m.stalls(), m.stalls_by(plat::StallCause::kNotScheduled), m.stalls_by(plat::StallCause::kLateWakeup),
              m.stalls_by(plat::StallCause::kOwnWork),
              m.stalls_by(plat::StallCause::kBlocked), m.stalls_by(plat::StallCause::kUnknown),
              runner.sched_accounting() ? "" : " [no /proc/thread-self/schedstat: causes unknown]");
  for (std::size_t i = 0; i < m.worst_count(); ++i) {
    const plat::StallRecord& r = m.worst(i);
    std::uint64_t work = 0;
    for (std::uint64_t v : r.s.stage_us) work += v;
    std::printf("bench_sim: stall at %.3f s: %.1f ms late; wake-up %.1f ms late, work %.1f ms (slowest %s %.1f ms); "
                "kernel: cpu %.1f ms, runnable-waiting %.1f ms, faults %lld/%lld, preempted %lld -> %s\n",
                r.s.t_us * 1e-6, r.s.late_us * 1e-3, r.s.oversleep_us * 1e-3, work * 1e-3, plat::to_string(r.slowest),
                r.s.stage_us[static_cast<int>(r.slowest)] * 1e-3, r.s.cpu_us * 1e-3, r.s.run_delay_us * 1e-3,
                static_cast<long long>(r.s.minor_faults), static_cast<long long>(r.s.major_faults),
                static_cast<long long>(r.s.involuntary_switches), plat::to_string(r.cause));
  }
}

// Who cut the motors, in one line: on an aircraft the motors stop only through the touchdown
// monitor (final descent, or contact already in approach); anything else is a finding.
void print_motor_cut(const Run& r) {
  const plat::HilTelemetry& tm = r.g->telemetry();
  const plat::TouchdownWitness& tw = tm.witness();
  std::printf("bench_sim: motors cut by: %s", plat::to_string(r.cut_path));
  if (tw.fired_seen) {
    std::printf(" (monitor fired in %s at fsw %.3f s, seen %.3f s on the bench clock, %u fired packet(s), motor_cut %s; "
                "newest-packet-per-poll rule would have %s it)",
                tw.mode_at_fire == 0xFF ? "unknown mode" : autonomy::to_string(static_cast<autonomy::Mode>(tw.mode_at_fire)),
                tw.fire_time_us * 1e-6, tw.seen_at_us * 1e-6, tw.fired_packets, tw.motor_cut_seen ? "yes" : "no",
                r.g->newest_rule_saw_fired() ? "seen" : "MISSED");
  }
  std::printf("\n");
  std::printf("bench_sim: telemetry: %llu packets, %u status / %u touchdown sequence gaps, %u datagrams rejected\n",
              static_cast<unsigned long long>(tm.packets()), tm.status_gaps(), tm.touchdown_gaps(), r.g->rejected());
}

// The bench link cut's times (bench clock, s): null with the reason when they do not apply.
std::string json_time_or_null(const char* key, bool have, std::uint64_t t_us, const char* why_not) {
  char buf[256];
  if (have) {
    std::snprintf(buf, sizeof buf, "  \"%s\": %.3f,\n", key, t_us * 1e-6);
  } else {
    std::snprintf(buf, sizeof buf, "  \"%s\": null,\n  \"%s_reason\": \"%s\",\n", key, key, why_not);
  }
  return buf;
}

std::string link_cut_report_fields(const Run& r) {
  std::string out = ",\n";
  out += json_time_or_null("bench_link_cut_s", r.link_ever_cut, r.link_cut_at_us, "no link fault started");
  out += json_time_or_null("bench_link_restored_s", r.link_ever_restored, r.link_restored_at_us,
                           r.link_ever_cut ? "the link stayed cut" : "no link fault started");
  const char* why = !r.link_ever_cut ? "no link fault started"
                    : !r.armed_at_cut ? "the motors were not armed at the cut"
                                      : "the motors were still armed at the end";
  out += json_time_or_null("bench_link_cut_to_motor_cut_s", r.motors_cut_after_cut,
                           r.motors_cut_at_us - r.link_cut_at_us, why);
  char cnt[64];
  std::snprintf(cnt, sizeof cnt, "  \"bench_link_cuts\": %u\n", r.runner->counters().link_cuts);
  out += cnt;
  return out;
}

// The SIL report format (platform/sim/sil) has no field for the cut path: add the bench's own
// keys to the written JSON object (before its closing brace) so the report says which path.
bool add_bench_report_fields(const std::string& path, const Run& r) {
  std::string text;
  if (!read_file(path, text)) return false;
  const std::size_t close = text.rfind('}');
  if (close == std::string::npos) return false;
  const std::size_t last = text.find_last_not_of(" \n", close - 1);
  if (last == std::string::npos) return false;
  const plat::TouchdownWitness& tw = r.g->telemetry().witness();
  char extra[512];
  std::snprintf(extra, sizeof extra,
                ",\n  \"bench_real_time_held\": %s,\n  \"motor_cut_path\": \"%s\",\n  \"touchdown_fired_mode\": \"%s\",\n"
                "  \"touchdown_fired_packets\": %u,\n  \"touchdown_status_gaps\": %u\n",
                r.real_time_held ? "true" : "false", plat::to_string(r.cut_path),
                tw.mode_at_fire == 0xFF ? "none" : autonomy::to_string(static_cast<autonomy::Mode>(tw.mode_at_fire)),
                tw.fired_packets, r.g->telemetry().touchdown_gaps());
  text = text.substr(0, last + 1) + extra + link_cut_report_fields(r) + "}\n";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  return static_cast<bool>(out);
}

// Whether the bench itself kept real time: a run on a machine too loaded for it says so in
// one line (make hil and the kill test read it) instead of passing for a flight failure.
// Thresholds: any pose deadline miss (a bench-made pose gap > pose_deadline_us), or more than
// 10 % of the camera frames not rendered in time.
bool print_realtime_health(const plat::BenchCounters& c, std::uint32_t camera_skipped, std::uint32_t deadline_us) {
  const std::uint32_t frames = c.camera_frames_sent + camera_skipped;
  const double skipped_pct = frames > 0 ? 100.0 * camera_skipped / frames : 0.0;
  std::printf("bench_sim: real time: step overruns %u (max %.1f ms late), pose deadline misses %u (> %.0f ms), "
              "camera deadline misses %u of %u (%.1f %%)\n",
              c.overruns, c.max_late_us * 1e-3, c.pose_deadline_misses, deadline_us * 1e-3, camera_skipped, frames,
              skipped_pct);
  if (c.pose_deadline_misses > 0 || skipped_pct > 10.0) {
    std::printf("bench_sim: REAL TIME NOT HELD: the machine was too loaded for this bench run; "
                "its outcome says little about the flight software\n");
    return false;
  }
  std::printf("bench_sim: real time held\n");
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"quadfsw HIL bench simulator (the world as its own real-time process)"};
  std::string scenario_path, links = "tables/hil/bench.toml", report_path, prep_src, prep_dst;
  bool summary = false;
  long long seed = -1;
  double duration_s = 0;
  int ci_port = 1234, tlm_port = 1235;
  int rt_priority = 0;
  cli.add_option("--scenario", scenario_path, "scenario TOML (tables/scenarios/...)");
  cli.add_option("--links", links, "bench links table (same file as fsw --hil)")->capture_default_str();
  cli.add_option("--report", report_path, "write the run report JSON here");
  cli.add_flag("--summary", summary, "print the run summary");
  cli.add_option("--seed", seed, "override the scenario seed");
  cli.add_option("--duration", duration_s, "override the scenario duration, s");
  cli.add_option("--ci-port", ci_port, "flight software command ingest port")->capture_default_str();
  cli.add_option("--tlm-port", tlm_port, "telemetry output port the bench listens on")->capture_default_str();
  cli.add_option("--rt-priority", rt_priority,
                 "SCHED_FIFO priority of the 1 kHz link/world thread (0 = normal); the camera renderer "
                 "thread stays at normal priority so it cannot starve the links or fsw")
      ->check(CLI::Range(0, 99));
  auto* prep = cli.add_option("--prepare-tables", prep_src, "copy flight tables SRC (with bench settings) to DST")
                   ->expected(1);
  cli.add_option("--tables-out", prep_dst, "with --prepare-tables: destination directory");
  CLI11_PARSE(cli, argc, argv);
  if (*prep) {
    // With --scenario, the scenario's camera/search/mission overrides are applied like SIL.
    sim::Scenario psc;
    if (!scenario_path.empty()) {
      const sim::ScenarioError pe = sim::load_scenario_file(scenario_path, psc);
      if (!pe.ok) {
        std::fprintf(stderr, "bench_sim: scenario %s rejected: %s\n", scenario_path.c_str(), pe.text().c_str());
        return 2;
      }
    }
    return prepare_tables(prep_src, prep_dst.empty() ? "build/hil/tables" : prep_dst,
                          scenario_path.empty() ? nullptr : &psc);
  }
  if (scenario_path.empty()) {
    std::fprintf(stderr, "bench_sim: --scenario FILE is required\n");
    return 2;
  }
  sim::Scenario sc;
  const sim::ScenarioError se = sim::load_scenario_file(scenario_path, sc);
  if (!se.ok) {
    std::fprintf(stderr, "bench_sim: scenario %s rejected: %s\n", scenario_path.c_str(), se.text().c_str());
    return 2;
  }
  if (seed >= 0) sc.seed = static_cast<std::uint64_t>(seed);
  if (duration_s > 0) sc.duration_s = duration_s;
  plat::DriverConfig dc;
  std::string err;
  if (!plat::load_driver_config(links.c_str(), dc, err)) {
    std::fprintf(stderr, "bench_sim: links table rejected: %s\n", err.c_str());
    return 2;
  }
  plat::SimBenchWorld world;
  if (!world.init(sc, &err)) {
    std::fprintf(stderr, "bench_sim: world init failed: %s\n", err.c_str());
    return 2;
  }
  if (world.camera() != nullptr && (world.camera()->width() != dc.camera_width || world.camera()->height() != dc.camera_height)) {
    std::fprintf(stderr, "bench_sim: scenario camera %ux%u but links table says %ux%u\n", world.camera()->width(),
                 world.camera()->height(), dc.camera_width, dc.camera_height);
    return 2;
  }
  // After world.init: the renderer thread already exists and keeps the normal policy; only
  // this (the stepping) thread goes real time.
  if (rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = rt_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    std::printf("bench_sim: link/world thread SCHED_FIFO %d %s\n", rt_priority,
                rc == 0 ? "set" : "REFUSED (normal priority: real time not guaranteed)");
  }
  plat::BenchLinkConfig lc;
  lc.fsw_pose = plat::Endpoint::loopback(dc.pose_port);
  lc.fsw_can = plat::Endpoint::loopback(dc.can_fsw_port);
  lc.bench_can_port = dc.can_bench_port;
  lc.socketcan = dc.can_socketcan;
  lc.can_interface = dc.can_interface;
  lc.fsw_camera = plat::Endpoint::loopback(dc.camera_port);
  lc.max_duration_us = static_cast<std::uint64_t>(sc.duration_s * 1e6);
  plat::BenchRunner runner(world, lc);
  if (!runner.open()) {
    std::fprintf(stderr, "bench_sim: cannot open the bench links (%s; ports in use?)\n",
                 dc.can_socketcan ? ("SocketCAN " + dc.can_interface).c_str() : "UDP");
    return 2;
  }
  plat::HilGround ground;
  plat::HilGroundConfig gc;
  gc.ci = plat::Endpoint::loopback(static_cast<std::uint16_t>(ci_port));
  gc.tlm_port = static_cast<std::uint16_t>(tlm_port);
  if (!ground.open(gc)) {
    std::fprintf(stderr, "bench_sim: cannot bind telemetry port %d\n", tlm_port);
    return 2;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  sil::SilReport rep;
  rep.scenario = sc.name;
  rep.seed = sc.seed;
  rep.telemetry_sha256_reason = "HIL bench: real-time telemetry is not repeatable, so it is not hashed";
  rep.raw_waypoints_reason = "HIL bench: waypoints are counted, not recorded";
  rep.trajectory.reserve(static_cast<std::size_t>(sc.duration_s * 10) + 16);
  rep.phases.reserve(256);
  Run run;
  run.w = &world;
  run.g = &ground;
  run.rep = &rep;
  run.duration_us = lc.max_duration_us;
  run.runner = &runner;
  if (sc.mission.kind == sim::MissionKind::kIngress) {
    run.watch.set_target_opening(world.world().opening_truth(), sc.vehicle.body_radius_m);
  }
  const auto wall0 = std::chrono::steady_clock::now();
  std::printf("bench_sim: %s (seed %llu), real time, links %s\n", sc.name.c_str(),
              static_cast<unsigned long long>(sc.seed), links.c_str());
  std::fflush(stdout);
  runner.run(&g_stop, &after_step, &run);
  (void)ground.poll();
  rep.sim_time_s = world.world().now_us() * 1e-6;
  rep.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  classify(run, sc);
  const plat::BenchCounters& c = runner.counters();
  std::printf("bench_sim: %llu steps, %u overruns, pose %u, IMU frames %u, camera frames %u, ATT_CMD %u, arm %u, kill %u\n",
              static_cast<unsigned long long>(c.steps), c.overruns, c.pose_sent, c.imu_frames_sent,
              c.camera_frames_sent, c.att_cmds, c.arms, c.kills);
  std::printf("bench_sim: camera renders skipped (renderer behind): %u, link send errors %u\n",
              world.camera_frames_skipped(), c.send_errors);
  if (c.link_cuts > 0) {
    std::printf("bench_sim: link cuts %u, restores %u; withheld at the link (the world's faulted devices drop pose and IMU first): pose %u, IMU samples %u, camera frames %u\n",
                c.link_cuts, c.link_restores, c.pose_withheld, c.imu_samples_withheld, c.camera_frames_withheld);
  }
  run.real_time_held = print_realtime_health(c, world.camera_frames_skipped(), lc.pose_deadline_us);
  print_stalls(runner);
  plat::print_threads("bench_sim: thread:");
  print_motor_cut(run);
  if (!report_path.empty() &&
      (!sil::write_report_json(rep, report_path, true) || !add_bench_report_fields(report_path, run))) {
    std::fprintf(stderr, "bench_sim: cannot write %s\n", report_path.c_str());
    return 1;
  }
  if (summary) sil::print_summary(rep);
  return 0;
}

#include "sil_runner.hpp"

#include <dirent.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "app_registry.hpp"
#include "apps/autonomy/autonomy_app.hpp"
#include "msg/autonomy_msgs.hpp"
#include "apps/autonomy/mission_types.hpp"
#include "msg/control_msgs.hpp"
#include "msg/pose_msgs.hpp"
#include "msg/touchdown_msgs.hpp"
#include "msg/vision_msgs.hpp"
#include "apps/vision/vision_result.hpp"
#include "sil_devices.hpp"
#include "sil_tables.hpp"
#include "telemetry_recorder.hpp"
#include "world.hpp"

namespace sil {

namespace {

// ---- tables: a per-run copy of the flight tables with the scenario's overrides ----
// (read_file, set_key, the camera/autonomy/vision overrides: sil_tables.hpp, shared with
// the HIL bench's bench_sim --prepare-tables)

// Disables [[app]] entries by name in a start-up table (SIL has no UDP ground link).
void disable_apps(std::string& toml, const char* const* names, std::size_t n) {
  std::istringstream in(toml);
  std::ostringstream out;
  std::string line;
  bool in_excluded = false;
  while (std::getline(in, line)) {
    if (line.rfind("[[app]]", 0) == 0 || line.rfind("[", 0) == 0) in_excluded = false;
    const std::size_t np = line.find("name");
    if (np != std::string::npos && line.find('=') != std::string::npos) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::string quoted = std::string("\"") + names[i] + "\"";
        if (line.find(quoted) != std::string::npos) in_excluded = true;
      }
    }
    if (in_excluded && line.find("enabled") != std::string::npos && line.find('=') != std::string::npos) {
      out << "enabled = false  # disabled by the SIL runner\n";
      continue;
    }
    out << line << "\n";
  }
  toml = out.str();
}

bool make_run_tables(const std::string& src, const sim::Scenario& sc, const SilOptions& opt, std::string& dir_out,
                     std::string* err) {
  char tmpl[] = "/tmp/quadfsw-sil-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    *err = "mkdtemp failed";
    return false;
  }
  dir_out = tmpl;
  DIR* d = opendir(src.c_str());
  if (d == nullptr) {
    *err = "cannot open tables dir " + src;
    return false;
  }
  bool ok = true;
  for (dirent* e = readdir(d); e != nullptr; e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() < 6 || name.compare(name.size() - 5, 5, ".toml") != 0) continue;
    std::string text;
    if (!read_file(src + "/" + name, text)) {
      ok = false;
      continue;
    }
    if (name == "startup.toml") {
      // Lockstep runs flat out with no ground in the loop; a --realtime run keeps ci and to so
      // the ground tool can drive it. The logger stays off: its disk writes are not simulated.
      static const char* const kNoSil[] = {"logger", "ci", "to"};
      disable_apps(text, kNoSil, opt.realtime ? 1 : 3);
    }
    (void)apply_scenario_overrides(name, text, sc);
    if (name == "autonomy.toml") {
      for (const auto& kv : opt.autonomy_overrides) set_key(text, kv.first, kv.second);
    }
    if (name == "vision.toml") {
      for (const auto& kv : opt.vision_overrides) set_key(text, kv.first, kv.second);
    }
    ok = write_file(dir_out + "/" + name, text) && ok;
  }
  closedir(d);
  if (!ok) *err = "copying tables failed";
  return ok;
}

void remove_run_tables(const std::string& dir) {
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return;
  for (dirent* e = readdir(d); e != nullptr; e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    (void)unlink((dir + "/" + e->d_name).c_str());
  }
  closedir(d);
  (void)rmdir(dir.c_str());
}

// ---- the run ----

class WorldHook final : public fsw::LockstepWorld {
 public:
  explicit WorldHook(sim::World& w) : w_(w) {}
  void advance_to(std::uint64_t t_us) override { w_.advance_to(t_us); }

 private:
  sim::World& w_;
};

struct RunState {
  const SilOptions* opt = nullptr;
  sim::World* world = nullptr;
  fsw::Executive* exec = nullptr;
  TelemetryRecorder* rec = nullptr;
  SilReport* rep = nullptr;
  std::chrono::steady_clock::time_point wall0;
  std::chrono::steady_clock::time_point run_wall0;  // run_scenario entry (speed diagnostics)
  double run_cpu0_s = 0;
  // Latest decoded telemetry.
  autonomy::AutonomyStatusPkt aut{};
  bool have_aut = false;
  int last_mode = -1;
  std::uint64_t mode_since_us = 0;
  bool td_fired = false;
  std::uint32_t last_wp_n = 0;
  // Script and end.
  bool takeoff_sent = false, start_sent = false, vision_mode_sent = false;
  bool ingress = false;
  bool ended = false;
  std::uint64_t end_at_us = 0;
  std::uint64_t next_trace_us = 0;
  FlightWatch watch;  // truth along the run, for the scoring
  std::string tables_dir;  // the run's own copy of the tables
};

// Start-up builds the scenario's textures through OpenCV: a dozen temporary float images of
// 4-37 MB each. glibc serves blocks that large with fresh mmap()s and trims the heap top on
// free, so every one of them is faulted in page by page again, which on this virtual machine
// was half of the start-up time (landing_a: 0.9 s -> 0.5 s wall). Keeping freed memory in the
// process (blocks up to 32 MB from the heap, no trimming) lets the next image reuse pages that
// are already mapped. The heap is then grown once by a large pad and that range advised for
// transparent huge pages (this machine's THP mode is "madvise"), so first touches fault 2 MB
// at a time instead of 4 KB (27k -> about 6k faults for landing_a's start-up). Simulation
// processes only (fsw --scenario, campaign, benchmarks); the flight build never links this
// file. Results do not depend on where memory comes from; every step is best effort.
void keep_freed_memory_mapped() {
  static const bool done = [] {
    constexpr std::size_t kPad = 512u * 1024u * 1024u;    // virtual: pages are touched lazily
    constexpr std::size_t kProbe = 24u * 1024u * 1024u;  // under the mmap threshold: from the heap
    bool ok = mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024) == 1;
    ok = mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024) == 1 && ok;
    ok = mallopt(M_TOP_PAD, static_cast<int>(kPad)) == 1 && ok;
    void* probe = std::malloc(kProbe);  // grows the heap by kProbe + kPad unless its top is free
    if (probe != nullptr) {
      const std::uintptr_t page = 4096u;
      const std::uintptr_t lo = (reinterpret_cast<std::uintptr_t>(probe) + page - 1) & ~(page - 1);
      const std::uintptr_t hi = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(page - 1);
      if (hi > lo) ok = madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE) == 0 && ok;
      std::free(probe);
    }
    return ok;
  }();
  (void)done;  // a refused setting only costs speed
}

// Process CPU time, all threads (the renderer's helper included), s; 0 if unavailable.
double process_cpu_s() {
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0.0;
  return ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
}

void send_cmd(fsw::SoftwareBus& sb, std::uint8_t fc) {
  autonomy::AutonomyNoArgCmd c{};
  fsw::init_cmd(c, autonomy::kAutonomyCmdMid, fc);
  (void)sb.publish(&c, sizeof c);
}

// A table_activation fault ([[faults]]): a changed copy of the run's control table (ki_xy
// doubled) or autonomy table (detection timeout 60 s) is loaded and activated through the
// executive's table service, as the ground's EXEC.TABLE_LOAD and TABLE_ACTIVATE would; what
// happens then is the owning app's activation policy (docs/safety.md).
void serve_table_fault(RunState& rs) {
  const sim::FaultSpec* f = rs.world->faults().table_activation_due();
  if (f == nullptr) return;
  const std::string table = f->table;
  rs.world->mark_table_activation_served();
  std::string text;
  if (!read_file(rs.tables_dir + "/" + table + ".toml", text)) {
    std::fprintf(stderr, "sil: table_activation: cannot read the run's %s.toml\n", table.c_str());
    return;
  }
  if (table == "control") set_key(text, "ki_xy", "1.2");
  else set_key(text, "detection_timeout_s", "60.0");
  const std::string file = table + "_changed.toml";
  {
    std::ofstream out(rs.tables_dir + "/" + file, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) {
      std::fprintf(stderr, "sil: table_activation: cannot write %s\n", file.c_str());
      return;
    }
  }
  fsw::SoftwareBus& sb = rs.exec->sb();
  fsw::ExecTableFileCmd load{};
  fsw::init_cmd(load, fsw::kExecCmdMid, fsw::kExecFcTableLoad);
  std::snprintf(load.table, sizeof load.table, "%s", table.c_str());
  std::snprintf(load.file, sizeof load.file, "%s", file.c_str());
  fsw::set_checksum(&load, sizeof load);
  (void)sb.publish(&load, sizeof load);
  fsw::ExecTableCmd act{};
  fsw::init_cmd(act, fsw::kExecCmdMid, fsw::kExecFcTableActivate);
  std::snprintf(act.table, sizeof act.table, "%s", table.c_str());
  fsw::set_checksum(&act, sizeof act);
  (void)sb.publish(&act, sizeof act);
}

// Counts one VISION.WAYPOINT by its reject reason (the report's waypoint_reasons).
void count_reason(SilReport& rep, const std::uint8_t* pkt) {
  vision::WaypointPkt wp;
  std::memcpy(&wp, pkt, sizeof wp);
  const char* name = wp.reject_reason < vision::kRejectCount
                         ? vision::to_string(static_cast<vision::Reject>(wp.reject_reason))
                         : "unknown";
  for (auto& r : rep.waypoint_reasons) {
    if (r.first == name) { ++r.second; return; }
  }
  rep.waypoint_reasons.emplace_back(name, 1u);
}

void on_packet(void* user, const std::uint8_t* pkt, std::size_t len) {
  RunState& rs = *static_cast<RunState*>(user);
  const fsw::MsgId mid = fsw::get_msg_id(pkt);
  const double t_s = rs.world->now_us() * 1e-6;
  if (mid == autonomy::kAutonomyStatusMid && len == sizeof(autonomy::AutonomyStatusPkt)) {
    std::memcpy(&rs.aut, pkt, sizeof rs.aut);
    rs.have_aut = true;
    if (rs.aut.mode != rs.last_mode) {
      rs.last_mode = rs.aut.mode;
      rs.mode_since_us = rs.world->now_us();
      PhaseMark pm;
      pm.t_s = t_s;
      pm.mode = autonomy::to_string(static_cast<autonomy::Mode>(rs.aut.mode));
      pm.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - rs.run_wall0).count();
      pm.cpu_s = process_cpu_s() - rs.run_cpu0_s;
      rs.rep->phases.push_back(pm);
      rs.world->note_phase(pm.mode.c_str());  // [[faults]] triggered by a phase start now
    }
    if (rs.aut.waypoints != rs.last_wp_n && rs.opt->keep_traces) {
      rs.last_wp_n = rs.aut.waypoints;
      EstimateMark e;
      e.t_s = t_s;
      for (int i = 0; i < 3; ++i) e.mean_m[i] = rs.aut.estimate_m[i];
      e.n = rs.aut.waypoints;
      e.width_m = rs.aut.width_m;
      rs.rep->estimates.push_back(e);
    }
  } else if (mid == touchdown::kTouchdownStatusMid && len == sizeof(touchdown::TouchdownStatusPkt)) {
    touchdown::TouchdownStatusPkt t;
    std::memcpy(&t, pkt, sizeof t);
    if (t.fired && !rs.td_fired) rs.watch.on_touchdown_fired(rs.world->first_touchdown_us(), t.fire_time_us);
    rs.td_fired = t.fired != 0;
  } else if (mid == autonomy::vision_waypoint_mid()) {
    autonomy::VisionWaypoint w;
    ++rs.rep->waypoints_received;
    if (len == sizeof(vision::WaypointPkt)) count_reason(*rs.rep, pkt);
    if (rs.opt->keep_traces && autonomy::decode_vision_waypoint(pkt, len, w) && w.valid) {
      WaypointMark m;
      m.t_s = t_s;
      for (int i = 0; i < 3; ++i) m.p_m[i] = w.position_m[i];
      m.width_m = w.width_m;
      m.height_m = w.height_m;
      m.frame_t_s = static_cast<double>(w.time_us) * 1e-6;
      m.ref_t_s = static_cast<double>(w.ref_time_us) * 1e-6;
      if (len == sizeof(vision::WaypointPkt)) {
        vision::WaypointPkt wp;
        std::memcpy(&wp, pkt, sizeof wp);
        m.baseline_m = wp.baseline_m;
      }
      rs.rep->raw_waypoints.push_back(m);
    }
  }
}

bool after_frame(void* user) {
  RunState& rs = *static_cast<RunState*>(user);
  sim::World& w = *rs.world;
  const std::uint64_t now = w.now_us();
  rs.rec->drain(&on_packet, &rs, now);
  const sim::VehicleState& v = w.truth();
  rs.watch.on_step(now, w.armed(), v.p_w, v.q_wb);
  if (rs.opt->keep_traces && now >= rs.next_trace_us) {
    TracePoint p;
    p.t_s = now * 1e-6;
    for (int i = 0; i < 3; ++i) p.truth_m[i] = v.p_w[i];
    rs.rep->trajectory.push_back(p);
    rs.next_trace_us = now + 100000;
  }
  // Operator script: takeoff, then "start" once the takeoff hold is reached.
  fsw::SoftwareBus& sb = rs.exec->sb();
  if (!rs.vision_mode_sent && now >= 500000) {
    // The operator puts vision in the mission's mode (the forward camera looks for openings).
    vision::SetModeCmd c{};
    fsw::init_packet(&c, vision::kCmdMid, sizeof c);
    fsw::set_function_code(&c, vision::kFcSetMode);
    c.mode = rs.ingress ? vision::kModeIngress : vision::kModeLanding;
    fsw::set_checksum(&c, sizeof c);
    (void)sb.publish(&c, sizeof c);
    rs.vision_mode_sent = true;
  }
  if (!rs.takeoff_sent && now >= static_cast<std::uint64_t>(rs.opt->takeoff_at_s * 1e6)) {
    send_cmd(sb, autonomy::kFcTakeoff);
    rs.takeoff_sent = true;
  }
  if (rs.takeoff_sent && !rs.start_sent && rs.have_aut &&
      static_cast<autonomy::Mode>(rs.aut.mode) == autonomy::Mode::kHold &&
      now - rs.mode_since_us >= static_cast<std::uint64_t>(rs.opt->start_delay_s * 1e6)) {
    send_cmd(sb, rs.opt->script == SilOptions::Script::kLandHere ? autonomy::kFcLandHere : autonomy::kFcStart);
    rs.start_sent = true;
  }
  serve_table_fault(rs);
  // End: motors off after landing, a terminal hold, or a crash; then settle.
  if (!rs.ended && rs.have_aut) {
    if (mission_over(rs.aut, rs.start_sent, rs.watch)) {
      rs.ended = true;
      rs.end_at_us = now + static_cast<std::uint64_t>(rs.opt->settle_after_end_s * 1e6);
    }
  }
  if (rs.opt->realtime) {
    const auto due = rs.wall0 + std::chrono::microseconds(now);
    std::this_thread::sleep_until(due);
  }
  return rs.ended && now >= rs.end_at_us;
}

// Detection start to refinement start (the first waypoint), from the phase record.
Measured detection_time(const std::vector<PhaseMark>& phases) {
  for (std::size_t i = 0; i + 1 < phases.size(); ++i) {
    if (phases[i].mode != "detection") continue;
    if (phases[i + 1].mode == "refinement") return Measured::of(phases[i + 1].t_s - phases[i].t_s);
    return Measured::none("detection ended without a waypoint");
  }
  return Measured::none("no detection phase");
}

// The run's score from what the world and the last AUTONOMY.STATUS show at the end.
void classify(RunState& rs, const sim::Scenario& sc) {
  SilReport& r = *rs.rep;
  sim::World& w = *rs.world;
  const autonomy::AutonomyStatusPkt& s = rs.aut;
  const RunEnd end = end_of_run(w, sc, rs.have_aut ? &s : nullptr);
  static_cast<RunScore&>(r) = score_run(rs.watch, end);
  r.detection_time_s = detection_time(r.phases);
  r.autonomy_outcome = autonomy::to_string(end.autonomy_outcome);
  r.waypoints = s.waypoints;
}

}  // namespace

int run_scenario(const sim::Scenario& sc, const SilOptions& opt, SilReport& out) {
  out = SilReport{};
  out.scenario = sc.name;
  out.seed = sc.seed;
  out.mission = sc.mission.kind == sim::MissionKind::kIngress ? "ingress" : "landing";
  keep_freed_memory_mapped();
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0_s = process_cpu_s();
  out.start_monotonic_s = std::chrono::duration<double>(wall0.time_since_epoch()).count();

  sim::World world;
  std::string err;
  if (!world.init(sc, &err, true)) {
    std::fprintf(stderr, "sil: world init failed: %s\n", err.c_str());
    return 2;
  }
  std::string tables;
  if (!make_run_tables(opt.tables_dir, sc, opt, tables, &err)) {
    std::fprintf(stderr, "sil: %s\n", err.c_str());
    remove_run_tables(tables);
    return 2;
  }
  SimDevices devs(world);
  WorldHook hook(world);
  fsw::AppRegistry registry;
  register_all_apps(registry);
  fsw::ExecOptions eo;
  eo.tables_dir = tables.c_str();
  eo.lockstep = true;
  eo.events.console = !opt.quiet;
  int rc = 0;
  {
    fsw::Executive exec(registry, eo);
    exec.set_devices(devs.device_set());
    exec.set_world(&hook);
    if (exec.start() != fsw::Status::kOk) {
      std::fprintf(stderr, "sil: flight software start-up failed\n");
      remove_run_tables(tables);
      return 2;
    }
    // The flight executive flies on with the apps that started (and says so in EXEC.HK); a
    // simulated mission without one of them would only end in a misleading timeout.
    if (exec.apps_failed() > 0) {
      for (std::size_t i = 0; i < exec.apps_failed(); ++i) {
        std::fprintf(stderr, "sil: app '%s' did not start (see its ERROR event: a table it refused, a missing device)\n",
                     exec.failed_app_name(i));
      }
      std::fprintf(stderr, "sil: %zu app(s) failed to start; the scenario is not flown\n", exec.apps_failed());
      exec.shutdown();
      remove_run_tables(tables);
      return 2;
    }
    TelemetryRecorder rec;
    const fsw::MsgId mids[] = {fsw::kEventMid,
                               pose::kPoseStateMid,
                               pose::kPoseHkMid,
                               pose::kPoseNavMid,  // onboard sources only
                               autonomy::kAutonomyStatusMid,
                               autonomy::kAutonomyHkMid,
                               control::kControlOutputMid,
                               control::kControlHkMid,
                               touchdown::kTouchdownStatusMid,
                               touchdown::kTouchdownHkMid,
                               autonomy::vision_waypoint_mid()};
    if (!rec.attach(exec.sb(), mids, sizeof mids / sizeof mids[0], 64)) {
      std::fprintf(stderr, "sil: telemetry recorder could not subscribe\n");
      rc = 2;
    }
    if (!opt.record_path.empty() && !rec.open_file(opt.record_path.c_str())) {
      std::fprintf(stderr, "sil: cannot write %s\n", opt.record_path.c_str());
    }
    RunState rs;
    rs.opt = &opt;
    rs.tables_dir = tables;
    rs.world = &world;
    rs.exec = &exec;
    rs.rec = &rec;
    rs.rep = &out;
    rs.ingress = sc.mission.kind == sim::MissionKind::kIngress;
    if (rs.ingress) rs.watch.set_target_opening(world.opening_truth(), sc.vehicle.body_radius_m);
    rs.wall0 = std::chrono::steady_clock::now();
    rs.run_wall0 = wall0;
    rs.run_cpu0_s = cpu0_s;
    out.startup_wall_s = std::chrono::duration<double>(rs.wall0 - wall0).count();
    if (rc == 0) {
      exec.run_lockstep(static_cast<std::uint64_t>(sc.duration_s * 1e6), &after_frame, &rs);
      rec.drain(&on_packet, &rs, world.now_us());
    }
    exec.shutdown();
    char hex[65];
    rec.finish(hex);
    out.telemetry_sha256 = hex;
    out.telemetry_packets = rec.packets();
    out.telemetry_drops = rec.pipe_drops(exec.sb());
    out.sim_time_s = world.now_us() * 1e-6;
    classify(rs, sc);
    out.safety.faults_triggered = world.faults().record().triggered;
    if (out.safety.faults_triggered > 0) out.safety.first_fault_s = world.faults().record().first_start_us * 1e-6;
    out.safety.armed_cuts = world.armed_cuts();
    out.safety.max_cut_clearance_m = world.max_cut_clearance_m();
    out.safety.armed_at_end = world.armed();
    out.safety.final_mode = rs.have_aut ? rs.aut.mode : -1;
    out.safety.pose_valid_at_end = rs.have_aut && (rs.aut.flags & autonomy::kStPoseValid) != 0;
  }
  remove_run_tables(tables);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.cpu_time_s = process_cpu_s() - cpu0_s;
  return rc;
}

}  // namespace sil

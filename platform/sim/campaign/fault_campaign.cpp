#include "fault_campaign.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "apps/control/control_table.hpp"
#include "apps/autonomy/mission_types.hpp"
#include "campaign_runs.hpp"
#include "faults.hpp"
#include "fsw/table.hpp"
#include "scenario.hpp"
#include "sil_report.hpp"
#include "sil_runner.hpp"

namespace campaign {

namespace {

// The phases a fault is injected at: "idle" is a time trigger before the operator's TAKEOFF
// (the pre-flight gates); the rest trigger on autonomy's first entry into the phase.
struct Phase {
  const char* name;
  bool ingress;  // flown on the ingress scenario (its own phases)
};
constexpr Phase kPhases[] = {
    {"idle", false},       {"takeoff", false},  {"hold", false},          {"detection", false},
    {"refinement", false}, {"approach", false}, {"final_descent", false}, {"ingress_align", true},
    {"ingress_transit", true},
};
constexpr std::size_t kPhaseCount = sizeof kPhases / sizeof kPhases[0];
constexpr double kIdleFaultAtS = 0.5;  // the SIL operator script sends TAKEOFF at 1.0 s
constexpr double kCutAboveM = 0.3;     // a cut with the feet higher than this is a fall

// Terminal safe states (docs/safety.md).
constexpr const char* kGround = "on_ground";   // never took off (a pre-flight gate refused)
constexpr const char* kDisarmed = "disarmed";  // landed or cut: motors off
constexpr const char* kHolding = "holding";    // armed, holding with a valid pose
constexpr const char* kNone = "not_terminal";

sim::FaultKind kind_of(std::size_t k) { return static_cast<sim::FaultKind>(k); }

// Transient faults: shorter than autonomy's pose-loss timeout for the pose and IMU links,
// a few seconds for the rest.
double transient_s(sim::FaultKind k) {
  switch (k) {
    case sim::FaultKind::kPoseLoss:
    case sim::FaultKind::kImuLoss:
    case sim::FaultKind::kLinkLoss: return 0.2;
    default: return 3.0;
  }
}

// The documented terminal state of a fault that lasts for ever once airborne: a cut when
// nothing can steer (no pose, no inner loop); else the mission's own end or a hold.
// The inner loop refusing commands longer than control's sink_error_cut_cycles is cut
// whether or not it would have come back (its transient lasts 3 s).
bool must_disarm(sim::FaultKind k, bool permanent, const char* phase) {
  if (std::string(phase) == "idle") return false;
  if (k == sim::FaultKind::kAttitudeLinkLoss) return true;
  return permanent && (k == sim::FaultKind::kPoseLoss || k == sim::FaultKind::kLinkLoss);
}

struct Bounds {
  double rate_mps = 0.5, margin_s = 2.0, entry_fraction = 0.92, gravity_mps2 = 9.80665;
  double pose_timeout_s = 0.1, sink_cut_s = 0.2;
};

bool read_bounds(const std::string& tables, Bounds& b) {
  fsw::Table t(control::kControlTableSchema);
  const std::string path = tables + "/control.toml";
  if (t.load(path.c_str()) != fsw::TableStatus::kOk || !t.activate()) {
    std::fprintf(stderr, "campaign: %s: %s\n", path.c_str(), t.last_error());
    return false;
  }
  control::ControlParams p;
  if (!control::read_params(t.active(), p)) return false;
  b.rate_mps = p.blind_descent_rate_mps;
  b.margin_s = p.blind_margin_s;
  b.entry_fraction = p.blind_hover_fraction;
  b.gravity_mps2 = p.gravity_mps2;
  b.pose_timeout_s = static_cast<double>(p.pose_timeout_us) * 1e-6;
  b.sink_cut_s = p.sink_error_cut_cycles * 0.01;  // control runs at 100 Hz
  return true;
}

struct Run {
  int index = 0;
  std::size_t kind = 0, phase = 0;
  bool permanent = true;
  sim::Scenario sc;
};

struct Verdict {
  bool triggered = false;
  double fault_s = 0;
  std::string terminal = kNone;
  double t_terminal_s = 0;  // fault start -> terminal state
  double bound_s = 0;
  bool expected_state = false;
  bool within = false;
  bool armed_end = false;  // armed at the end and not holding with a valid pose
  double max_cut_clearance_m = NAN;
  bool cut_above = false;
  std::string outcome, autonomy;
};

bool build(Run& r, const std::string& tables, std::uint64_t seed) {
  const Phase& ph = kPhases[r.phase];
  static const char* kLand[3] = {"landing_a", "landing_b", "landing_c"};
  const int rep = r.index / static_cast<int>(sim::kFaultKinds * kPhaseCount);
  const std::string base = ph.ingress ? "ingress_60cm" : kLand[rep % 3];
  const sim::ScenarioError e = sim::load_scenario_file(tables + "/scenarios/" + base + ".toml", r.sc);
  if (!e.ok) {
    std::fprintf(stderr, "campaign: %s: %s\n", base.c_str(), e.text().c_str());
    return false;
  }
  r.sc.seed = seed * 1000ull + static_cast<std::uint64_t>(r.index);
  r.permanent = rep % 2 == 0;
  sim::FaultSpec f;
  f.kind = kind_of(r.kind);
  if (std::string(ph.name) == "idle") f.at_s = kIdleFaultAtS;
  else f.at_phase = ph.name;
  f.duration_s = r.permanent ? 0.0 : transient_s(f.kind);
  // table_activation: the control table (taken bumplessly in flight) on even repetitions,
  // the autonomy table (refused in flight) on odd ones.
  if (f.kind == sim::FaultKind::kTableActivation) f.table = rep % 2 == 0 ? "control" : "autonomy";
  r.sc.faults = {f};
  r.sc.name = std::string(sim::to_string(f.kind)) + "_" + ph.name + (r.permanent ? "_perm" : "_trans") + "_run" +
              std::to_string(r.index);
  const sim::ScenarioError v = sim::validate_scenario(r.sc);
  if (!v.ok) std::fprintf(stderr, "campaign: %s: %s\n", r.sc.name.c_str(), v.text().c_str());
  return v.ok;
}

// Truth height (centre of mass above its start) and vertical speed at t_s, from the 10 Hz trace.
void height_at(const sil::SilReport& rep, double t_s, double& h_m, double& vz_mps) {
  h_m = 0;
  vz_mps = 0;
  if (rep.trajectory.empty()) return;
  const double z0 = rep.trajectory.front().truth_m[2];
  std::size_t i = 0;
  while (i + 1 < rep.trajectory.size() && rep.trajectory[i + 1].t_s <= t_s) ++i;
  h_m = rep.trajectory[i].truth_m[2] - z0;
  if (i >= 2) vz_mps = (rep.trajectory[i].truth_m[2] - rep.trajectory[i - 2].truth_m[2]) / (rep.trajectory[i].t_s - rep.trajectory[i - 2].t_s);
}

Verdict judge(const Run& r, const sil::SilReport& rep, const Bounds& b) {
  Verdict v;
  const sil::SafetyRecord& s = rep.safety;
  v.triggered = s.faults_triggered > 0;
  v.fault_s = s.first_fault_s;
  v.armed_end = false;
  v.max_cut_clearance_m = s.max_cut_clearance_m;
  v.outcome = rep.outcome;
  v.autonomy = rep.autonomy_outcome;
  const bool was_armed = rep.motor_cut_s.ok() || rep.motor_cut_s.reason != sil::why::kNeverArmed;
  const auto mode = static_cast<autonomy::Mode>(s.final_mode);
  if (!s.armed_at_end && !was_armed) {
    v.terminal = kGround;
  } else if (!s.armed_at_end) {
    v.terminal = kDisarmed;
    v.t_terminal_s = rep.motor_cut_s.ok() ? rep.motor_cut_s.value - v.fault_s : 0.0;
  } else if ((mode == autonomy::Mode::kHold || mode == autonomy::Mode::kIngressDone) && s.pose_valid_at_end) {
    v.terminal = kHolding;
    const double entered_s = rep.phases.empty() ? 0.0 : rep.phases.back().t_s;
    v.t_terminal_s = entered_s > v.fault_s ? entered_s - v.fault_s : 0.0;
  }
  // A vehicle holding with a valid pose is in a safe state (and armed by definition); any
  // other armed end is not.
  v.armed_end = s.armed_at_end && v.terminal != kHolding;
  // The bound: control's blind descent where nothing steers, else the run's remaining time
  // (the mission's own phase timeouts end it; docs/safety.md).
  const sim::FaultKind k = kind_of(r.kind);
  const bool disarm = must_disarm(k, r.permanent, kPhases[r.phase].name);
  if (disarm && k == sim::FaultKind::kAttitudeLinkLoss) {
    v.bound_s = b.sink_cut_s + 0.05;
  } else if (disarm) {
    double h_m = 0, vz_mps = 0;
    height_at(rep, v.fault_s, h_m, vz_mps);
    const double entry_s = (b.rate_mps + std::fabs(vz_mps) + 0.5) / (b.gravity_mps2 * (1.0 - b.entry_fraction));
    v.bound_s = b.pose_timeout_s + std::fmax(0.0, h_m) / b.rate_mps + entry_s + b.margin_s;
  } else {
    v.bound_s = r.sc.duration_s - v.fault_s;
  }
  if (disarm) v.expected_state = v.terminal == kDisarmed;
  else v.expected_state = v.terminal == kGround || v.terminal == kDisarmed || v.terminal == kHolding;
  v.within = v.t_terminal_s <= v.bound_s + 1e-9;
  v.cut_above = std::isfinite(v.max_cut_clearance_m) && v.max_cut_clearance_m > kCutAboveM;
  return v;
}

void write_verdict(const Verdict& v, const std::string& path) {
  std::ofstream f(path);
  f.precision(9);
  f << v.triggered << ' ' << v.fault_s << ' ' << v.terminal << ' ' << v.t_terminal_s << ' ' << v.bound_s << ' '
    << v.expected_state << ' ' << v.within << ' ' << v.armed_end << ' '
    << (std::isfinite(v.max_cut_clearance_m) ? v.max_cut_clearance_m : -99.0) << ' ' << v.cut_above << ' ' << v.outcome
    << ' ' << v.autonomy << "\n";
}

bool read_verdict(const std::string& path, Verdict& v) {
  std::ifstream f(path);
  double clear = 0;
  if (!(f >> v.triggered >> v.fault_s >> v.terminal >> v.t_terminal_s >> v.bound_s >> v.expected_state >> v.within >>
        v.armed_end >> clear >> v.cut_above >> v.outcome >> v.autonomy)) {
    return false;
  }
  v.max_cut_clearance_m = clear == -99.0 ? NAN : clear;
  return true;
}

struct Cell {
  int runs = 0, triggered = 0, pass = 0, armed_end = 0, cuts_above = 0;
  double worst_t_s = 0;
  std::map<std::string, int> terminals;
};

}  // namespace

int run_fault_campaign(const FaultCampaignOptions& o) {
  Bounds b;
  if (!read_bounds(o.tables, b)) return 2;
  if (std::system(("mkdir -p '" + o.out + "/faults'").c_str()) != 0) return 2;
  std::vector<Run> runs(static_cast<std::size_t>(o.runs));
  const std::size_t cells = sim::kFaultKinds * kPhaseCount;
  for (int i = 0; i < o.runs; ++i) {
    Run& r = runs[static_cast<std::size_t>(i)];
    r.index = i;
    r.kind = static_cast<std::size_t>(i) % cells / kPhaseCount;
    r.phase = static_cast<std::size_t>(i) % kPhaseCount;
    if (!build(r, o.tables, o.seed)) return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Verdict> verdicts(runs.size());
  std::vector<bool> ok(runs.size(), false);
  std::size_t done = 0;
  auto fly = [&](std::size_t k) {
    sil::SilOptions opt;
    opt.tables_dir = o.tables;
    opt.quiet = std::getenv("CAMPAIGN_VERBOSE") == nullptr;
    sil::SilReport rep;
    const int rc = sil::run_scenario(runs[k].sc, opt, rep);
    if (rc == 0) write_verdict(judge(runs[k], rep, b), o.out + "/faults/" + runs[k].sc.name + ".txt");
    return rc;
  };
  auto report = [&](std::size_t i, bool exited_ok) {
    ok[i] = exited_ok && read_verdict(o.out + "/faults/" + runs[i].sc.name + ".txt", verdicts[i]);
    ++done;
    const Verdict& v = verdicts[i];
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[%3zu/%zu] %-40s %-12s %s in %6.1f s (bound %6.1f s)%s%s  %s  (%.0f s)\n", done, runs.size(),
                runs[i].sc.name.c_str(), ok[i] ? v.terminal.c_str() : "FAILED",
                v.triggered ? "reached" : "(not triggered)", v.t_terminal_s, v.bound_s,
                !v.triggered || (v.expected_state && v.within) ? "" : "  NOT AS DOCUMENTED",
                v.armed_end ? "  ARMED AT END" : "",
                v.outcome.c_str(), el);
    std::fflush(stdout);
  };
  if (!run_in_children(runs.size(), o.jobs, fly, report)) return 2;
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The table: fault kind x phase.
  std::vector<Cell> table(cells);
  int total_pass = 0, total_trig = 0, armed = 0, cuts_above = 0, cuts_above_unexpected = 0, failed = 0;
  std::ofstream csv(o.out + "/faults.csv");
  csv << "run,kind,phase,permanent,triggered,fault_s,terminal,t_terminal_s,bound_s,expected_state,within,armed_end,"
         "max_cut_clearance_m,outcome,autonomy_outcome\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const Run& r = runs[i];
    const Verdict& v = verdicts[i];
    if (!ok[i]) {
      ++failed;
      continue;
    }
    Cell& c = table[r.kind * kPhaseCount + r.phase];
    ++c.runs;
    armed += v.armed_end;
    c.armed_end += v.armed_end;
    if (v.cut_above) {
      ++cuts_above;
      ++c.cuts_above;
      if (!must_disarm(kind_of(r.kind), r.permanent, kPhases[r.phase].name)) ++cuts_above_unexpected;
    }
    csv << r.index << ',' << sim::to_string(kind_of(r.kind)) << ',' << kPhases[r.phase].name << ',' << r.permanent << ','
        << v.triggered << ',' << v.fault_s << ',' << v.terminal << ',' << v.t_terminal_s << ',' << v.bound_s << ','
        << v.expected_state << ',' << v.within << ',' << v.armed_end << ','
        << (std::isfinite(v.max_cut_clearance_m) ? std::to_string(v.max_cut_clearance_m) : "") << ',' << v.outcome
        << ',' << v.autonomy << "\n";
    if (!v.triggered) continue;
    ++c.triggered;
    ++total_trig;
    ++c.terminals[v.terminal];
    if (v.t_terminal_s > c.worst_t_s) c.worst_t_s = v.t_terminal_s;
    if (v.expected_state && v.within && !v.armed_end) {
      ++c.pass;
      ++total_pass;
    }
  }
  std::ostringstream md;
  md << "| fault \\ phase |";
  for (const Phase& p : kPhases) md << ' ' << p.name << " |";
  md << "\n| --- |";
  for (std::size_t p = 0; p < kPhaseCount; ++p) md << " --- |";
  md << "\n";
  for (std::size_t k = 0; k < sim::kFaultKinds; ++k) {
    md << "| " << sim::to_string(kind_of(k)) << " |";
    for (std::size_t p = 0; p < kPhaseCount; ++p) {
      const Cell& c = table[k * kPhaseCount + p];
      md << ' ' << c.pass << '/' << c.triggered;
      if (c.triggered < c.runs) md << " (" << c.runs - c.triggered << " n.t.)";
      md << ':';
      for (const auto& t : c.terminals) md << ' ' << t.first.substr(0, 4) << ' ' << t.second;
      char w[32];
      std::snprintf(w, sizeof w, ", <= %.1f s", c.worst_t_s);
      if (c.triggered > 0) md << w;
      if (c.armed_end > 0) md << ", " << c.armed_end << " armed, not holding";
      if (c.cuts_above > 0) md << ", " << c.cuts_above << " cut > 0.3 m";
      md << " |";
    }
    md << "\n";
  }
  std::ofstream(o.out + "/faults.md") << md.str();
  std::printf("\n%s\n", md.str().c_str());
  std::printf("fault campaign: %zu runs (%d failed to fly), %d triggered; %d of %d reached their documented terminal "
              "state within its bound; %d armed at the end without a safe hold; %d motor cuts above %.1f m (%d where a cut is not the "
              "documented response); %.1f s wall (%.1f runs/min)\n",
              runs.size(), failed, total_trig, total_pass, total_trig, armed, cuts_above, kCutAboveM,
              cuts_above_unexpected, wall_s, wall_s > 0 ? runs.size() * 60.0 / wall_s : 0.0);
  std::printf("per-run verdicts: %s/faults.csv, table: %s/faults.md\n", o.out.c_str(), o.out.c_str());
  if (failed > 0) return 2;
  return (total_pass == total_trig && armed == 0 && cuts_above_unexpected == 0) ? 0 : 1;
}

}  // namespace campaign

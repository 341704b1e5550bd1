// build/bin/campaign: Monte Carlo software-in-the-loop campaign.
//
//   campaign --runs N [--seed S] [--out DIR] [--jobs J] [--variant nominal|gusty|faults|rategrid|envelope]
//            [--ingress M] [--vision-rate-hz R] [--vision-latency-us L] [--shard I/N]
//            [--slice all|calibration|hints] [--photos DIR]
//   campaign merge --out DIR SHARD_DIR...
//   campaign --print-envelope-ranges
//
// Each run perturbs one of the three paper platforms (tables/scenarios/landing_{a,b,c}.toml):
// platform position and yaw, floor/platform textures, pose/IMU/camera noise, wind and gusts,
// all drawn from the campaign seed. Runs execute in forked child processes (J at a time, the
// machine's 2 cores by default), each writing its report; the parent prints progress, then a
// summary JSON + CSV and PNG plots (paper figures 10 and 11, trajectories from above and side).
// --ingress M adds M ingress runs (opening 0.5..1.0 m, random wall placement) and figure 12.
// --vision-rate-hz / --vision-latency-us fly every run with that vision rate cap and modelled
// time per frame; --variant rategrid flies the campaign at each point of the rate grid
// (rate_grid.hpp) and prints the grid's table. --variant envelope draws every run from the
// operating envelope's ranges on top of the nominal run (envelope_campaign.hpp).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fault_campaign.hpp"
#include "campaign_runs.hpp"
#include "campaign_stats.hpp"
#include "envelope_campaign.hpp"
#include "plots.hpp"
#include "rate_grid.hpp"
#include "rng.hpp"
#include "scenario.hpp"
#include "sil_report.hpp"
#include "sil_runner.hpp"

namespace {

using campaign::Result;
using campaign::RunSpec;
using campaign::read_dump;
using campaign::write_dump;



// Deterministic uniform draws for the perturbations (independent of the sim's own RNG).
struct Draw {
  std::uint64_t s;
  explicit Draw(std::uint64_t seed) : s(seed * 0x9E3779B97F4A7C15ull + 1) {}
  double u() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return (static_cast<double>(z >> 11) + 0.5) / 9007199254740992.0;
  }
  double in(double a, double b) { return a + (b - a) * u(); }
};

bool load_base(const std::string& path, sim::Scenario& sc) {
  const sim::ScenarioError e = sim::load_scenario_file(path, sc);
  if (!e.ok) std::fprintf(stderr, "campaign: %s: %s\n", path.c_str(), e.text().c_str());
  return e.ok;
}

void perturb_common(sim::Scenario& sc, Draw& d, bool gusty) {
  sc.pose.position_noise_m = d.in(0.0003, 0.001);
  sc.pose.attitude_noise_rad = d.in(0.001, 0.003);
  sc.imu.accel_noise_mps2 = d.in(0.03, 0.1);
  sc.camera.noise_dn = d.in(1.0, 2.5);
  sc.wind.mean_mps = {d.in(-0.4, 0.4), d.in(-0.4, 0.4), 0.0};
  sc.wind.gust_sigma_mps = d.in(0.0, 0.3);
  if (gusty) {
    sc.wind.mean_mps = {d.in(-1.0, 1.0), d.in(-1.0, 1.0), 0.0};
    sc.wind.gust_sigma_mps = d.in(0.8, 1.2);
    sc.wind.gust_tau_s = d.in(0.3, 1.0);
    sc.imu.vibration_mps2 = d.in(1.5, 3.0);
  }
}

bool make_landing(RunSpec& rs, const std::string& tables, std::uint64_t seed, bool gusty) {
  static const char* kKinds[3] = {"a", "b", "c"};
  rs.kind = kKinds[rs.index % 3];
  if (!load_base(tables + "/scenarios/landing_" + rs.kind + ".toml", rs.sc)) return false;
  Draw d(seed * 100003ull + static_cast<std::uint64_t>(rs.index));
  sim::Scenario& sc = rs.sc;
  sc.seed = seed * 1000ull + static_cast<std::uint64_t>(rs.index);
  sc.name = "landing_" + rs.kind + "_run" + std::to_string(rs.index);
  const int bi = sim::find_box(sc, sc.mission.target_box);
  if (bi < 0) return false;
  // Platform 1.5 to 2.5 m from the start, inside the search pattern's area.
  for (int k = 0; k < 64; ++k) {
    const double x = d.in(1.1, 2.4), y = d.in(-0.8, 1.0);
    const double r = std::hypot(x, y);
    if (r >= 1.5 && r <= 2.5) {
      sc.scene.boxes[bi].center_xy_m = {x, y};
      break;
    }
  }
  sc.scene.boxes[bi].yaw_deg = d.in(0.0, 180.0);
  // The search hints cover the whole area the platform is drawn from (not the base scenario's).
  sc.mission.search_center_xy_m = {1.75, 0.1};
  sc.mission.search_radius_m = 1.3;
  sc.scene.floor.seed = static_cast<std::uint32_t>(d.u() * 1e9);
  sc.scene.floor.kind = d.u() < 0.5 ? sim::TextureKind::kCarpet : sim::TextureKind::kGravel;
  sc.scene.boxes[bi].top.seed = static_cast<std::uint32_t>(d.u() * 1e9);
  sc.scene.boxes[bi].side.seed = static_cast<std::uint32_t>(d.u() * 1e9);
  perturb_common(sc, d, gusty);
  const sim::ScenarioError e = sim::validate_scenario(sc);
  if (!e.ok) std::fprintf(stderr, "campaign: run %d: %s\n", rs.index, e.text().c_str());
  return e.ok;
}

// fixed_side_m > 0: every opening is that size (the draws are still made, so the placement,
// textures and noise of run i are those of the random-size campaign's run i).
bool make_ingress(RunSpec& rs, const std::string& tables, std::uint64_t seed, bool gusty, double fixed_side_m) {
  rs.kind = "ingress";
  if (!load_base(tables + "/scenarios/ingress_60cm.toml", rs.sc)) return false;
  Draw d(seed * 200003ull + static_cast<std::uint64_t>(rs.index));
  sim::Scenario& sc = rs.sc;
  sc.seed = seed * 1000ull + 500 + static_cast<std::uint64_t>(rs.index);
  sc.name = "ingress_run" + std::to_string(rs.index);
  const int wi = sim::find_wall(sc, sc.mission.target_wall);
  if (wi < 0 || sc.scene.walls[wi].openings.empty()) return false;
  sim::WallSpec& w = sc.scene.walls[wi];
  sim::OpeningSpec& o = w.openings[static_cast<std::size_t>(sc.mission.target_opening)];
  const double drawn_side_m = d.in(0.5, 1.0);
  const double side = fixed_side_m > 0 ? fixed_side_m : drawn_side_m;
  o.size_m = {side, side};
  o.center_m[0] += d.in(-0.4, 0.4);
  o.center_m[1] += d.in(-0.15, 0.15);
  // The search line is planned for the largest opening expected (1.0 m): 2.6 m from the wall's
  // nominal place, so the opening and the wall around it fit the forward camera's view
  // (tables/autonomy.toml view_tan_half_h); the wall itself is then moved by up to 0.3 m.
  {
    const double yaw = w.yaw_deg * M_PI / 180.0;
    const double nx = -std::sin(yaw), ny = std::cos(yaw);  // wall normal
    const double sx = sc.mission.search_center_xy_m[0] - w.center_xy_m[0];
    const double sy = sc.mission.search_center_xy_m[1] - w.center_xy_m[1];
    const double side_sign = sx * nx + sy * ny >= 0 ? 1.0 : -1.0;
    const double along = sx * std::cos(yaw) + sy * std::sin(yaw);
    constexpr double kSearchStandoffM = 2.6;
    sc.mission.search_center_xy_m[0] = w.center_xy_m[0] + along * std::cos(yaw) + side_sign * kSearchStandoffM * nx;
    sc.mission.search_center_xy_m[1] = w.center_xy_m[1] + along * std::sin(yaw) + side_sign * kSearchStandoffM * ny;
  }
  w.center_xy_m[0] += d.in(-0.3, 0.3);
  w.center_xy_m[1] += d.in(-0.3, 0.3);
  w.texture.seed = static_cast<std::uint32_t>(d.u() * 1e9);
  // Wall surface: gravel (sparse features, the paper's styrofoam) or carpet, and its contrast.
  w.texture.kind = d.u() < 0.5 ? sim::TextureKind::kGravel : sim::TextureKind::kCarpet;
  w.texture.contrast = d.in(0.7, 1.0);
  w.texture.mean_dn = d.in(110.0, 170.0);
  perturb_common(sc, d, gusty);
  const sim::ScenarioError e = sim::validate_scenario(sc);
  if (!e.ok) std::fprintf(stderr, "campaign: run %d: %s\n", rs.index, e.text().c_str());
  return e.ok;
}

// A figure as a CSV cell: empty when it does not apply to the run.
std::string csv_cell(const sil::Measured& m) {
  if (!m.ok()) return "";
  std::ostringstream o;
  o.precision(9);
  o << m.value;
  return o.str();
}

std::string jnum(double v) { return campaign::json_number(v); }
using campaign::percentile;



}  // namespace

// The campaign's summary (summary.json, summary.csv, plots, console) over the runs flown or
// merged; 0 when every run flew, 3 when some failed to.
int campaign::summarize(const std::vector<Result>& res, const std::string& out, const std::string& variant, std::uint64_t seed,
              double total_wall) {
  std::vector<double> td, herr, lat, wall_ratio, werr, cerr;
  // Ingress: offset from the opening centre (larger of along-wall and vertical) and clearance
  // where the vehicle crossed the wall plane.
  std::vector<double> cross_off, cross_clr;
  std::vector<double> detection_s;
  int crashed = 0, off_target = 0;
  int on_target = 0, false_td = 0, detected_late = 0, landing_n = 0, ingress_n = 0, passed = 0, collided = 0, failed = 0;
  int fit_n = 0, nofit_n = 0, refused_ok = 0;
  // Fitting openings by result: through cleanly, refused (a false refusal), or another failure.
  int fit_passed = 0, fit_refused = 0, fit_other = 0;
  std::string fit_other_list;
  const double need_m = 0.54;  // tables/autonomy.toml: vehicle 0.50 m + 2 x 0.02 m margin
  std::ofstream csv(out + "/summary.csv");
  // Columns: the run, its outcome and flags, then every scored figure (empty cell: does not
  // apply to the run; the run's JSON report says why).
  csv << "run,kind,outcome,false_touchdown,waypoints,sim_time_s,wall_time_s,passed_through,collided,telemetry_sha256";
  for (std::size_t i = 0; i < sil::measured_field_count(); ++i) csv << ',' << sil::measured_field(i).key;
  // Then the drawn parameters (envelope variant), every key any run has, in the order first seen.
  std::vector<std::string> drawn_keys;
  for (const Result& r : res)
    for (const sil::DrawnValue& d : r.rep.drawn)
      if (std::find(drawn_keys.begin(), drawn_keys.end(), d.key) == drawn_keys.end()) drawn_keys.push_back(d.key);
  for (const std::string& k : drawn_keys) csv << ",drawn." << k;
  csv << "\n";
  for (const Result& r : res) {
    const sil::SilReport& p = r.rep;
    if (!r.ok) ++failed;
    csv << r.spec.sc.name << ',' << r.spec.kind << ',' << (r.ok ? p.outcome : "failed") << ',' << p.false_touchdown << ','
        << p.waypoints << ',' << p.sim_time_s << ',' << p.wall_time_s << ',' << p.passed_through << ',' << p.collided
        << ',' << p.telemetry_sha256;
    for (std::size_t i = 0; i < sil::measured_field_count(); ++i) csv << ',' << csv_cell(p.*sil::measured_field(i).member);
    for (const std::string& k : drawn_keys) {
      csv << ',';
      for (const sil::DrawnValue& d : p.drawn) {
        if (d.key != k) continue;
        if (d.text.empty()) csv << csv_cell(sil::Measured::of(d.value));
        else csv << d.text;
      }
    }
    csv << "\n";
    if (!r.ok) continue;
    if (p.sim_time_s > 0) wall_ratio.push_back(p.wall_time_s / p.sim_time_s);
    false_td += p.false_touchdown;
    if (p.mission == "ingress") {
      ++ingress_n;
      const bool fits = p.opening_width_true_m.ok() && p.opening_width_true_m.value >= need_m &&
                        p.opening_height_true_m.ok() && p.opening_height_true_m.value >= need_m;
      if (fits) {
        ++fit_n;
        if (p.passed_through && !p.collided) {
          ++fit_passed;
        } else if (p.outcome == "refused") {
          ++fit_refused;
        } else {
          ++fit_other;
          fit_other_list += (fit_other_list.empty() ? "" : ", ") + r.spec.sc.name + " " + p.outcome;
        }
      } else {
        ++nofit_n;
        refused_ok += p.outcome == "refused";
      }
      passed += p.passed_through && !p.collided;
      collided += p.collided;
      if (p.opening_width_est_m.ok() && p.opening_width_true_m.ok())
        werr.push_back(std::fabs(p.opening_width_est_m.value - p.opening_width_true_m.value));
      if (p.opening_center_err_m.ok()) cerr.push_back(p.opening_center_err_m.value);
      if (p.wall_crossed && p.wall_crossing_along_m.ok() && p.wall_crossing_vertical_m.ok()) {
        cross_off.push_back(std::fmax(std::fabs(p.wall_crossing_along_m.value), std::fabs(p.wall_crossing_vertical_m.value)));
        if (p.wall_crossing_clearance_m.ok()) cross_clr.push_back(p.wall_crossing_clearance_m.value);
      }
      continue;
    }
    ++landing_n;
    on_target += p.outcome == "landed_on_target";
    crashed += p.outcome == "crashed";
    off_target += p.outcome == "landed_off_target";
    if (p.detection_time_s.ok()) detection_s.push_back(p.detection_time_s.value);
    if (p.touchdown_lateral_err_m.ok()) td.push_back(p.touchdown_lateral_err_m.value);
    if (p.estimate_vertical_err_m.ok()) herr.push_back(std::fabs(p.estimate_vertical_err_m.value));
    const sil::Measured& latency = p.touchdown_detect_latency_s;
    if (latency.ok() && latency.value >= 0) lat.push_back(latency.value);  // a cut before contact is "late"
    // Every run with a contact must have its touchdown detected within 100 ms of first contact.
    if (p.first_contact_s.ok() && !(latency.ok() && latency.value >= 0 && latency.value <= 0.1)) ++detected_late;
  }
  auto vmax = [](const std::vector<double>& v) { return v.empty() ? NAN : *std::max_element(v.begin(), v.end()); };
  std::ofstream js(out + "/summary.json");
  js << "{\n  \"runs\": " << res.size() << ",\n  \"variant\": \"" << variant << "\",\n  \"seed\": " << seed
     << ",\n  \"failed_runs\": " << failed << ",\n  \"landing_runs\": " << landing_n
     << ",\n  \"landed_on_target\": " << on_target << ",\n  \"landed_off_target\": " << off_target
     << ",\n  \"landing_crashed\": " << crashed
     << ",\n  \"detection_time_p50_s\": " << jnum(percentile(detection_s, 0.5))
     << ",\n  \"detection_time_max_s\": " << jnum(vmax(detection_s))
     << ",\n  \"touchdown_lateral_err_p50_m\": " << jnum(percentile(td, 0.5))
     << ",\n  \"touchdown_lateral_err_p95_m\": " << jnum(percentile(td, 0.95))
     << ",\n  \"touchdown_lateral_err_max_m\": " << jnum(vmax(td))
     << ",\n  \"platform_height_err_p50_m\": " << jnum(percentile(herr, 0.5))
     << ",\n  \"platform_height_err_p95_m\": " << jnum(percentile(herr, 0.95))
     << ",\n  \"touchdown_latency_p50_s\": " << jnum(percentile(lat, 0.5))
     << ",\n  \"touchdown_latency_max_s\": " << jnum(vmax(lat))
     << ",\n  \"touchdown_late_or_missed\": " << detected_late << ",\n  \"false_touchdowns\": " << false_td
     << ",\n  \"wall_over_sim_max\": " << jnum(vmax(wall_ratio))
     << ",\n  \"wall_over_sim_p50\": " << jnum(percentile(wall_ratio, 0.5))
     << ",\n  \"ingress_runs\": " << ingress_n << ",\n  \"ingress_passed_clean\": " << passed
     << ",\n  \"ingress_collided\": " << collided << ",\n  \"ingress_fitting_openings\": " << fit_n
     << ",\n  \"ingress_fitting_passed\": " << fit_passed << ",\n  \"ingress_fitting_refused\": " << fit_refused
     << ",\n  \"ingress_fitting_other_failure\": " << fit_other
     << ",\n  \"ingress_too_small\": " << nofit_n << ",\n  \"ingress_too_small_refused\": " << refused_ok
     << ",\n  \"opening_width_err_p95_m\": " << jnum(percentile(werr, 0.95))
     << ",\n  \"opening_center_err_p95_m\": " << jnum(percentile(cerr, 0.95))
     << ",\n  \"wall_crossings\": " << cross_off.size()
     << ",\n  \"wall_crossing_offset_p50_m\": " << jnum(percentile(cross_off, 0.5))
     << ",\n  \"wall_crossing_offset_p95_m\": " << jnum(percentile(cross_off, 0.95))
     << ",\n  \"wall_crossing_offset_max_m\": " << jnum(vmax(cross_off))
     << ",\n  \"wall_crossing_clearance_min_m\": " << jnum(cross_clr.empty() ? NAN : *std::min_element(cross_clr.begin(), cross_clr.end()))
     << ",\n  \"campaign_wall_s\": " << jnum(total_wall);
  // The envelope's breakdown by bins of the drawn values (and its PNG plots).
  if (campaign::is_envelope_variant(variant)) js << ",\n  \"bins\": " << campaign::envelope_bins(res, out);
  js << "\n}\n";
  js.close();
  // Plots: the first run of each kind, plus the touchdown scatter of all landing runs.
  std::vector<std::string> plotted;
  for (const Result& r : res) {
    if (!r.ok || std::find(plotted.begin(), plotted.end(), r.spec.kind) != plotted.end()) continue;
    plotted.push_back(r.spec.kind);
    const std::string base = out + "/" + r.spec.sc.name;
    bool ok = campaign::plot_trajectory_top(r.rep, base + "_traj_top.png") &&
              campaign::plot_trajectory_side(r.rep, base + "_traj_side.png");
    if (r.rep.mission == "ingress") {
      ok = ok && campaign::plot_fig12(r.rep, base + "_fig12_width.png");
    } else {
      ok = ok && campaign::plot_fig10(r.rep, base + "_fig10_refinement.png") &&
           campaign::plot_fig11(r.rep, base + "_fig11_height.png");
    }
    if (!ok) std::fprintf(stderr, "campaign: some plots for %s failed\n", r.spec.sc.name.c_str());
  }
  campaign::Series sc{{}, {}, 200, 60, 60, true, false, "touchdown - platform centre"};
  for (const Result& r : res) {
    if (!r.ok || r.rep.mission != "landing" || r.rep.trajectory.empty()) continue;
    const sil::TracePoint& last = r.rep.trajectory.back();
    sc.x.push_back(last.truth_m[0] - r.rep.target_center_m[0]);
    sc.y.push_back(last.truth_m[1] - r.rep.target_center_m[1]);
  }
  campaign::plot({"Touchdown position relative to the platform centre (all runs)", "dx [m]", "dy [m]", true}, {sc},
                 out + "/touchdown_scatter.png");
  // A statistic over the runs that have the figure, or "n/a (no runs with it)".
  auto stat = [](const std::vector<double>& v, double value, double scale, const char* fmt) {
    return sil::format_measured(v.empty() ? sil::Measured::none("no runs with it") : sil::Measured::of(value), scale, fmt);
  };
  std::printf("\ncampaign: %d landing runs: %d landed on target, %d off target, %d crashed; touchdown err p95 %s;\n"
              "          detection p50 %s; height err p95 %s;\n"
              "          touchdown latency max %s, late/missed %d, false %d; wall/sim max %s; failed %d\n",
              landing_n, on_target, off_target, crashed, stat(td, percentile(td, 0.95), 1000, "%.1f mm").c_str(),
              stat(detection_s, percentile(detection_s, 0.5), 1, "%.1f s").c_str(),
              stat(herr, percentile(herr, 0.95), 1000, "%.1f mm").c_str(), stat(lat, vmax(lat), 1000, "%.0f ms").c_str(),
              detected_late, false_td, stat(wall_ratio, vmax(wall_ratio), 1, "%.3f").c_str(), failed);
  if (ingress_n > 0) {
    std::printf("          %d ingress runs (%d openings fit, %d too small): %d passed without collision, %d collided,\n"
                "          %d of the too-small ones refused; width err p95 %s; centre err p95 %s\n",
                ingress_n, fit_n, nofit_n, passed, collided, refused_ok,
                stat(werr, percentile(werr, 0.95), 1000, "%.1f mm").c_str(),
                stat(cerr, percentile(cerr, 0.95), 1000, "%.1f mm").c_str());
    std::printf("          fitting openings: %d passed, %d refused (false refusals), %d other failures%s%s%s\n", fit_passed,
                fit_refused, fit_other, fit_other_list.empty() ? "" : " (", fit_other_list.c_str(),
                fit_other_list.empty() ? "" : ")");
    if (!cross_off.empty()) {
      std::printf("          wall plane: %zu crossings, offset from the opening centre p50 %.1f / p95 %.1f / max %.1f mm, "
                  "least clearance there %.1f mm\n",
                  cross_off.size(), percentile(cross_off, 0.5) * 1000, percentile(cross_off, 0.95) * 1000,
                  vmax(cross_off) * 1000, *std::min_element(cross_clr.begin(), cross_clr.end()) * 1000);
    }
  }
  std::printf("campaign: summary in %s/summary.json and summary.csv, plots in %s\n", out.c_str(), out.c_str());
  return failed == 0 ? 0 : 3;
}
int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "merge") == 0) return campaign::merge_shards(argc - 1, argv + 1);
  CLI::App cli{"Monte Carlo SIL campaign over the paper's landing platforms (and ingress)"};
  int runs = 100, jobs = 2, ingress_runs = 0;
  std::uint64_t seed = 1;
  std::string out = "build/campaign", tables = "tables", variant = "nominal";
  cli.add_option("--runs", runs, "landing runs")->check(CLI::Range(0, 100000));
  cli.add_option("--seed", seed, "campaign seed")->capture_default_str();
  cli.add_option("--out", out, "output directory")->capture_default_str();
  cli.add_option("--jobs", jobs, "parallel runs")->check(CLI::Range(1, 64))->capture_default_str();
  cli.add_option("--tables", tables, "tables directory")->capture_default_str();
  cli.add_option("--variant", variant,
                 "nominal, gusty (strong gusts + vibration), faults (docs/safety.md) or rategrid (the nominal "
                 "campaign at each vision rate and latency of the grid)")
      ->check(CLI::IsMember({"nominal", "gusty", "faults", "rategrid", "envelope"}));
  std::string slice_text = "all", photos_dir = "/usr/share/doc/opencv-doc/examples/data";
  cli.add_option("--slice", slice_text,
                 "envelope: all (every group drawn), calibration (only the calibration error) or hints (only the "
                 "search and ingress hint errors); the rest stays the nominal campaign's run")
      ->check(CLI::IsMember({"all", "calibration", "hints"}))
      ->capture_default_str();
  cli.add_option("--photos", photos_dir,
                 "envelope: folder of photographs (.jpg, .png) the textures draw from (Debian opencv-doc, `make deps`)")
      ->capture_default_str();
  bool print_ranges = false;
  cli.add_flag("--print-envelope-ranges", print_ranges, "print the envelope's ranges as a markdown table and exit");
  double vision_rate_hz = -1;
  std::int64_t vision_latency_us = -1;
  cli.add_option("--vision-rate-hz", vision_rate_hz, "every run: vision.toml process_rate_hz (0 = uncapped)")
      ->check(CLI::Range(0.0, 120.0));
  cli.add_option("--vision-latency-us", vision_latency_us, "every run: vision.toml worker_latency_us (time per frame)")
      ->check(CLI::Range(0, 1000000));
  cli.add_option("--ingress", ingress_runs, "ingress runs (in addition)")->check(CLI::Range(0, 100000));
  double ingress_side_m = 0;
  cli.add_option("--ingress-width", ingress_side_m, "every ingress opening this size (square), m; 0: drawn 0.5..1.0")
      ->check(CLI::Range(0.0, 2.0));
  std::vector<int> only;
  cli.add_option("--only", only, "fly only these run indexes (same draws as the full campaign), e.g. --only 4,11")
      ->delimiter(',');
  std::string shard;
  cli.add_option("--shard", shard,
                 "I/N: fly only the I-th of N slices of the same draws (run indexes i with i % N == I - 1); "
                 "`campaign merge --out DIR SHARD_DIRS...` gives the whole campaign's summary");
  bool record = false;
  cli.add_flag("--record", record, "also write each run's telemetry stream to runs/NAME.tlm (gnd replay --print)");
  CLI11_PARSE(cli, argc, argv);
  if (print_ranges) {
    std::fputs(campaign::envelope_ranges_markdown().c_str(), stdout);
    return 0;
  }
  // --variant faults: every fault kind in every phase (fault_campaign.hpp); --runs counts its runs.
  if (variant == "faults") return campaign::run_fault_campaign({runs, seed, out, tables, jobs});
  if (variant == "rategrid") {
    campaign::RateGridArgs g;
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) {
      std::fprintf(stderr, "campaign: cannot find this program's path for the rate grid\n");
      return 1;
    }
    self[n] = '\0';
    g.self_exe = self;
    g.out = out;
    g.tables = tables;
    g.seed = seed;
    g.runs = runs;
    g.ingress_runs = ingress_runs;
    g.jobs = jobs;
    return campaign::run_rate_grid(g);
  }
  const bool gusty = variant == "gusty";
  const bool envelope = variant == "envelope";
  campaign::EnvelopeOptions env;
  env.seed = seed;
  if (envelope) {
    (void)campaign::parse_envelope_slice(slice_text, env.slice);  // checked by the option
    env.photos = campaign::list_photos(photos_dir);
    if (env.photos.empty())
      std::fprintf(stderr, "campaign: no photographs in %s: the envelope draws procedural textures only\n", photos_dir.c_str());
    variant = campaign::envelope_variant_name(env.slice);
  }
  if (std::system(("mkdir -p '" + out + "/runs'").c_str()) != 0) {
    std::fprintf(stderr, "campaign: cannot create %s\n", out.c_str());
    return 1;
  }
  std::vector<Result> res(static_cast<std::size_t>(runs + ingress_runs));
  for (int i = 0; i < runs + ingress_runs; ++i) {
    Result& r = res[static_cast<std::size_t>(i)];
    r.spec.index = i;
    bool ok =
        i < runs ? make_landing(r.spec, tables, seed, gusty) : make_ingress(r.spec, tables, seed, gusty, ingress_side_m);
    if (ok && envelope) ok = i < runs ? campaign::draw_envelope_landing(r.spec, env) : campaign::draw_envelope_ingress(r.spec, env);
    if (!ok) {
      std::fprintf(stderr, "campaign: cannot build run %d\n", i);
      return 1;
    }
  }
  if (!shard.empty()) {
    int shard_i = 0, shard_n = 0;
    if (!campaign::parse_shard(shard, shard_i, shard_n)) {
      std::fprintf(stderr, "campaign: --shard %s: expected I/N with 1 <= I <= N\n", shard.c_str());
      return 1;
    }
    std::vector<Result> kept;
    for (const Result& r : res)
      if (r.spec.index % shard_n == shard_i - 1) kept.push_back(r);
    res.swap(kept);
  }
  if (!only.empty()) {
    std::vector<Result> kept;
    for (const Result& r : res)
      if (std::find(only.begin(), only.end(), r.spec.index) != only.end()) kept.push_back(r);
    res.swap(kept);
    // A single run is usually flown to be looked at: say what was drawn for it.
    for (const Result& r : res) {
      const sim::Scenario& sc = r.spec.sc;
      const int bi = sim::find_box(sc, sc.mission.target_box);
      if (r.spec.kind != "ingress" && bi >= 0) {
        const auto& b = sc.scene.boxes[static_cast<std::size_t>(bi)];
        std::printf("%s: platform centre %.3f %.3f yaw %.1f deg; floor %s seed %u, top seed %u; sim seed %llu\n",
                    sc.name.c_str(), b.center_xy_m[0], b.center_xy_m[1], b.yaw_deg,
                    sc.scene.floor.kind == sim::TextureKind::kGravel ? "gravel" : "carpet", sc.scene.floor.seed,
                    b.top.seed, static_cast<unsigned long long>(sc.seed));
      }
      for (const sil::DrawnValue& d : r.spec.drawn) {
        if (d.text.empty()) std::printf("%s: drawn %s = %.6g\n", sc.name.c_str(), d.key.c_str(), d.value);
        else std::printf("%s: drawn %s = %s\n", sc.name.c_str(), d.key.c_str(), d.text.c_str());
      }
      const int wi = sim::find_wall(sc, sc.mission.target_wall);
      if (r.spec.kind != "ingress" || wi < 0) continue;
      const sim::WallSpec& w = sc.scene.walls[static_cast<std::size_t>(wi)];
      const sim::OpeningSpec& o = w.openings[static_cast<std::size_t>(sc.mission.target_opening)];
      std::printf("%s: wall centre %.3f %.3f yaw %.1f deg, opening %.3f x %.3f m at %.3f along, %.3f high; wall %s "
                  "contrast %.2f mean %.0f DN seed %u; search centre %.3f %.3f; sim seed %llu\n",
                  sc.name.c_str(), w.center_xy_m[0], w.center_xy_m[1], w.yaw_deg, o.size_m[0], o.size_m[1], o.center_m[0],
                  o.center_m[1], w.texture.kind == sim::TextureKind::kGravel ? "gravel" : "carpet", w.texture.contrast,
                  w.texture.mean_dn, w.texture.seed, sc.mission.search_center_xy_m[0], sc.mission.search_center_xy_m[1],
                  static_cast<unsigned long long>(sc.seed));
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  auto fly = [&](std::size_t k) {
    sil::SilOptions opt;
    opt.tables_dir = tables;
    if (vision_rate_hz >= 0) opt.vision_overrides.emplace_back("process_rate_hz", std::to_string(vision_rate_hz));
    if (vision_latency_us >= 0) opt.vision_overrides.emplace_back("worker_latency_us", std::to_string(vision_latency_us));
    opt.quiet = std::getenv("CAMPAIGN_VERBOSE") == nullptr;  // events on the console for debugging
    if (record) opt.record_path = out + "/runs/" + res[k].spec.sc.name + ".tlm";
    sil::SilReport rep;
    const int rc = sil::run_scenario(res[k].spec.sc, opt, rep);
    rep.drawn = res[k].spec.drawn;
    if (rc == 0) {
      write_dump(rep, out + "/runs/" + res[k].spec.sc.name + ".txt");
      sil::write_report_json(rep, out + "/runs/" + res[k].spec.sc.name + ".json", false);
    }
    return rc;
  };
  auto report = [&](std::size_t k, bool exited_ok) {
    Result& r = res[k];
    r.ok = exited_ok && read_dump(out + "/runs/" + r.spec.sc.name + ".txt", r.rep);
    r.rep.scenario = r.spec.sc.name;
    ++done;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.rep.mission == "ingress") {
      std::printf("[%3zu/%zu] %-18s %-16s width %s / %s clearance %s  (%.0f s)\n", done, res.size(),
                  r.spec.sc.name.c_str(), r.ok ? r.rep.outcome.c_str() : "FAILED",
                  sil::format_measured(r.rep.opening_width_est_m, 1, "%.3f m").c_str(),
                  sil::format_measured(r.rep.opening_width_true_m, 1, "%.3f m").c_str(),
                  sil::format_measured(r.rep.min_clearance_m, 1, "%.3f m").c_str(), el);
    } else {
      std::printf("[%3zu/%zu] %-18s %-18s td %s  h_err %s  det %s  (%.0f s)\n", done, res.size(),
                  r.spec.sc.name.c_str(), r.ok ? r.rep.outcome.c_str() : "FAILED",
                  sil::format_measured(r.rep.touchdown_lateral_err_m, 1000, "%5.1f mm").c_str(),
                  sil::format_measured(r.rep.estimate_vertical_err_m, 1000, "%+5.1f mm").c_str(),
                  sil::format_measured(r.rep.touchdown_detect_latency_s, 1000, "%3.0f ms").c_str(), el);
    }
    std::fflush(stdout);
  };
  if (!campaign::run_in_children(res.size(), jobs, fly, report)) return 1;
  const double total_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summarize(res, out, variant, seed, total_wall);
}

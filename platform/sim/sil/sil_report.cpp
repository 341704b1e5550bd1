#include "sil_report.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace sil {

namespace {
void num(std::FILE* f, const char* key, double v, bool comma = true) {
  if (std::isfinite(v)) {
    std::fprintf(f, "  \"%s\": %.6f%s\n", key, v, comma ? "," : "");
  } else {
    std::fprintf(f, "  \"%s\": null%s\n", key, comma ? "," : "");
  }
}
void str(std::FILE* f, const char* key, const std::string& v) { std::fprintf(f, "  \"%s\": \"%s\",\n", key, v.c_str()); }
void boolean(std::FILE* f, const char* key, bool v) { std::fprintf(f, "  \"%s\": %s,\n", key, v ? "true" : "false"); }
void vec3(std::FILE* f, const char* key, const double* v) {
  std::fprintf(f, "  \"%s\": [%.6f, %.6f, %.6f],\n", key, v[0], v[1], v[2]);
}

const MeasuredField kMeasured[] = {
    {"detection_time_s", "detection_time_reason", false, &RunScore::detection_time_s},
    {"touchdown_lateral_err_m", "touchdown_error_reason", false, &RunScore::touchdown_lateral_err_m},
    {"estimate_lateral_err_m", "estimate_reason", false, &RunScore::estimate_lateral_err_m},
    {"estimate_vertical_err_m", "estimate_reason", false, &RunScore::estimate_vertical_err_m},
    {"platform_height_est_m", "estimate_reason", false, &RunScore::platform_height_est_m},
    {"platform_height_true_m", "platform_reason", false, &RunScore::platform_height_true_m},
    {"touchdown_detect_latency_s", "detect_latency_reason", false, &RunScore::touchdown_detect_latency_s},
    {"first_contact_s", "first_contact_reason", false, &RunScore::first_contact_s},
    {"motor_cut_s", "motor_cut_reason", false, &RunScore::motor_cut_s},
    {"opening_width_est_m", "opening_estimate_reason", true, &RunScore::opening_width_est_m},
    {"opening_height_est_m", "opening_estimate_reason", true, &RunScore::opening_height_est_m},
    {"opening_width_true_m", "opening_truth_reason", true, &RunScore::opening_width_true_m},
    {"opening_height_true_m", "opening_truth_reason", true, &RunScore::opening_height_true_m},
    {"opening_center_err_m", "opening_center_err_reason", true, &RunScore::opening_center_err_m},
    {"min_clearance_m", "min_clearance_reason", true, &RunScore::min_clearance_m},
    {"wall_crossing_along_m", "wall_crossing_reason", true, &RunScore::wall_crossing_along_m},
    {"wall_crossing_vertical_m", "wall_crossing_reason", true, &RunScore::wall_crossing_vertical_m},
    {"wall_crossing_clearance_m", "wall_crossing_reason", true, &RunScore::wall_crossing_clearance_m},
};

// JSON string body: the reasons are fixed texts, but quotes and backslashes are escaped anyway.
std::string escaped(const std::string& v) {
  std::string o;
  for (char c : v) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) o += c;
  }
  return o;
}

// The figures of one section: each value (null when it does not apply), and after each group
// its reason (null when the figures hold).
void measured_section(std::FILE* f, const SilReport& r, bool ingress) {
  const std::size_t n = measured_field_count();
  for (std::size_t i = 0; i < n; ++i) {
    const MeasuredField& m = kMeasured[i];
    if (m.ingress_only != ingress) continue;
    const Measured& v = r.*m.member;
    num(f, m.key, v.ok() ? v.value : NAN);
    const bool last_of_group = i + 1 == n || std::strcmp(kMeasured[i + 1].reason_key, m.reason_key) != 0;
    if (!last_of_group) continue;
    if (v.ok()) std::fprintf(f, "  \"%s\": null,\n", m.reason_key);
    else std::fprintf(f, "  \"%s\": \"%s\",\n", m.reason_key, escaped(v.reason).c_str());
  }
}
}  // namespace

std::size_t measured_field_count() { return sizeof kMeasured / sizeof kMeasured[0]; }
const MeasuredField& measured_field(std::size_t i) { return kMeasured[i]; }

std::string format_measured(const Measured& m, double scale, const char* fmt) {
  if (!m.ok()) return "n/a (" + m.reason + ")";
  char b[64];
  std::snprintf(b, sizeof b, fmt, m.value * scale);
  return b;
}

bool write_report_json(const SilReport& r, const std::string& path, bool with_traces) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "{\n");
  str(f, "scenario", r.scenario);
  std::fprintf(f, "  \"seed\": %llu,\n", static_cast<unsigned long long>(r.seed));
  str(f, "mission", r.mission);
  str(f, "outcome", r.outcome);
  str(f, "autonomy_outcome", r.autonomy_outcome);
  boolean(f, "estimate_valid", r.estimate_valid);
  boolean(f, "touchdown_detected", r.touchdown_detected);
  boolean(f, "false_touchdown", r.false_touchdown);
  std::fprintf(f, "  \"waypoints\": %u,\n", r.waypoints);
  std::fprintf(f, "  \"waypoints_received\": %u,\n", r.waypoints_received);
  std::fprintf(f, "  \"waypoint_reasons\": {");
  for (std::size_t i = 0; i < r.waypoint_reasons.size(); ++i)
    std::fprintf(f, "%s\"%s\": %u", i ? ", " : "", escaped(r.waypoint_reasons[i].first).c_str(), r.waypoint_reasons[i].second);
  std::fprintf(f, "},\n");
  measured_section(f, r, false);
  if (!r.drawn.empty()) {
    std::fprintf(f, "  \"drawn\": {");
    for (std::size_t i = 0; i < r.drawn.size(); ++i) {
      const DrawnValue& d = r.drawn[i];
      if (d.text.empty()) std::fprintf(f, "%s\"%s\": %.9g", i ? ", " : "", escaped(d.key).c_str(), d.value);
      else std::fprintf(f, "%s\"%s\": \"%s\"", i ? ", " : "", escaped(d.key).c_str(), escaped(d.text).c_str());
    }
    std::fprintf(f, "},\n");
  }
  if (r.estimate_valid) vec3(f, "final_estimate_m", r.final_estimate_m);
  else std::fprintf(f, "  \"final_estimate_m\": null,\n");
  if (r.have_target) vec3(f, "target_center_m", r.target_center_m);
  else std::fprintf(f, "  \"target_center_m\": null,\n");
  vec3(f, "touchdown_pos_m", r.touchdown_pos_m);
  if (r.mission == "ingress") {
    boolean(f, "passed_through", r.passed_through);
    boolean(f, "collided", r.collided);
    boolean(f, "wall_crossed", r.wall_crossed);
    measured_section(f, r, true);
  }
  std::fprintf(f, "  \"phases\": [");
  for (std::size_t i = 0; i < r.phases.size(); ++i) {
    std::fprintf(f, "%s{\"t_s\": %.3f, \"mode\": \"%s\", \"wall_s\": %.3f, \"cpu_s\": %.3f}", i ? ", " : "", r.phases[i].t_s,
                 r.phases[i].mode.c_str(), r.phases[i].wall_s, r.phases[i].cpu_s);
  }
  std::fprintf(f, "],\n");
  if (with_traces) {
    if (!r.raw_waypoints_reason.empty()) {
      std::fprintf(f, "  \"raw_waypoints\": null,\n  \"raw_waypoints_reason\": \"%s\",\n",
                   escaped(r.raw_waypoints_reason).c_str());
    } else {
      std::fprintf(f, "  \"raw_waypoints\": [");
      for (std::size_t i = 0; i < r.raw_waypoints.size(); ++i) {
        const WaypointMark& w = r.raw_waypoints[i];
        std::fprintf(f, "%s[%.3f, %.5f, %.5f, %.5f, %.5f]", i ? ", " : "", w.t_s, w.p_m[0], w.p_m[1], w.p_m[2], w.width_m);
      }
      std::fprintf(f, "],\n  \"raw_waypoints_reason\": null,\n");
    }
    std::fprintf(f, "  \"trajectory\": [");
    for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
      const TracePoint& p = r.trajectory[i];
      std::fprintf(f, "%s[%.2f, %.4f, %.4f, %.4f]", i ? ", " : "", p.t_s, p.truth_m[0], p.truth_m[1], p.truth_m[2]);
    }
    std::fprintf(f, "],\n");
  }
  std::fprintf(f, "  \"telemetry_packets\": %llu,\n", static_cast<unsigned long long>(r.telemetry_packets));
  std::fprintf(f, "  \"telemetry_drops\": %u,\n", r.telemetry_drops);
  num(f, "sim_time_s", r.sim_time_s);
  num(f, "wall_time_s", r.wall_time_s);
  num(f, "startup_wall_s", r.startup_wall_s);
  num(f, "cpu_time_s", r.cpu_time_s);
  num(f, "start_monotonic_s", r.start_monotonic_s);
  if (r.telemetry_sha256.empty()) {
    std::fprintf(f, "  \"telemetry_sha256_reason\": \"%s\",\n", escaped(r.telemetry_sha256_reason).c_str());
    std::fprintf(f, "  \"telemetry_sha256\": null\n}\n");
  } else {
    std::fprintf(f, "  \"telemetry_sha256_reason\": null,\n");
    std::fprintf(f, "  \"telemetry_sha256\": \"%s\"\n}\n", r.telemetry_sha256.c_str());
  }
  const bool ok = std::ferror(f) == 0;
  return std::fclose(f) == 0 && ok;
}

void print_summary(const SilReport& r) {
  std::printf("\n=== SIL %s (seed %llu, %s) ===\n", r.scenario.c_str(), static_cast<unsigned long long>(r.seed),
              r.mission.c_str());
  std::printf("phases:");
  for (const PhaseMark& p : r.phases) std::printf("  %.1fs %s", p.t_s, p.mode.c_str());
  std::printf("\n");
  std::printf("waypoints: %u accepted of %u received\n", r.waypoints, r.waypoints_received);
  if (r.mission == "landing") {
    if (r.estimate_valid) {
      std::printf("estimate: (%.3f, %.3f, %.3f) m  truth top centre: (%.3f, %.3f, %.3f) m\n", r.final_estimate_m[0],
                  r.final_estimate_m[1], r.final_estimate_m[2], r.target_center_m[0], r.target_center_m[1],
                  r.target_center_m[2]);
    } else {
      std::printf("estimate: n/a (%s)  truth top centre: (%.3f, %.3f, %.3f) m\n", r.estimate_lateral_err_m.reason.c_str(),
                  r.target_center_m[0], r.target_center_m[1], r.target_center_m[2]);
    }
    std::printf("estimate error: lateral %s, vertical %s; platform height est %s, true %s\n",
                format_measured(r.estimate_lateral_err_m, 1000, "%.1f mm").c_str(),
                format_measured(r.estimate_vertical_err_m, 1000, "%+.1f mm").c_str(),
                format_measured(r.platform_height_est_m, 1, "%.3f m").c_str(),
                format_measured(r.platform_height_true_m, 1, "%.3f m").c_str());
    std::printf("touchdown: lateral error %s, detected %s, latency %s after first contact, false %s\n",
                format_measured(r.touchdown_lateral_err_m, 1000, "%.1f mm").c_str(), r.touchdown_detected ? "yes" : "no",
                format_measured(r.touchdown_detect_latency_s, 1000, "%.0f ms").c_str(), r.false_touchdown ? "YES" : "no");
  } else {
    std::printf("opening: width est %s (true %s), height est %s (true %s), centre error %s\n",
                format_measured(r.opening_width_est_m, 1, "%.3f m").c_str(),
                format_measured(r.opening_width_true_m, 1, "%.3f m").c_str(),
                format_measured(r.opening_height_est_m, 1, "%.3f m").c_str(),
                format_measured(r.opening_height_true_m, 1, "%.3f m").c_str(),
                format_measured(r.opening_center_err_m, 1000, "%.1f mm").c_str());
    std::printf("passed through: %s, min clearance %s, collided: %s\n", r.passed_through ? "yes" : "no",
                format_measured(r.min_clearance_m, 1, "%.3f m").c_str(), r.collided ? "YES" : "no");
    if (r.wall_crossed) {
      std::printf("wall plane crossed %s along the wall, %s in height off the opening centre; clearance there %s\n",
                  format_measured(r.wall_crossing_along_m, 1000, "%+.1f mm").c_str(),
                  format_measured(r.wall_crossing_vertical_m, 1000, "%+.1f mm").c_str(),
                  format_measured(r.wall_crossing_clearance_m, 1, "%.3f m").c_str());
    } else {
      std::printf("wall plane: n/a (%s)\n", r.wall_crossing_along_m.reason.c_str());
    }
  }
  std::printf("outcome: %s (autonomy: %s)\n", r.outcome.c_str(), r.autonomy_outcome.c_str());
  std::printf("time: %.1f s simulated in %.2f s wall (%.0fx)\n", r.sim_time_s, r.wall_time_s,
              r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0);
  std::printf("telemetry: %llu packets, sha256 %s\n", static_cast<unsigned long long>(r.telemetry_packets),
              r.telemetry_sha256.empty() ? ("n/a (" + r.telemetry_sha256_reason + ")").c_str() : r.telemetry_sha256.c_str());
}

}  // namespace sil

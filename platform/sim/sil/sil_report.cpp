#include "sil_report.hpp"

#include <cmath>
#include <cstdio>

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
}  // namespace

bool write_report_json(const SilReport& r, const std::string& path, bool with_traces) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "{\n");
  str(f, "scenario", r.scenario);
  std::fprintf(f, "  \"seed\": %llu,\n", static_cast<unsigned long long>(r.seed));
  str(f, "mission", r.mission);
  str(f, "outcome", r.outcome);
  str(f, "autonomy_outcome", r.autonomy_outcome);
  num(f, "touchdown_lateral_err_m", r.touchdown_lateral_err_m);
  boolean(f, "estimate_valid", r.estimate_valid);
  num(f, "estimate_lateral_err_m", r.estimate_lateral_err_m);
  num(f, "estimate_vertical_err_m", r.estimate_vertical_err_m);
  num(f, "platform_height_est_m", r.platform_height_est_m);
  num(f, "platform_height_true_m", r.platform_height_true_m);
  num(f, "touchdown_detect_latency_s", r.touchdown_detect_latency_s);
  boolean(f, "touchdown_detected", r.touchdown_detected);
  boolean(f, "false_touchdown", r.false_touchdown);
  std::fprintf(f, "  \"waypoints\": %u,\n", r.waypoints);
  std::fprintf(f, "  \"waypoints_received\": %u,\n", r.waypoints_received);
  num(f, "first_contact_s", r.first_contact_s);
  num(f, "motor_cut_s", r.motor_cut_s);
  vec3(f, "final_estimate_m", r.final_estimate_m);
  vec3(f, "target_center_m", r.target_center_m);
  vec3(f, "touchdown_pos_m", r.touchdown_pos_m);
  if (r.mission == "ingress") {
    num(f, "opening_width_est_m", r.opening_width_est_m);
    num(f, "opening_width_true_m", r.opening_width_true_m);
    num(f, "opening_height_est_m", r.opening_height_est_m);
    num(f, "opening_height_true_m", r.opening_height_true_m);
    num(f, "opening_center_err_m", r.opening_center_err_m);
    boolean(f, "passed_through", r.passed_through);
    num(f, "min_clearance_m", r.min_clearance_m);
    boolean(f, "collided", r.collided);
    boolean(f, "wall_crossed", r.wall_crossed);
    num(f, "wall_crossing_along_m", r.wall_crossing_offset_m[0]);
    num(f, "wall_crossing_vertical_m", r.wall_crossing_offset_m[1]);
    num(f, "wall_crossing_clearance_m", r.wall_crossing_clearance_m);
  }
  std::fprintf(f, "  \"phases\": [");
  for (std::size_t i = 0; i < r.phases.size(); ++i) {
    std::fprintf(f, "%s{\"t_s\": %.3f, \"mode\": \"%s\", \"wall_s\": %.3f, \"cpu_s\": %.3f}", i ? ", " : "", r.phases[i].t_s,
                 r.phases[i].mode.c_str(), r.phases[i].wall_s, r.phases[i].cpu_s);
  }
  std::fprintf(f, "],\n");
  if (with_traces) {
    std::fprintf(f, "  \"raw_waypoints\": [");
    for (std::size_t i = 0; i < r.raw_waypoints.size(); ++i) {
      const WaypointMark& w = r.raw_waypoints[i];
      std::fprintf(f, "%s[%.3f, %.5f, %.5f, %.5f, %.5f]", i ? ", " : "", w.t_s, w.p_m[0], w.p_m[1], w.p_m[2], w.width_m);
    }
    std::fprintf(f, "],\n");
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
  std::fprintf(f, "  \"telemetry_sha256\": \"%s\"\n}\n", r.telemetry_sha256.c_str());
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
    std::printf("estimate: (%.3f, %.3f, %.3f) m  truth top centre: (%.3f, %.3f, %.3f) m\n", r.final_estimate_m[0],
                r.final_estimate_m[1], r.final_estimate_m[2], r.target_center_m[0], r.target_center_m[1],
                r.target_center_m[2]);
    std::printf("estimate error: lateral %.1f mm, vertical %+.1f mm; platform height est %.3f m, true %.3f m\n",
                r.estimate_lateral_err_m * 1000, r.estimate_vertical_err_m * 1000, r.platform_height_est_m,
                r.platform_height_true_m);
    std::printf("touchdown: lateral error %.1f mm, detected %s, latency %.0f ms after first contact, false %s\n",
                r.touchdown_lateral_err_m * 1000, r.touchdown_detected ? "yes" : "no",
                r.touchdown_detect_latency_s * 1000, r.false_touchdown ? "YES" : "no");
  } else {
    std::printf("opening: width est %.3f m (true %.3f), height est %.3f m (true %.3f), centre error %.1f mm\n",
                r.opening_width_est_m, r.opening_width_true_m, r.opening_height_est_m, r.opening_height_true_m,
                r.opening_center_err_m * 1000);
    std::printf("passed through: %s, min clearance %.3f m, collided: %s\n", r.passed_through ? "yes" : "no",
                r.min_clearance_m, r.collided ? "YES" : "no");
    if (r.wall_crossed) {
      std::printf("wall plane crossed %+.1f mm along the wall, %+.1f mm in height off the opening centre; clearance there %.3f m\n",
                  r.wall_crossing_offset_m[0] * 1000, r.wall_crossing_offset_m[1] * 1000, r.wall_crossing_clearance_m);
    }
  }
  std::printf("outcome: %s (autonomy: %s)\n", r.outcome.c_str(), r.autonomy_outcome.c_str());
  std::printf("time: %.1f s simulated in %.2f s wall (%.0fx)\n", r.sim_time_s, r.wall_time_s,
              r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0);
  std::printf("telemetry: %llu packets, sha256 %s\n", static_cast<unsigned long long>(r.telemetry_packets),
              r.telemetry_sha256.c_str());
}

}  // namespace sil

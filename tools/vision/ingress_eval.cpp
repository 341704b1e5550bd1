// ingress_eval --scenario FILE --views N --seed S [--plain] [--frames K]
// Ingress accuracy of the vision pipeline on the simulated world's renderer (the scenario's own
// wall, opening, room, camera and textures). Each view is a short flight segment in front of
// the target wall: K frames along a random wall-parallel baseline from a random vantage point
// (standoff, along-wall offset that keeps the opening in view, small attitude jitter), fed to
// process_frame() as in flight (tracking, reference selection). The last frame's result is
// scored against the scenario truth. --plain removes every opening from the scene: any
// detection is then a false opening. Prints one JSON object (width/height/centre error
// p50/p95/max, detection fraction, reject counts, false openings).
// --replay POSES flies a recorded run's processed frames instead (tools/vision/
// replay_poses.py); give it a scenario with that run's wall, opening and seeds (campaign --only
// prints the placement) to see the run's per-view edges (--verbose) and images (--dump).
// --baseline-tilt 0 --rise R --along-max A put random views where the refinement sweep flies.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval_core.hpp"
#include "flight_params.hpp"
#include "pipeline.hpp"
#include "renderer.hpp"
#include "scenario.hpp"
#include "sim_camera.hpp"

namespace {

struct Truth {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitX(), normal = Eigen::Vector3d::UnitY();
  double width_m = 0, height_m = 0;
};

Eigen::Quaterniond facing(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

std::string pct_json(const char* name, const std::vector<double>& v) {
  char b[160];
  const double mx = v.empty() ? -1 : *std::max_element(v.begin(), v.end());
  std::snprintf(b, sizeof b, "\"%s\": {\"p50\": %.4f, \"p95\": %.4f, \"max\": %.4f}", name,
                vision::synth::percentile(v, 0.5), vision::synth::percentile(v, 0.95), mx);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ingress opening detection/measurement evaluation on the simulated world"};
  std::string scenario = "tables/scenarios/ingress_60cm.toml", table = "tables/vision.toml";
  int views = 60, frames = 8;
  unsigned seed = 1;
  bool plain = false, verbose = false;
  std::string dump_dir;
  double standoff_lo_m = 1.3, standoff_hi_m = 1.9, view_margin_m = 0.15, roll_max_deg = 0.0;
  double baseline_tilt_max_rad = 0.5, rise_m = 0.0, along_max_m = -1.0;
  app.add_option("--scenario", scenario, "ingress scenario TOML (target wall and opening)");
  app.add_option("--table", table, "vision table for the pipeline parameters");
  app.add_option("--views", views, "number of flight segments")->check(CLI::Range(1, 100000));
  app.add_option("--frames", frames, "frames per segment (tracking)")->check(CLI::Range(2, 20));
  app.add_option("--seed", seed, "random seed");
  app.add_option("--standoff-min", standoff_lo_m, "closest standoff from the wall, m");
  app.add_option("--standoff-max", standoff_hi_m, "farthest standoff, m");
  app.add_option("--view-margin", view_margin_m, "wall kept in view beside the opening, m");
  app.add_option("--roll-deg", roll_max_deg,
                 "extra roll of each view, uniform in +-this (deg): a quadrotor rolls 10-17 deg starting or stopping a leg");
  app.add_option("--baseline-tilt", baseline_tilt_max_rad,
                 "largest tilt of the baseline from horizontal, rad (0: level, as the refinement sweep flies)")
      ->check(CLI::Range(0.0, 1.6));
  app.add_option("--rise", rise_m, "vantage height above the opening's centre, m (added to the +-0.08 m jitter)");
  app.add_option("--along-max", along_max_m, "largest vantage offset along the wall from the opening's centre, m (-1: whatever keeps it in view)");
  std::string replay;
  app.add_option("--replay", replay,
                 "fly these frames instead of random views: one line per processed frame, 't_us x y z qw qx qy qz' "
                 "(the body pose at exposure, world; tools/vision/replay_poses.py extracts them from a campaign --record run); "
                 "every valid result is scored");
  app.add_flag("--plain", plain, "remove every opening: any detection is a false opening");
  app.add_flag("--verbose", verbose, "per-view line on stderr");
  app.add_option("--dump", dump_dir, "write each view's diagnostic image (features, aim) into this directory");
  CLI11_PARSE(app, argc, argv);

  static sim::Scenario sc;
  const sim::ScenarioError se = sim::load_scenario_file(scenario, sc);
  if (!se.ok) { std::fprintf(stderr, "ingress_eval: %s: %s\n", scenario.c_str(), se.text().c_str()); return 2; }
  const int wi = sim::find_wall(sc, sc.mission.target_wall);
  if (sc.mission.kind != sim::MissionKind::kIngress || wi < 0) {
    std::fprintf(stderr, "ingress_eval: %s is not an ingress scenario with a target wall\n", scenario.c_str());
    return 2;
  }
  const sim::WallSpec& ws = sc.scene.walls[static_cast<std::size_t>(wi)];
  const double yaw = ws.yaw_deg * M_PI / 180.0;
  Truth tr;
  tr.axis = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  tr.normal = Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0.0);
  const bool has_opening = !ws.openings.empty() && sc.mission.target_opening >= 0 &&
                           static_cast<std::size_t>(sc.mission.target_opening) < ws.openings.size();
  // Vantage geometry around the opening (or, on a plain wall, around the mission's search centre).
  double open_w = 0.6, open_h = 0.6;
  if (has_opening) {
    const sim::OpeningSpec& op = ws.openings[static_cast<std::size_t>(sc.mission.target_opening)];
    tr.centre = Eigen::Vector3d(ws.center_xy_m[0], ws.center_xy_m[1], ws.base_z_m + op.center_m[1]) + op.center_m[0] * tr.axis;
    tr.width_m = open_w = op.size_m[0];
    tr.height_m = open_h = op.size_m[1];
  } else {
    tr.centre = Eigen::Vector3d(ws.center_xy_m[0], ws.center_xy_m[1], sc.mission.takeoff_altitude_m);
  }
  if (plain)
    for (sim::WallSpec& w : sc.scene.walls) w.openings.clear();
  // The camera faces the wall along -normal or +normal: whichever side the search centre is on.
  const Eigen::Vector3d sc_xy(sc.mission.search_center_xy_m[0], sc.mission.search_center_xy_m[1], tr.centre.z());
  const double side = (sc_xy - tr.centre).dot(tr.normal) >= 0 ? 1.0 : -1.0;
  const Eigen::Vector3d out_n = side * tr.normal;  // from the wall towards the vehicle
  const double face_yaw = std::atan2(-out_n.y(), -out_n.x());

  static sim::Renderer simr;
  std::string rerr;
  if (!simr.init(sc, &rerr)) { std::fprintf(stderr, "ingress_eval: renderer: %s\n", rerr.c_str()); return 2; }
  vision::VisionParams p;
  std::string table_err;
  if (!vision::load_flight_params(table, p, table_err)) {
    std::fprintf(stderr, "ingress_eval: %s\n", table_err.c_str());
    return 2;
  }
  vision::CameraModel& c = p.camera;
  vision::synth::camera_from_scenario(sc.camera, c);
  static vision::VisionPipeline pipe;  // large: not on the stack
  if (!pipe.init(p, vision::Mode::kIngress)) { std::fprintf(stderr, "ingress_eval: pipeline init failed\n"); return 2; }
  const double tan_h = 0.5 * c.width / c.fx;

  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0), U01(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<double> e_w, e_h, e_c, e_c_lat, e_depth;
  int detected = 0, sized = 0, false_openings = 0;
  double rejects[vision::kRejectCount] = {};
  cv::Mat img(simr.height(), simr.width(), CV_8U);
  std::uint32_t frame_index = 0;
  // Scores one result against the truth (the last frame's pose): the per-view line, the error lists.
  const auto score = [&](int v, double d, const vision::VisionResult& r, const vision::VehiclePose& last_truth) {
    if (!dump_dir.empty()) {
      cv::Mat diag(img.size(), CV_8UC3);
      if (pipe.draw_diagnostic(img, diag)) {
        if (r.valid) cv::rectangle(diag, cv::Point2d(r.box.left_px, r.box.top_px), cv::Point2d(r.box.right_px, r.box.bottom_px), cv::Scalar(0, 255, 255), 1);
        (void)cv::imwrite(dump_dir + "/view_" + std::to_string(v) + ".png", diag);
      }
    }
    if (!r.valid) {
      rejects[static_cast<int>(r.reason)] += 1;
      if (verbose) std::fprintf(stderr, "view %d d=%.2f reject %s\n", v, d, vision::to_string(r.reason));
      return;
    }
    ++detected;
    if (plain || !has_opening) { ++false_openings; return; }
    const bool both = r.width_valid && r.height_valid;
    if (verbose) {
      // Truth for the diagnosis: the true edges projected into the last frame (pixel error of
      // each edge, apart from depth), and the signed centre error along the wall normal
      // (+: the estimate is in front of the wall, towards the camera) and in the wall plane.
      const auto px_of = [&](const Eigen::Vector3d& X_w) {
        const Eigen::Vector3d X_c = vision::world_to_cam(last_truth, c, X_w);
        const vision::Point2 q = vision::project_normalised(c, X_c.x() / X_c.z(), X_c.y() / X_c.z());
        // The box is in upright pixels when the detector turned the image (roll).
        const double cr = std::cos(r.box.roll_rad), sr = std::sin(r.box.roll_rad);
        const double dx = q.x - r.box.roll_cx_px, dy = q.y - r.box.roll_cy_px;
        return r.box.roll_rad == 0.0 ? q
                                     : vision::Point2{r.box.roll_cx_px + cr * dx + sr * dy, r.box.roll_cy_px - sr * dx + cr * dy};
      };
      const Eigen::Vector3d up(0, 0, 1);
      // The wall axis runs to the camera's left or right depending on the side it faces.
      const double ax_sign = px_of(tr.centre + 0.1 * tr.axis).x > px_of(tr.centre).x ? 1.0 : -1.0;
      const double tl = px_of(tr.centre - ax_sign * 0.5 * tr.width_m * tr.axis).x;
      const double tr_ = px_of(tr.centre + ax_sign * 0.5 * tr.width_m * tr.axis).x;
      const double tt = px_of(tr.centre + 0.5 * tr.height_m * up).y, tb = px_of(tr.centre - 0.5 * tr.height_m * up).y;
      const Eigen::Vector3d dc = r.waypoint_w - tr.centre;
      std::fprintf(stderr,
                   "view %d d=%.2f base=%.3f w=%.4f h=%.4f edges=%d%d box=[%.1f %.1f %.1f %.1f] edge_err_px=[%+.1f %+.1f %+.1f %+.1f] "
                   "c_err_mm normal=%+.1f along=%+.1f z=%+.1f n_wall=%d n_out=%d\n",
                   v, d, r.baseline_m, r.opening_width_m, r.opening_height_m, r.width_valid, r.height_valid, r.box.left_px,
                   r.box.right_px, r.box.top_px, r.box.bottom_px, r.box.left_px - tl, r.box.right_px - tr_, r.box.top_px - tt,
                   r.box.bottom_px - tb, 1e3 * dc.dot(out_n), 1e3 * dc.dot(ax_sign * tr.axis), 1e3 * dc.z(), r.n_plane1_inliers,
                   r.n_plane2_inliers);
    }
    if (!both) return;
    ++sized;
    e_w.push_back(std::fabs(r.opening_width_m - tr.width_m));
    e_h.push_back(std::fabs(r.opening_height_m - tr.height_m));
    const Eigen::Vector3d dc = r.waypoint_w - tr.centre;
    e_c.push_back(dc.norm());
    e_c_lat.push_back((dc - dc.dot(tr.normal) * tr.normal).norm());
    e_depth.push_back(std::fabs(dc.dot(tr.normal)));
  };
  if (!replay.empty()) {
    // A recorded flight's processed frames, in order, through one pipeline (tracking and
    // reference selection as in flight): each rendered at its pose, which is also the pose given.
    std::FILE* f = std::fopen(replay.c_str(), "r");
    if (f == nullptr) { std::fprintf(stderr, "ingress_eval: cannot read %s\n", replay.c_str()); return 2; }
    pipe.reset();
    int n = 0;
    unsigned long long t_us = 0;
    vision::VehiclePose pose;
    double x, y, z, qw, qx, qy, qz;
    while (n < 100000 && std::fscanf(f, "%llu %lf %lf %lf %lf %lf %lf %lf", &t_us, &x, &y, &z, &qw, &qx, &qy, &qz) == 8) {
      pose.p_w = Eigen::Vector3d(x, y, z);
      pose.q_wb = Eigen::Quaterniond(qw, qx, qy, qz).normalized();
      // The simulated camera's frame number at that time (its noise draw): frame k + 1 is taken
      // at the first step past k / rate_hz.
      frame_index = static_cast<std::uint32_t>(std::floor(static_cast<double>(t_us) * sc.camera.rate_hz / 1e6)) + 1;
      if (!simr.render_body(pose.q_wb.toRotationMatrix(), pose.p_w, sc.camera.exposure_us, frame_index, img.data, img.total()))
        img.setTo(0);
      const vision::FrameIn fi{&img, static_cast<std::uint64_t>(t_us), pose, true};
      const vision::VisionResult r = pipe.process_frame(fi);
      score(n++, std::fabs((pose.p_w - tr.centre).dot(out_n)), r, pose);
    }
    std::fclose(f);
    if (n == 0) { std::fprintf(stderr, "ingress_eval: %s: no frames\n", replay.c_str()); return 2; }
    views = n;  // the random views are not flown
  }
  for (int v = 0; v < views && replay.empty(); ++v) {
    const double d = standoff_lo_m + (standoff_hi_m - standoff_lo_m) * U01(rng);
    double cap = std::max(0.0, d * tan_h - 0.5 * open_w - view_margin_m);
    if (along_max_m >= 0) cap = std::min(cap, along_max_m);
    const Eigen::Vector3d p0 = tr.centre + d * out_n + cap * U(rng) * tr.axis + Eigen::Vector3d(0, 0, rise_m + 0.08 * U(rng));
    // Baseline in the wall plane, mostly horizontal (the refinement sweep), a little depth.
    // (The draws are the same whatever the options: a seed keeps its views.)
    const double b = 0.15 + 0.15 * U01(rng), ang = baseline_tilt_max_rad * U(rng), sgn = U(rng) >= 0 ? 1.0 : -1.0;
    const Eigen::Vector3d dp = b * (sgn * std::cos(ang) * tr.axis + std::sin(ang) * Eigen::Vector3d::UnitZ()) + 0.02 * U(rng) * out_n;
    const double y0 = face_yaw + 0.03 * U(rng), p_0 = 0.03 * U(rng);
    double r0 = 0.03 * U(rng);
    if (roll_max_deg > 0) r0 += roll_max_deg * M_PI / 180.0 * U(rng);  // drawn only when asked: old seeds keep their views
    pipe.reset();
    vision::VisionResult r;
    vision::VehiclePose last_truth;
    for (int k = 0; k < frames; ++k) {  // bounded: one segment
      const double f = static_cast<double>(k) / (frames - 1);
      vision::VehiclePose truth;
      truth.p_w = p0 + (f - 0.5) * dp;  // the segment is centred on the vantage point
      truth.q_wb = facing(y0 + 0.01 * f, p_0 + 0.01 * U(rng), r0 + 0.01 * U(rng));
      if (!simr.render_body(truth.q_wb.toRotationMatrix(), truth.p_w, sc.camera.exposure_us, frame_index++, img.data,
                            img.total()))
        img.setTo(0);
      last_truth = truth;
      vision::VehiclePose meas = truth;
      meas.p_w += sc.pose.position_noise_m * Eigen::Vector3d(N(rng), N(rng), N(rng));
      const Eigen::Vector3d w = sc.pose.attitude_noise_rad * Eigen::Vector3d(N(rng), N(rng), N(rng));
      meas.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitZ())) *
                  truth.q_wb;
      vision::FrameIn fi{&img, static_cast<std::uint64_t>(k) * 33333u, meas, true};
      r = pipe.process_frame(fi);
    }
    score(v, d, r, last_truth);
  }
  std::string rej;
  for (int i = 1; i < vision::kRejectCount; ++i) {
    if (rejects[i] == 0) continue;
    char b[64];
    std::snprintf(b, sizeof b, "%s\"%s\": %d", rej.empty() ? "" : ", ", vision::to_string(static_cast<vision::Reject>(i)),
                  static_cast<int>(rejects[i]));
    rej += b;
  }
  std::printf("{\"scenario\": \"%s\", \"plain\": %s, \"views\": %d, \"frames\": %d, \"seed\": %u, "
              "\"opening_true_m\": [%.3f, %.3f], \"detection_fraction\": %.4f, \"sized_fraction\": %.4f, "
              "\"false_openings\": %d,\n %s,\n %s,\n %s,\n %s,\n %s,\n \"rejects\": {%s}}\n",
              scenario.c_str(), plain ? "true" : "false", views, frames, seed, tr.width_m, tr.height_m,
              static_cast<double>(detected) / views, static_cast<double>(sized) / views, false_openings,
              pct_json("width_err_m", e_w).c_str(), pct_json("height_err_m", e_h).c_str(),
              pct_json("centre_err_m", e_c).c_str(), pct_json("centre_in_wall_err_m", e_c_lat).c_str(),
              pct_json("centre_depth_err_m", e_depth).c_str(), rej.c_str());
  return 0;
}

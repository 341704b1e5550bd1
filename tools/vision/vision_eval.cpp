// vision_eval --scenario FILE --pairs N --seed S
// Renders N frame pairs from random vantage points 1-2 m above the floor around the platform
// and prints, for the full pipeline (two homographies aligned) and for the single-homography
// variant without alignment, the waypoint and platform-height errors as JSON.
#include <chrono>
#include <cmath>
#include <random>
#include <cstdio>
#include <vector>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include "eval_core.hpp"
#include "flight_params.hpp"
#ifdef VISION_HAVE_SIM
#include "renderer.hpp"
#include "scenario.hpp"
#include "sim_camera.hpp"
#endif

namespace {
// Track mode: straight passes at constant speed and height with a level camera. For every
// valid waypoint: its offset from the true top centre against the camera's offset, and the
// footprint the aim point came from. A least-squares slope of the first on the second says
// whether the aim point follows the camera (a partial footprint on the camera's side).
int run_track(const vision::VisionParams& p, vision::synth::PairGenerator& gen, int passes, double speed_mps,
              double radius_m, double height_m, double rate_hz, unsigned seed, bool verbose) {
  vision::VisionPipeline pipe;
  if (!pipe.init(p, vision::Mode::kLanding)) {
    std::fprintf(stderr, "vision_eval: pipeline init failed\n");
    return 2;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  const Eigen::Vector2d c(gen.spec.cx_m, gen.spec.cy_m);
  std::vector<double> off, lat_h;
  double sxx = 0, sxy = 0, syy = 0, syx = 0;  // slope sums (x on x, y on y)
  int frames = 0, valid = 0, rejects[vision::kRejectCount] = {};
  for (int k = 0; k < passes; ++k) {
    pipe.reset();
    const double r0 = radius_m * U(rng), a0 = 2 * M_PI * U(rng), dir = 2 * M_PI * U(rng);
    const Eigen::Vector2d start = c + r0 * Eigen::Vector2d(std::cos(a0), std::sin(a0)) -
                                  0.75 * speed_mps * Eigen::Vector2d(std::cos(dir), std::sin(dir));
    // Long enough for the reference-frame rule's baseline at slow speeds (>= 0.3 m of travel).
    const int n_frames = std::max(static_cast<int>(1.5 * rate_hz), static_cast<int>(rate_hz * 0.3 / speed_mps) + 15);
    for (int f = 0; f < n_frames; ++f) {
      const double t_s = f / rate_hz;
      vision::VehiclePose v;
      const Eigen::Vector2d xy = start + speed_mps * t_s * Eigen::Vector2d(std::cos(dir), std::sin(dir));
      v.p_w = Eigen::Vector3d(xy.x(), xy.y(), gen.spec.height_m + height_m);
      vision::VehiclePose m = v;
      m.p_w += gen.pose_noise_m * Eigen::Vector3d(N(rng), N(rng), N(rng));
      const cv::Mat img = gen.render_fn ? gen.render_fn(v, gen.frame_counter++) : cv::Mat();
      if (img.empty()) return 2;
      vision::FrameIn in{&img, static_cast<std::uint64_t>(t_s * 1e6), m, true};
      const vision::VisionResult r = pipe.process_frame(in);
      ++frames;
      if (!r.valid) { ++rejects[static_cast<int>(r.reason)]; continue; }
      ++valid;
      const Eigen::Vector2d e = r.waypoint_w.head<2>() - c, cam = v.p_w.head<2>() - c;
      off.push_back(e.norm());
      lat_h.push_back(r.platform_height_m - gen.spec.height_m);
      sxx += cam.x() * cam.x(); sxy += cam.x() * e.x(); syy += cam.y() * cam.y(); syx += cam.y() * e.y();
      if (verbose) {
        const vision::PlatformFootprint& fp = pipe.last_footprint();
        std::fprintf(stderr, "pass %d frame %d off=(%+.4f %+.4f) cam=(%+.3f %+.3f) n2=%d base=%.3f fp=%.3fx%.3f yaw=%.1f"
                     " dh=%+.4f\n", k, f, e.x(), e.y(), cam.x(), cam.y(), r.n_plane2_inliers, r.baseline_m, fp.length_m,
                     fp.width_m, fp.yaw_rad * 180 / M_PI, r.platform_height_m - gen.spec.height_m);
      }
    }
  }
  std::printf("{\"mode\": \"track\", \"passes\": %d, \"speed_mps\": %.3f, \"frames\": %d, \"valid\": %d, "
              "\"centre_offset_m\": {\"p50\": %.4f, \"p95\": %.4f}, \"height_err_m\": {\"p50\": %.4f}, "
              "\"slope_on_camera_offset\": [%.3f, %.3f], \"rejects\": {",
              passes, speed_mps, frames, valid, vision::synth::percentile(off, 0.5), vision::synth::percentile(off, 0.95),
              vision::synth::percentile(lat_h, 0.5), sxx > 0 ? sxy / sxx : 0.0, syy > 0 ? syx / syy : 0.0);
  bool first = true;
  for (int i = 1; i < vision::kRejectCount; ++i) {
    if (rejects[i] == 0) continue;
    std::printf("%s\"%s\": %d", first ? "" : ", ", vision::to_string(static_cast<vision::Reject>(i)), rejects[i]);
    first = false;
  }
  std::printf("}}\n");
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vision pipeline evaluation on rendered pairs"};
  std::string scenario = "tables/scenarios/landing_a.toml";
  int pairs = 50;
  unsigned seed = 1;
  app.add_option("--scenario", scenario, "scenario TOML (platform size from [platform] or the file name)");
  app.add_option("--pairs", pairs, "number of pairs")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "random seed");
  bool verbose = false;
  double ransac_px = -1, resp_thr = -1;
  std::string table = "tables/vision.toml";
  app.add_option("--table", table, "vision table: the pipeline parameters the flight uses (options below override)")
      ->capture_default_str();
  std::string detector;
  app.add_option("--detector", detector, "override the table's detector: censure | orb | fast")
      ->check(CLI::IsMember({"censure", "orb", "fast"}));
  int max_features = -1, min_platform = -1;
  app.add_option("--ransac-px", ransac_px, "override RANSAC threshold (px)");
  app.add_option("--max-features", max_features, "override features per frame");
  app.add_option("--min-platform", min_platform, "override min platform inliers");
  app.add_option("--response-threshold", resp_thr, "override detector threshold");
  app.add_flag("--verbose", verbose, "per-pair diagnostics on stderr");
  int track = 0;
  double track_speed = 0.25;
  app.add_option("--track", track,
                 "instead of pairs: N straight camera passes through process_frame (the SIL path: "
                 "tracking, reference-frame rule, tables/vision.toml tracker and edge keys), 1 m above the top")
      ->check(CLI::Range(0, 10000));
  app.add_option("--track-speed", track_speed, "track mode: camera speed (m/s)");
  double edge_margin = -1, track_radius = 0.35, track_height = 1.0, track_rate = 30.0;
  app.add_option("--track-rate", track_rate, "track mode: frames processed per second (vision process_rate_hz)")
      ->check(CLI::Range(1.0, 60.0))->capture_default_str();
  app.add_option("--track-height", track_height, "track mode: camera height above the top (m)")->capture_default_str();
  app.add_option("--track-radius", track_radius, "track mode: passes go through a point this far (max, m) from the centre")
      ->capture_default_str();
  app.add_option("--edge-margin", edge_margin, "override landing.min_edge_margin_px (px)");
  double max_baseline = -1;
  app.add_option("--max-baseline", max_baseline, "override tracker.max_baseline_m (m, 0 = no cap)");
  CLI11_PARSE(app, argc, argv);

  const std::string stem = std::filesystem::path(scenario).stem().string();
  vision::synth::PlatformSpec spec = vision::synth::platform_for(stem);
  std::string source = "built-in paper platform for '" + stem + "'";
  // Platform geometry from the scenario file when it has one (keys of the sim engineer's schema).
  if (std::filesystem::exists(scenario)) {
    try {
      const toml::table t = toml::parse_file(scenario);
      if (auto pl = t["platform"].as_table()) {
        const double sx = (*pl)["size_x_m"].value_or((*pl)["length_m"].value_or(spec.sx_m));
        const double sy = (*pl)["size_y_m"].value_or((*pl)["width_m"].value_or(spec.sy_m));
        const double h = (*pl)["height_m"].value_or(spec.height_m);
        spec.sx_m = sx; spec.sy_m = sy; spec.height_m = h;
        source = "scenario file [platform]";
      }
    } catch (const toml::parse_error& e) {
      std::fprintf(stderr, "vision_eval: cannot parse %s: %s (using built-in platform)\n", scenario.c_str(), e.what());
    }
  }
  vision::synth::PairGenerator gen(spec, seed);
  std::string renderer = "vision_synth ray caster (built-in platform)";
#ifdef VISION_HAVE_SIM
  // The simulated world's renderer and the scenario's own box, camera and textures.
  static sim::Scenario sc;
  static sim::Renderer simr;
  static std::vector<std::uint8_t> buf;
  const sim::ScenarioError se = sim::load_scenario_file(scenario, sc);
  std::string rerr;
  if (se.ok && simr.init(sc, &rerr)) {
    const int bi = sim::find_box(sc, sc.mission.target_box);
    if (bi >= 0) {
      const sim::BoxSpec& b = sc.scene.boxes[static_cast<std::size_t>(bi)];
      spec.cx_m = b.center_xy_m[0];
      spec.cy_m = b.center_xy_m[1];
      spec.sx_m = b.size_m[0];
      spec.sy_m = b.size_m[1];
      spec.height_m = b.base_z_m + b.size_m[2];
      gen.spec = spec;
    }
    vision::synth::camera_from_scenario(sc.camera, gen.cam);
    buf.resize(simr.frame_bytes());
    gen.render_fn = [&](const vision::VehiclePose& v, unsigned k) {
      cv::Mat img(simr.height(), simr.width(), CV_8U);
      if (!simr.render_body(v.q_wb.toRotationMatrix(), v.p_w, sc.camera.exposure_us, k, img.data, img.total()))
        img.setTo(0);
      return img;
    };
    renderer = "sim::Renderer";
    source = "scenario file (sim)";
  } else {
    std::fprintf(stderr, "vision_eval: scenario %s not usable by sim::Renderer (%s%s); using the built-in renderer\n",
                 scenario.c_str(), se.text().c_str(), rerr.c_str());
  }
#endif
  if (gen.scene.textures.empty() || gen.scene.textures[0].empty()) {
    std::fprintf(stderr, "vision_eval: textures missing (install opencv-doc)\n");
    return 2;
  }
  vision::VisionParams p;
  std::string table_err;
  if (!vision::load_flight_params(table, p, table_err)) {
    std::fprintf(stderr, "vision_eval: %s\n", table_err.c_str());
    return 2;
  }
  p.camera = gen.cam;
  if (ransac_px > 0) p.ransac.threshold_px = ransac_px;
  if (!detector.empty()) {
    p.detector.kind = detector == "orb"    ? vision::DetectorKind::kOrb
                      : detector == "fast" ? vision::DetectorKind::kFast
                                           : vision::DetectorKind::kCenSurE;
    p.descriptor = detector == "orb" ? vision::DescriptorKind::kOrb : vision::DescriptorKind::kRingBinary;
  }
  if (edge_margin >= 0) p.landing.min_edge_margin_px = edge_margin;
  if (max_baseline >= 0) p.tracker.max_baseline_m = max_baseline;
  if (detector.empty()) {  // the report names the detector that ran
    detector = p.detector.kind == vision::DetectorKind::kOrb    ? "orb"
               : p.detector.kind == vision::DetectorKind::kFast ? "fast"
                                                                : "censure";
  }
  if (max_features > 0) p.detector.max_features = max_features;
  if (min_platform > 0) p.landing.min_platform_inliers = min_platform;
  if (resp_thr > 0) p.detector.response_threshold = static_cast<float>(resp_thr);
  if (track > 0) {
    return run_track(p, gen, track, track_speed, track_radius, track_height, track_rate, seed, verbose);
  }
  vision::VisionPipeline pipe;
  if (!pipe.init(p, vision::Mode::kLanding)) {
    std::fprintf(stderr, "vision_eval: pipeline init failed\n");
    return 2;
  }
  vision::synth::ErrStats full, single;
  std::vector<double> pair_ms;
  full.centre_xy = single.centre_xy = Eigen::Vector2d(gen.spec.cx_m, gen.spec.cy_m);
  for (int i = 0; i < pairs; ++i) {
    const vision::synth::RenderedPair rp = gen.next();
    vision::FrameIn a{&rp.img1, 0, rp.meas1, true}, b{&rp.img2, 100000, rp.meas2, true};
    vision::VisionResult ra, rs;
    const auto t0 = std::chrono::steady_clock::now();
    ra = pipe.process_pair(a, b, true);
    const auto t1 = std::chrono::steady_clock::now();
    pair_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    {
      vision::VisionResult tmp;
      pipe.process_pair_both(a, b, tmp, rs);
    }
    vision::synth::add_result(ra, rp, gen.cam, spec.height_m, full);
    if (verbose) {
      // Waypoint to the true top centre (the aim point's bias), and where the camera was.
      const Eigen::Vector2d c_off = ra.waypoint_w.head<2>() - full.centre_xy;
      const Eigen::Vector2d cam_off = rp.pose2.p_w.head<2>() - full.centre_xy;
      std::fprintf(stderr, "pair %d valid=%d reason=%s m=%d n1=%d n2=%d base=%.3f h=%.4f err_h=%.4f rms=%.2e->%.2e rot=%.4f"
                   " centre_off=(%+.4f %+.4f) cam_off=(%+.3f %+.3f %.2f)\n", i,
                   ra.valid, vision::to_string(ra.reason), ra.n_matches, ra.n_plane1_inliers, ra.n_plane2_inliers,
                   ra.baseline_m, ra.platform_height_m, ra.platform_height_m - spec.height_m, ra.align_rms_before,
                   ra.align_rms_after, ra.rot_err_rad, c_off.x(), c_off.y(), cam_off.x(), cam_off.y(), rp.pose2.p_w.z());
    }
    vision::synth::add_result(rs, rp, gen.cam, spec.height_m, single);
  }
  std::printf("{\"scenario\": \"%s\", \"platform_source\": \"%s\", \"renderer\": \"%s\", "
              "\"platform_m\": [%.3f, %.3f, %.3f], \"pairs\": %d, \"seed\": %u, \"detector\": \"%s\", "
              "\"pair_ms_p50\": %.2f,\n \"full\": %s,\n \"single\": %s}\n",
              scenario.c_str(), source.c_str(), renderer.c_str(), spec.sx_m, spec.sy_m, spec.height_m, pairs, seed,
              detector.c_str(), vision::synth::percentile(pair_ms, 0.5), vision::synth::stats_json(full).c_str(), vision::synth::stats_json(single).c_str());
  return 0;
}

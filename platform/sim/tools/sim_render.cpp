// sim_render: renders one camera frame of a scenario from a vehicle body pose.
//   sim_render --scenario FILE --pose x,y,z,roll,pitch,yaw --out frame.png
// Pose: world frame (z up), metres and degrees (ZYX Euler); the camera mount applies.
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "renderer.hpp"
#include "scenario.hpp"

namespace {

bool parse_pose(const std::string& text, double v[6]) {
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    if (n >= 6) return false;
    try {
      std::size_t used = 0;
      v[n] = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v[n])) return false;
    } catch (...) {
      return false;
    }
    ++n;
  }
  return n == 6;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Render one simulated camera frame from a vehicle pose"};
  std::string scenario_path, pose_text, out_path;
  double exposure_us = 0.0;
  unsigned frame = 0;
  bool no_noise = false;
  app.add_option("--scenario", scenario_path, "scenario TOML file")->required();
  app.add_option("--pose", pose_text, "x,y,z,roll,pitch,yaw: body pose, world frame, metres and degrees")->required();
  app.add_option("--out", out_path, "output image (PNG)")->required();
  app.add_option("--exposure-us", exposure_us, "exposure (default: the scenario's nominal)");
  app.add_option("--frame", frame, "frame index (selects the noise pattern)");
  app.add_flag("--no-noise", no_noise, "switch sensor noise off");
  CLI11_PARSE(app, argc, argv);

  double p[6];
  if (!parse_pose(pose_text, p)) {
    std::fprintf(stderr, "sim_render: --pose must be six numbers x,y,z,roll,pitch,yaw (got '%s')\n", pose_text.c_str());
    return 2;
  }
  sim::Scenario sc;
  const sim::ScenarioError err = sim::load_scenario_file(scenario_path, sc);
  if (!err.ok) {
    std::fprintf(stderr, "sim_render: scenario rejected: %s\n", err.text().c_str());
    return 2;
  }
  sim::Renderer r;
  std::string msg;
  if (!r.init(sc, &msg)) {
    std::fprintf(stderr, "sim_render: renderer init failed: %s\n", msg.c_str());
    return 2;
  }
  r.set_noise_enabled(!no_noise);
  const double d2r = M_PI / 180.0;
  const Eigen::Matrix3d R_wb = sim::rotation_from_euler_zyx(p[3] * d2r, p[4] * d2r, p[5] * d2r);
  std::vector<std::uint8_t> img(r.frame_bytes());
  const double e = exposure_us > 0.0 ? exposure_us : sc.camera.exposure_us;
  if (!r.render_body(R_wb, Eigen::Vector3d(p[0], p[1], p[2]), e, frame, img.data(), img.size())) {
    std::fprintf(stderr, "sim_render: render failed\n");
    return 1;
  }
  cv::Mat m(r.height(), r.width(), CV_8UC1, img.data());
  bool ok = false;
  try {
    ok = cv::imwrite(out_path, m);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "sim_render: %s\n", ex.what());
  }
  if (!ok) {
    std::fprintf(stderr, "sim_render: cannot write '%s'\n", out_path.c_str());
    return 1;
  }
  std::printf("sim_render: wrote %s (%dx%d)\n", out_path.c_str(), r.width(), r.height());
  return 0;
}

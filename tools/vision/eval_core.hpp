// Evaluation of the landing/ingress pipeline on rendered pairs from random vantage points.
// Shared by vision_eval, the unit tests and the benchmark.
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "pipeline.hpp"
#include "synth_scene.hpp"

namespace vision::synth {

struct PlatformSpec {
  std::string name = "landing_a";
  double sx_m = 0.432, sy_m = 0.279, height_m = 0.109;
  double cx_m = 0.0, cy_m = 0.0;
};
// Paper's platforms a/b/c by scenario name (file stem); unknown names give landing_a.
PlatformSpec platform_for(const std::string& scenario_name);

struct RenderedPair {
  cv::Mat img1, img2;
  VehiclePose pose1, pose2;      // true poses
  VehiclePose meas1, meas2;      // pose-source measurements (noisy)
};

struct PairGenerator {
  PlatformSpec spec;
  CameraModel cam;
  Scene scene;
  std::mt19937 rng;
  double pose_noise_m = 0.0005;
  double pose_noise_rad = 0.002;
  double img_noise = 1.5;
  // Optional external renderer (sim::Renderer in vision_eval); empty: the built-in ray caster.
  std::function<cv::Mat(const VehiclePose&, unsigned frame_index)> render_fn;
  unsigned frame_counter = 0;
  explicit PairGenerator(const PlatformSpec& s, unsigned seed);
  RenderedPair next();
};

struct ErrStats {
  std::vector<double> lateral, vertical, height;
  std::vector<double> centre_offset;  // waypoint to the platform top centre, horizontal
  Eigen::Vector2d centre_xy = Eigen::Vector2d::Zero();
  int pairs = 0, valid = 0;
  double reject_counts[kRejectCount] = {};
};
// Truth point: the ray through the result's aim pixel intersected with the true platform top.
bool add_result(const VisionResult& r, const RenderedPair& p, const CameraModel& cam, double platform_h_m, ErrStats& st);
double percentile(std::vector<double> v, double q);
std::string stats_json(const ErrStats& st);

// Default camera for evaluation: 640x480, fx = fy = 420 px, down mount, 5 cm lever arm below.
CameraModel eval_camera();

}  // namespace vision::synth

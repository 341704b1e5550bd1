// A small ray-cast renderer of textured planar rectangles, used by the vision unit tests,
// the benchmark and vision_eval when no sim::Renderer is available. Not flight code: it
// allocates freely. Textures are real photographs (opencv-doc), mirrored to tile.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "camera_geometry.hpp"

namespace vision::synth {

struct Quad {
  Eigen::Vector3d origin;     // world, m
  Eigen::Vector3d u, v;       // unit edge directions
  double su_m = 1, sv_m = 1;  // extents along u and v
  int texture = 0;            // index into Scene::textures
  double texel_m = 0.002;     // metres per texture pixel
  bool has_hole = false;      // rectangular hole [hu0,hu1] x [hv0,hv1] in (u, v) metres
  double hu0 = 0, hu1 = 0, hv0 = 0, hv1 = 0;
};

struct Scene {
  std::vector<cv::Mat> textures;  // CV_32F grey
  std::vector<Quad> quads;
  // landing truth
  Eigen::Vector3d platform_centre_w = Eigen::Vector3d::Zero();
  double platform_height_m = 0;
  double platform_sx_m = 0, platform_sy_m = 0;
  // ingress truth (wall plane x = wall_x_m, facing -x)
  double wall_x_m = 0;
  double opening_y0_m = 0, opening_y1_m = 0, opening_z0_m = 0, opening_z1_m = 0;
};

// Loads a photo from opencv-doc's example data as a float grey texture. Empty on failure.
cv::Mat load_texture(const std::string& name);
// Floor plus a box platform (top and four sides) centred at (cx, cy).
Scene landing_scene(double cx, double cy, double sx_m, double sy_m, double height_m);
// A wall at x = wall_x facing -x with a rectangular opening, and a back wall behind it.
Scene ingress_scene(double wall_x, double y0, double y1, double z0, double z1, bool with_opening);

struct RenderOptions {
  double noise_sigma = 1.5;  // grey levels
  int supersample = 2;       // per axis
  unsigned seed = 1;
  double gain = 1.0;
};
// Renders the camera view from the vehicle pose into an 8-bit image (cam.width x cam.height).
cv::Mat render(const Scene& s, const CameraModel& cam, const VehiclePose& pose, const RenderOptions& opt);

// Down and forward camera mounts (conventions.md).
void set_down_mount(CameraModel& cam, double lever_x_m, double lever_y_m, double lever_z_m);
void set_forward_mount(CameraModel& cam, double lever_x_m, double lever_y_m, double lever_z_m);

}  // namespace vision::synth

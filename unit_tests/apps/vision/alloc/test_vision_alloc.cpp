// No heap allocation per frame after warm-up: process_frame (landing) on rendered frames,
// counted by the framework's allocation probe (global operator new hook).
#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <vector>

#include "alloc_probe.hpp"
#include "eval_core.hpp"
#include "pipeline.hpp"

TEST_GROUP(VisionAlloc){};

TEST(VisionAlloc, ProcessFrameDoesNotAllocateAfterWarmUp) {
  if (!fsw::test::AllocProbe::enabled()) return;  // sanitizer builds replace the allocator
  const vision::synth::PlatformSpec spec = vision::synth::platform_for("landing_a");
  const vision::CameraModel cam = vision::synth::eval_camera();
  const vision::synth::Scene scene = vision::synth::landing_scene(0, 0, spec.sx_m, spec.sy_m, spec.height_m);
  vision::synth::RenderOptions o;
  o.supersample = 1;
  std::vector<cv::Mat> frames;
  std::vector<vision::VehiclePose> poses;
  for (int i = 0; i < 10; ++i) {
    vision::VehiclePose v;
    v.p_w = Eigen::Vector3d(-0.15 + 0.03 * i, 0.05, 1.4);
    v.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
    o.seed = 20 + i;
    frames.push_back(vision::synth::render(scene, cam, v, o));
    poses.push_back(v);
  }
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.history = 8;
  p.tracker.min_baseline_m = 0.1;
  vision::VisionPipeline pipe;
  CHECK(pipe.init(p, vision::Mode::kLanding));
  int valid = 0;
  std::uint64_t worst = 0;
  for (int i = 0; i < 10; ++i) {
    const vision::FrameIn in{&frames[static_cast<std::size_t>(i)], static_cast<std::uint64_t>(i) * 33333u,
                             poses[static_cast<std::size_t>(i)], true};
    const std::uint64_t a0 = fsw::test::AllocProbe::thread_allocs();
    const vision::VisionResult r = pipe.process_frame(in);
    const std::uint64_t n = fsw::test::AllocProbe::thread_allocs() - a0;
    if (i >= 2 && n > worst) worst = n;  // frames 0-1: first-use warm-up inside OpenCV
    valid += r.valid ? 1 : 0;
  }
  CHECK(valid >= 3);
  CHECK_EQUAL(0u, static_cast<unsigned>(worst));
}

// Ingress on the straight search line with the retry against a nearer reference
// (ingress.retry_baseline_m): frames that find nothing against the oldest reference are
// solved twice, still without touching the heap.
TEST(VisionAlloc, IngressRetryDoesNotAllocate) {
  if (!fsw::test::AllocProbe::enabled()) return;
  vision::CameraModel cam = vision::synth::eval_camera();
  cam.fx = cam.fy = 667.0;
  vision::synth::set_forward_mount(cam, 0.08, 0.0, 0.0);
  vision::synth::Scene scene = vision::synth::ingress_scene(1.6, -0.25, 0.25, 0.95, 1.45, true);
  scene.textures[1] = vision::synth::load_texture("building.jpg");  // a room with trackable texture
  scene.quads[1].texel_m = 0.006;
  vision::synth::RenderOptions o;
  o.supersample = 1;
  std::vector<cv::Mat> frames;
  std::vector<vision::VehiclePose> poses;
  for (int i = 0; i < 24; ++i) {
    vision::VehiclePose v;
    v.p_w = Eigen::Vector3d(0.0, -0.75 + 0.03 * i, 1.2);
    v.q_wb = Eigen::Quaterniond::Identity();
    o.seed = 100 + static_cast<unsigned>(i);
    frames.push_back(vision::synth::render(scene, cam, v, o));
    poses.push_back(v);
  }
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.min_baseline_m = 0.12;
  p.matcher.predict_motion = true;
  p.matcher.track_radius_px = 144.0f;
  p.ingress.min_opening_outliers = 16;
  p.ingress.max_inliers_in_opening = 2;
  p.ingress.retry_baseline_m = 0.2;
  vision::VisionPipeline pipe;
  CHECK(pipe.init(p, vision::Mode::kIngress));
  int retried_valid = 0;
  std::uint64_t worst = 0;
  for (int i = 0; i < 24; ++i) {
    const vision::FrameIn in{&frames[static_cast<std::size_t>(i)], static_cast<std::uint64_t>(i) * 100000u,
                             poses[static_cast<std::size_t>(i)], true};
    const std::uint64_t a0 = fsw::test::AllocProbe::thread_allocs();
    const vision::VisionResult r = pipe.process_frame(in);
    const std::uint64_t n = fsw::test::AllocProbe::thread_allocs() - a0;
    if (i >= 2 && n > worst) worst = n;
    // The history is full from frame 20: a valid result within 0.2 m then came from the retry.
    retried_valid += (i >= 20 && r.valid && r.baseline_m <= 0.2) ? 1 : 0;
  }
  CHECK(retried_valid >= 1);
  CHECK_EQUAL(0u, static_cast<unsigned>(worst));
}

// FrameTracker (tracking.hpp): which kept frame becomes the reference, and the
// correspondences it hands to the solve. The reference rule is checked on blank frames with
// min_tracked 0, so only the baseline decides; track following on a rendered pass.
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "eval_core.hpp"
#include "synth_scene.hpp"
#include "tracking.hpp"

namespace {

vision::VehiclePose pose_at(double x_m, double y_m, double z_m) {
  vision::VehiclePose v;
  v.p_w = Eigen::Vector3d(x_m, y_m, z_m);
  return v;
}

// Blank frames (no features) flown through `n` poses step_m apart along (dx, dy, dz); returns
// the reference the last frame gets (frames back, -1 for none).
int reference_after(vision::FrameTracker& t, const vision::CameraModel& cam, int n, double step_m, double dx,
                    double dy, double dz) {
  const cv::Mat blank(cam.height, cam.width, CV_8UC1, cv::Scalar(128));
  for (int i = 0; i < n; ++i) {
    const vision::FrameIn in{&blank, static_cast<std::uint64_t>(i) * 100000u,
                             pose_at(i * step_m * dx, i * step_m * dy, 1.4 + i * step_m * dz), true};
    CHECK(t.track(in));
  }
  return t.select_reference();
}

vision::VisionParams blank_params(const vision::CameraModel& cam) {
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.history = 8;
  p.tracker.min_tracked = 0;
  p.tracker.min_baseline_m = 0.1;
  return p;
}

}  // namespace

TEST_GROUP(FrameTracker){};

TEST(FrameTracker, LandingReferenceIsTheOldestFrameWithinTheBaselineCap) {
  const vision::CameraModel cam = vision::synth::eval_camera();
  vision::VisionParams p = blank_params(cam);
  p.tracker.preferred_baseline_m = 0;  // the oldest usable frame
  // 0.04 m per frame: k frames back is 0.04 k m away.
  p.tracker.max_baseline_m = 0.25;  // k <= 6
  vision::FrameTracker capped;
  CHECK(capped.init(p, vision::Mode::kLanding));
  CHECK_EQUAL(6, reference_after(capped, cam, 8, 0.04, 1, 0, 0));
  p.tracker.max_baseline_m = 0;  // no cap: the oldest kept frame
  vision::FrameTracker uncapped;
  CHECK(uncapped.init(p, vision::Mode::kLanding));
  CHECK_EQUAL(7, reference_after(uncapped, cam, 8, 0.04, 1, 0, 0));
}

TEST(FrameTracker, LandingReferenceHasTheBaselineNearestThePreferredOne) {
  const vision::CameraModel cam = vision::synth::eval_camera();
  vision::VisionParams p = blank_params(cam);
  p.tracker.max_baseline_m = 0;
  p.tracker.preferred_baseline_m = 0.2;  // 5 frames back at 0.04 m per frame
  vision::FrameTracker t;
  CHECK(t.init(p, vision::Mode::kLanding));
  CHECK_EQUAL(5, reference_after(t, cam, 8, 0.04, 1, 0, 0));
}

// Blank frames every step_m along x: the camera travel between the newest frame and its
// reference (m), -1 when there is none.
double reference_baseline_after(const vision::VisionParams& p, const vision::CameraModel& cam, int n, double step_m) {
  vision::FrameTracker t;
  CHECK(t.init(p, vision::Mode::kLanding));
  const int back = reference_after(t, cam, n, step_m, 1, 0, 0);
  if (back < 0) return -1;
  return (t.newest().pose.p_w - t.frame_back(back).pose.p_w).norm();
}

TEST(FrameTracker, KeyFramesMakeTheReferenceDependOnTravelNotOnTheFrameRate) {
  // The same 0.4 m of travel flown at 1 cm and at 5 cm per frame (a vision five times faster,
  // or a vehicle five times slower): with key frames 2 cm apart both get a reference 0.2 m
  // back. Keeping every frame, the fast vision's 8-frame history spans only 7 cm: none.
  const vision::CameraModel cam = vision::synth::eval_camera();
  vision::VisionParams p = blank_params(cam);
  p.tracker.history = 16;
  p.tracker.max_baseline_m = 0.3;
  p.tracker.preferred_baseline_m = 0.2;
  p.tracker.keyframe_spacing_m = 0.02;
  DOUBLES_EQUAL(0.2, reference_baseline_after(p, cam, 41, 0.01), 0.011);
  DOUBLES_EQUAL(0.2, reference_baseline_after(p, cam, 9, 0.05), 1e-9);
  p.tracker.keyframe_spacing_m = 0;
  p.tracker.history = 8;
  DOUBLES_EQUAL(-1, reference_baseline_after(p, cam, 41, 0.01), 1e-12);
}

TEST(FrameTracker, NoReferenceUntilTheCameraHasMovedTheMinimumBaseline) {
  const vision::CameraModel cam = vision::synth::eval_camera();
  vision::FrameTracker t;
  CHECK(t.init(blank_params(cam), vision::Mode::kLanding));
  CHECK_EQUAL(-1, reference_after(t, cam, 3, 0.04, 1, 0, 0));  // 0.08 m at most
  vision::FrameTracker t2;
  CHECK(t2.init(blank_params(cam), vision::Mode::kLanding));
  CHECK_EQUAL(3, reference_after(t2, cam, 4, 0.04, 1, 0, 0));  // 0.12 m, 3 frames back
}

TEST(FrameTracker, IngressNeedsBaselineAcrossTheForwardCameraAxis) {
  vision::CameraModel cam = vision::synth::eval_camera();
  vision::synth::set_forward_mount(cam, 0.1, 0, 0);  // optical axis along body x
  vision::VisionParams p = blank_params(cam);
  p.tracker.preferred_baseline_m = 0;  // the oldest usable frame: the axis rule alone decides
  p.ingress.max_axial_baseline_ratio = 0.5;
  vision::FrameTracker toward;
  CHECK(toward.init(p, vision::Mode::kIngress));
  CHECK_EQUAL(-1, reference_after(toward, cam, 8, 0.04, 1, 0, 0));  // straight at the wall: no parallax
  vision::FrameTracker along_wall;
  CHECK(along_wall.init(p, vision::Mode::kIngress));
  CHECK_EQUAL(7, reference_after(along_wall, cam, 8, 0.04, 0, 1, 0));  // sideways: the oldest frame
  vision::FrameTracker oblique;
  CHECK(oblique.init(p, vision::Mode::kIngress));
  // Sideways 1, forward 0.6 per step: the axial part exceeds half the across part.
  CHECK_EQUAL(-1, reference_after(oblique, cam, 8, 0.04, 0.6, 1, 0));
}

TEST(FrameTracker, TracksFollowedBackPairTheSameFloorPoints) {
  const vision::synth::PlatformSpec spec = vision::synth::platform_for("landing_a");
  const vision::CameraModel cam = vision::synth::eval_camera();
  const vision::synth::Scene scene = vision::synth::landing_scene(1.2, 1.2, spec.sx_m, spec.sy_m, spec.height_m);
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.history = 6;
  p.tracker.min_baseline_m = 0.1;
  vision::FrameTracker t;
  CHECK(t.init(p, vision::Mode::kLanding));
  vision::synth::RenderOptions o;
  o.supersample = 1;
  std::vector<cv::Mat> imgs;
  for (int i = 0; i < 6; ++i) {
    o.seed = 51 + i;
    imgs.push_back(vision::synth::render(scene, cam, pose_at(-0.1 + 0.03 * i, 0.0, 1.4), o));
    const vision::FrameIn in{&imgs.back(), static_cast<std::uint64_t>(i) * 100000u,
                             pose_at(-0.1 + 0.03 * i, 0.0, 1.4), true};
    CHECK(t.track(in));
  }
  const int back = t.select_reference();
  CHECK(back >= 4);  // 0.12 m or more: 4 or 5 frames back
  std::vector<vision::Match> m(static_cast<std::size_t>(p.detector.max_features));
  const int nm = t.follow_tracks(back, m.data(), static_cast<int>(m.size()));
  CHECK(nm >= p.tracker.min_tracked);
  // Level flight over the floor (the platform, whose features move with their own parallax, is
  // out of view at x, y = 1.2): every pair's
  // image motion is the camera's travel over the floor, 0.03 m x back at 1.4 m.
  const vision::TrackedFrame& ref = t.frame_back(back);
  const vision::TrackedFrame& cur = t.newest();
  const double expect_px = cam.fx * 0.03 * back / 1.4;
  int consistent = 0;
  for (int k = 0; k < nm; ++k) {
    const vision::Feature& a = ref.feats[static_cast<std::size_t>(m[k].a)];
    const vision::Feature& b = cur.feats[static_cast<std::size_t>(m[k].b)];
    const double moved = std::hypot(b.x - a.x, b.y - a.y);
    consistent += std::fabs(moved - expect_px) < 3.0 ? 1 : 0;
  }
  CHECK(consistent >= 0.9 * nm);
}

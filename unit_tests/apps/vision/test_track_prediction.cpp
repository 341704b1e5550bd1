// Frame-to-frame tracking at a low processing rate: when the vehicle's tilt and travel
// between two processed frames move the image further than matcher.track_radius_px, tracks
// survive only with matcher.predict_motion (the pose-predicted floor homography).
#include <CppUTest/TestHarness.h>

#include <cmath>

#include "eval_core.hpp"
#include "pipeline.hpp"

namespace {

// Level flight along x at 1.4 m, rolling +-4 degrees on alternate frames (a vehicle braking
// and accelerating between frames 100 ms apart): about 60 px of tilt shift plus 20 px of
// travel per frame, beyond the 48 px radius.
vision::VehiclePose pose_at(int i) {
  vision::VehiclePose v;
  v.p_w = Eigen::Vector3d(-0.3 + 0.08 * i, 0.05, 1.4);
  const double roll = (i % 2 == 0 ? 4.0 : -4.0) * M_PI / 180.0;
  v.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  return v;
}

// Valid waypoints over the sequence, and the tracks the last frame kept from the one before.
int fly(bool predict, int& last_matches) {
  const vision::synth::PlatformSpec spec = vision::synth::platform_for("landing_a");
  const vision::CameraModel cam = vision::synth::eval_camera();
  const vision::synth::Scene scene = vision::synth::landing_scene(0, 0, spec.sx_m, spec.sy_m, spec.height_m);
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.history = 8;
  p.tracker.min_baseline_m = 0.1;
  p.matcher.track_radius_px = 48.0f;
  p.matcher.predict_motion = predict;
  vision::VisionPipeline pipe;
  CHECK(pipe.init(p, vision::Mode::kLanding));
  vision::synth::RenderOptions o;
  o.supersample = 1;
  int valid = 0;
  for (int i = 0; i < 8; ++i) {
    const vision::VehiclePose v = pose_at(i);
    o.seed = 31 + i;
    const cv::Mat img = vision::synth::render(scene, cam, v, o);
    const vision::FrameIn in{&img, static_cast<std::uint64_t>(i) * 100000u, v, true};
    const vision::VisionResult r = pipe.process_frame(in);
    valid += r.valid ? 1 : 0;
    last_matches = r.n_matches;
  }
  return valid;
}

}  // namespace

TEST_GROUP(TrackPrediction){};

TEST(TrackPrediction, TiltAndTravelBeyondTheRadiusKeepTracksOnlyWithPrediction) {
  int m_off = 0, m_on = 0;
  const int off = fly(false, m_off);
  const int on = fly(true, m_on);
  CHECK_EQUAL(0, off);  // every track dies within a frame or two: no reference frame
  CHECK(on >= 3);
  CHECK(m_on > 40);
}

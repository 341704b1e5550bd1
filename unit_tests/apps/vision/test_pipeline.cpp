// Whole-pipeline behaviour on rendered scenes (vision_synth ray caster, real photographs as
// textures): landing waypoint and platform height, tracking and reference selection, ingress
// opening, and the reject paths that must give no waypoint.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "eval_core.hpp"
#include "pipeline.hpp"

namespace {

using vision::synth::PairGenerator;

vision::VehiclePose pose_at(double x, double y, double z, double yaw) {
  vision::VehiclePose v;
  v.p_w = Eigen::Vector3d(x, y, z);
  v.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return v;
}

// Truth for a result: the aim pixel's ray from the true camera 2, hit on the platform top.
double lateral_error(const vision::VisionResult& r, const vision::VehiclePose& truth2, const vision::CameraModel& cam,
                     double h) {
  vision::synth::RenderedPair p;
  p.pose2 = truth2;
  vision::synth::ErrStats st;
  if (!vision::synth::add_result(r, p, cam, h, st)) return 1e9;
  return st.lateral[0];
}

}  // namespace

TEST_GROUP(VisionPipeline){};

TEST(VisionPipeline, LandingPairsGiveCentimetreWaypointsAndHeight) {
  PairGenerator gen(vision::synth::platform_for("landing_b"), 11u);
  vision::VisionParams p;
  p.camera = gen.cam;
  vision::VisionPipeline pipe;
  CHECK(pipe.init(p, vision::Mode::kLanding));
  int valid = 0;
  for (int i = 0; i < 4; ++i) {
    const vision::synth::RenderedPair rp = gen.next();
    const vision::FrameIn a{&rp.img1, 0, rp.meas1, true}, b{&rp.img2, 50000, rp.meas2, true};
    const vision::VisionResult r = pipe.process_pair(a, b, true);
    if (!r.valid) continue;  // a vantage may lose the platform; counted below
    ++valid;
    const double lat = lateral_error(r, rp.pose2, gen.cam, gen.spec.height_m);
    CHECK_TEXT(lat < 0.015, ("lateral " + std::to_string(lat)).c_str());
    DOUBLES_EQUAL(gen.spec.height_m, r.platform_height_m, 0.02);
    CHECK(r.n_plane2_inliers >= p.landing.min_platform_inliers);
    CHECK(r.quality > 0.0 && r.quality <= 1.0);
  }
  CHECK(valid >= 3);
}

TEST(VisionPipeline, TrackingPicksOldestReferenceAndGivesWaypoints) {
  const vision::synth::PlatformSpec spec = vision::synth::platform_for("landing_a");
  vision::CameraModel cam = vision::synth::eval_camera();
  const vision::synth::Scene scene = vision::synth::landing_scene(0, 0, spec.sx_m, spec.sy_m, spec.height_m);
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.history = 8;
  p.tracker.min_baseline_m = 0.1;
  vision::VisionPipeline pipe;
  CHECK(pipe.init(p, vision::Mode::kLanding));
  vision::synth::RenderOptions o;
  o.supersample = 1;
  int valid = 0;
  for (int i = 0; i < 10; ++i) {
    const vision::VehiclePose v = pose_at(-0.15 + 0.03 * i, 0.05, 1.4, 0.2);
    o.seed = 7 + i;
    const cv::Mat img = vision::synth::render(scene, cam, v, o);
    const vision::FrameIn in{&img, static_cast<std::uint64_t>(i) * 33333u, v, true};
    const vision::VisionResult r = pipe.process_frame(in);
    if (i < 4) {
      // 3 cm per frame: fewer than 4 frames back is under the 10 cm baseline.
      CHECK_EQUAL(static_cast<int>(vision::Reject::kSmallBaseline) == static_cast<int>(r.reason) ||
                      r.reason == vision::Reject::kNoReference,
                  true);
      continue;
    }
    if (!r.valid) continue;
    ++valid;
    // The reference is the oldest kept frame (history 8) with enough continuous tracks.
    CHECK(r.ref_time_us < r.frame_time_us);
    CHECK(r.frame_time_us - r.ref_time_us >= 4u * 33333u);
    const double lat = lateral_error(r, v, cam, spec.height_m);
    CHECK_TEXT(lat < 0.015, ("lateral " + std::to_string(lat)).c_str());
    DOUBLES_EQUAL(spec.height_m, r.platform_height_m, 0.02);
  }
  CHECK(valid >= 4);
}

TEST(VisionPipeline, RejectsWithCountedReasonsNeverAWildWaypoint) {
  const vision::CameraModel cam = vision::synth::eval_camera();
  vision::VisionParams p;
  p.camera = cam;
  vision::VisionPipeline pipe;
  CHECK(pipe.init(p, vision::Mode::kLanding));
  // Empty / wrong-size image.
  cv::Mat empty, small(100, 100, CV_8U, cv::Scalar(0));
  vision::FrameIn bad{&empty, 0, {}, true}, bad2{&small, 0, {}, true};
  CHECK_EQUAL(static_cast<int>(vision::Reject::kBadImage), static_cast<int>(pipe.process_frame(bad).reason));
  CHECK_EQUAL(static_cast<int>(vision::Reject::kBadImage), static_cast<int>(pipe.process_pair(bad2, bad2, true).reason));
  // Featureless frames.
  cv::Mat flat(cam.height, cam.width, CV_8U, cv::Scalar(128));
  vision::FrameIn f1{&flat, 0, pose_at(0, 0, 1.5, 0), true}, f2{&flat, 1, pose_at(0.3, 0, 1.5, 0), true};
  CHECK_EQUAL(static_cast<int>(vision::Reject::kTooFewFeatures), static_cast<int>(pipe.process_pair(f1, f2, true).reason));
  // A floor without a platform: plane found, no second plane, no waypoint.
  vision::synth::Scene floor_only = vision::synth::landing_scene(0, 0, 0.3, 0.3, 0.1);
  floor_only.quads.resize(1);
  vision::synth::RenderOptions o;
  o.supersample = 1;
  const vision::VehiclePose v1 = pose_at(0, 0, 1.5, 0), v2 = pose_at(0.25, 0.05, 1.45, 0.03);
  const cv::Mat a = vision::synth::render(floor_only, cam, v1, o), b = vision::synth::render(floor_only, cam, v2, o);
  vision::FrameIn ia{&a, 0, v1, true}, ib{&b, 1, v2, true};
  const vision::VisionResult r = pipe.process_pair(ia, ib, true);
  CHECK(!r.valid);
  CHECK_EQUAL(static_cast<int>(vision::Reject::kNoPlatform), static_cast<int>(r.reason));
  CHECK(r.n_plane1_inliers > 100);
  // Same pair without pose: no scale, no waypoint.
  ia.pose_valid = false;
  CHECK_EQUAL(static_cast<int>(vision::Reject::kNoPose), static_cast<int>(pipe.process_pair(ia, ib, true).reason));
  // No motion: no baseline.
  ia.pose_valid = true;
  vision::FrameIn same{&a, 1, v1, true};
  CHECK_EQUAL(static_cast<int>(vision::Reject::kSmallBaseline), static_cast<int>(pipe.process_pair(ia, same, true).reason));
  // Unrelated photographs: no dominant plane.
  cv::Mat n1(cam.height, cam.width, CV_8U), n2(cam.height, cam.width, CV_8U);
  cv::randu(n1, 0, 255);
  cv::randu(n2, 0, 255);
  vision::FrameIn r1{&n1, 0, v1, true}, r2{&n2, 1, v2, true};
  const vision::VisionResult rn = pipe.process_pair(r1, r2, true);
  CHECK(!rn.valid);
}

namespace {
// Offset of a valid landing result from the true top centre (horizontal, m).
double centre_offset(const vision::VisionResult& r, double cx, double cy) {
  return std::hypot(r.waypoint_w.x() - cx, r.waypoint_w.y() - cy);
}
}  // namespace

TEST(VisionPipeline, TopFillingTheViewIsFoundAgainstTheFloorAroundIt) {
  // A large, richly textured top straight below out-features the floor: the dominant plane is
  // the top and nothing nearer exists. The floor is then the farther parallel plane; the SIL
  // gave no waypoint over the platform and only cut views from aside (aim 0.5 x the offset).
  const double h = 0.3;
  const vision::synth::Scene scene = vision::synth::landing_scene(0, 0, 0.68, 0.5, h);
  const vision::CameraModel cam = vision::synth::eval_camera();
  vision::VisionParams p;
  p.camera = cam;
  vision::VisionPipeline pipe;
  CHECK(pipe.init(p, vision::Mode::kLanding));
  vision::synth::RenderOptions o;
  o.supersample = 1;
  int valid = 0, swapped = 0;
  for (int i = 0; i < 3; ++i) {
    const vision::VehiclePose v1 = pose_at(0.01 * i, -0.07, h + 0.9, 0.02 * i);
    const vision::VehiclePose v2 = pose_at(0.01 * i, 0.08, h + 0.9, 0.02 * i);
    o.seed = 3 + 2 * i;
    const cv::Mat a = vision::synth::render(scene, cam, v1, o);
    o.seed = 4 + 2 * i;
    const cv::Mat b = vision::synth::render(scene, cam, v2, o);
    const vision::FrameIn ia{&a, 0, v1, true}, ib{&b, 100000, v2, true};
    const vision::VisionResult r = pipe.process_pair(ia, ib, true);
    CHECK_TEXT(r.valid, vision::to_string(r.reason));
    if (!r.valid) continue;
    ++valid;
    // The floor kept the larger support only if it was plane 1 from the start.
    swapped += r.n_plane2_inliers > r.n_plane1_inliers ? 1 : 0;
    CHECK_TEXT(centre_offset(r, 0, 0) < 0.015, ("offset " + std::to_string(centre_offset(r, 0, 0))).c_str());
    DOUBLES_EQUAL(h, r.platform_height_m, 0.01);
    // The top's sides run along world x and y: the footprint's side direction (autonomy
    // squares the gear to it) is 0 or 90 degrees.
    CHECK(r.has_platform_yaw);
    const double yaw_deg = r.platform_yaw_rad * 180.0 / M_PI;
    CHECK_TEXT(std::fmin(std::fabs(yaw_deg), std::fabs(yaw_deg - 90.0)) < 2.0, ("yaw " + std::to_string(yaw_deg)).c_str());
  }
  CHECK_EQUAL(3, valid);
  CHECK(swapped >= 1);  // the case this test is about did occur
}

TEST(VisionPipeline, TrackedPassOverALargeTopGivesCentredWaypoints) {
  // The SIL path (process_frame, continuous tracks, reference-frame rule) straight over a top
  // that out-features the floor: before the floor was looked for behind the top, these frames
  // gave no_platform and only views from aside reached autonomy.
  const double h = 0.3;
  const vision::synth::Scene scene = vision::synth::landing_scene(0, 0, 0.75, 0.55, h);
  const vision::CameraModel cam = vision::synth::eval_camera();
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.history = 12;
  p.tracker.min_baseline_m = 0.12;
  vision::VisionPipeline pipe;
  CHECK(pipe.init(p, vision::Mode::kLanding));
  vision::synth::RenderOptions o;
  o.supersample = 1;
  int valid = 0;
  double worst = 0;
  for (int i = 0; i < 16; ++i) {
    const vision::VehiclePose v = pose_at(0.01, -0.09 + 0.012 * i, h + 0.9, 0.0);
    o.seed = 40 + i;
    const cv::Mat img = vision::synth::render(scene, cam, v, o);
    const vision::FrameIn in{&img, static_cast<std::uint64_t>(i) * 33333u, v, true};
    const vision::VisionResult r = pipe.process_frame(in);
    if (!r.valid) continue;
    ++valid;
    worst = std::fmax(worst, centre_offset(r, 0, 0));
    // One pair's height at a 0.12-0.13 m baseline 0.9 m above the top: within 5 % (the
    // flight takes the median of many; the campaign measures the flown figure).
    DOUBLES_EQUAL(h, r.platform_height_m, 0.015);
  }
  CHECK_TEXT(valid >= 3, ("valid " + std::to_string(valid)).c_str());
  CHECK_TEXT(worst < 0.015, ("worst offset " + std::to_string(worst)).c_str());
}

TEST(VisionPipeline, FastPassOverASmallTopIsFoundWithTheReferenceCapped) {
  // Platform c (21.6 x 27.9 cm top, 21.9 cm high) under the search lane at 1 m/s, 10 Hz, the
  // flight camera (fx 667): the oldest frame with min_tracked continuous tracks is 0.4-0.8 m
  // back and shares only a strip of floor with this frame, so the top (in view for ~0.7 m) has
  // no tracks to it (SIL seed 7 c_run11/86/92: no_platform on every pass, no_target). Capping
  // the reference at 0.3 m back keeps the top in both frames. The uncapped pass is the control.
  const double h = 0.219;
  const vision::synth::Scene scene = vision::synth::landing_scene(0, 0, 0.216, 0.279, h);
  vision::CameraModel cam = vision::synth::eval_camera();
  cam.fx = cam.fy = 667.0;
  auto pass = [&](double cap_m, int* valid, double* worst_m, double* max_bl_m) {
    vision::VisionParams p;
    p.camera = cam;
    p.tracker.history = 20;
    p.tracker.min_tracked = 60;
    p.tracker.min_baseline_m = 0.12;
    p.tracker.max_baseline_m = cap_m;
    p.tracker.preferred_baseline_m = 0;  // the oldest usable frame: the cap alone decides
    p.matcher.predict_motion = true;  // as the flight table: 10 cm of travel per frame
    p.matcher.track_radius_px = 144.0f;
    vision::VisionPipeline pipe;
    CHECK(pipe.init(p, vision::Mode::kLanding));
    vision::synth::RenderOptions o;
    o.supersample = 1;
    for (int i = 0; i < 17; ++i) {
      const vision::VehiclePose v = pose_at(-0.8 + 0.1 * i, 0.15, 1.5, 0.0);
      o.seed = 60 + i;
      const cv::Mat img = vision::synth::render(scene, cam, v, o);
      const vision::FrameIn in{&img, static_cast<std::uint64_t>(i) * 100000u, v, true};
      const vision::VisionResult r = pipe.process_frame(in);
      if (!r.valid) continue;
      ++*valid;
      *worst_m = std::fmax(*worst_m, centre_offset(r, 0, 0));
      *max_bl_m = std::fmax(*max_bl_m, r.baseline_m);
      DOUBLES_EQUAL(h, r.platform_height_m, 0.02);
    }
  };
  int valid_capped = 0, valid_oldest = 0;
  double worst_capped = 0, worst_oldest = 0, bl_capped = 0, bl_oldest = 0;
  pass(0.3, &valid_capped, &worst_capped, &bl_capped);
  pass(0.0, &valid_oldest, &worst_oldest, &bl_oldest);
  // Measured: capped 4 valid (worst 62 mm from the centre: a seed for refinement, which
  // re-measures from above), oldest-reference 0 valid (every frame no_platform, 0.4-0.7 m back).
  CHECK_TEXT(valid_capped >= 2, ("capped valid " + std::to_string(valid_capped)).c_str());
  CHECK_TEXT(worst_capped < 0.1, ("capped worst offset " + std::to_string(worst_capped)).c_str());
  CHECK(bl_capped <= 0.3 + 1e-9);
  CHECK_TEXT(valid_oldest < valid_capped, ("oldest valid " + std::to_string(valid_oldest)).c_str());
}

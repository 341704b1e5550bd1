// Ingress detection from the search line (docs/ingress.md, "Session 7: detection on sparse
// walls"). The search line is flown straight along the wall at 0.3 m/s, 10 Hz: the oldest
// reference with min_tracked tracks is then the whole history back (0.6 m), and the room seen
// through the opening has slid against it by about half the opening's width. Few room
// features survive 20 frames of tracking (SIL: 5-7 per frame where 16 are needed), and the
// opening is never found. ingress.retry_baseline_m solves such a frame again against a nearer
// reference. The same rendered frames are fed with the retry off (the control) and on.
#include <CppUTest/TestHarness.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "eval_core.hpp"
#include "pipeline.hpp"

namespace {

vision::VehiclePose facing_wall(double y_m) {
  vision::VehiclePose v;
  v.p_w = Eigen::Vector3d(0.0, y_m, 1.2);
  v.q_wb = Eigen::Quaterniond::Identity();  // facing +x, toward the wall
  return v;
}

// The flight table's tracking and ingress values (tables/vision.toml).
vision::VisionParams flight_like(const vision::CameraModel& cam, double retry_m, double preferred_m) {
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.history = 20;
  p.tracker.min_tracked = 60;
  p.tracker.min_baseline_m = 0.12;
  p.matcher.predict_motion = true;
  p.matcher.track_radius_px = 144.0f;
  p.ingress.min_opening_outliers = 16;
  p.ingress.max_inliers_in_opening = 2;
  p.ingress.retry_baseline_m = retry_m;
  p.tracker.preferred_baseline_m = preferred_m;  // 0: the oldest usable reference
  return p;
}

struct SearchLine {
  static constexpr int kFrames = 34;
  static constexpr double kStepM = 0.03;  // 0.3 m/s at 10 Hz
  static constexpr double kWallM = 1.6;
  vision::CameraModel cam;
  std::vector<cv::Mat> img;
  std::vector<vision::VehiclePose> pose;
  explicit SearchLine(bool with_opening) {
    cam = vision::synth::eval_camera();
    cam.fx = cam.fy = 667.0;  // the flight camera
    vision::synth::set_forward_mount(cam, 0.08, 0.0, 0.0);
    // A 0.5 m opening 1.6 m ahead, the room 1.5 m behind the wall; the vehicle passes it.
    vision::synth::Scene sc = vision::synth::ingress_scene(kWallM, -0.25, 0.25, 0.95, 1.45, with_opening);
    // A room with trackable texture (the default one is a dimmed aerial photo, nearly
    // featureless at this range), coarse enough not to alias at 1.5 m behind the wall.
    sc.textures[1] = vision::synth::load_texture("building.jpg");
    sc.quads[1].texel_m = 0.006;
    vision::synth::RenderOptions o;
    o.supersample = 1;
    for (int k = 0; k < kFrames; ++k) {
      pose.push_back(facing_wall(-0.75 + kStepM * k));
      o.seed = 100 + static_cast<unsigned>(k);
      img.push_back(vision::synth::render(sc, cam, pose.back(), o));
    }
  }
  struct Pass {
    int found = 0, long_refs = 0;
    double max_baseline_m = 0, worst_centre_m = 0;
    double worst_normal_deg = 0;  // the reported wall normal against the wall's (-x, toward the camera)
  };
  Pass fly(double retry_m, double preferred_m) {
    vision::VisionPipeline pipe;
    CHECK(pipe.init(flight_like(cam, retry_m, preferred_m), vision::Mode::kIngress));
    Pass out;
    for (int k = 0; k < kFrames; ++k) {
      const vision::VisionResult r =
          pipe.process_frame(vision::FrameIn{&img[static_cast<std::size_t>(k)], 100000u * k, pose[static_cast<std::size_t>(k)], true});
      if (r.baseline_m > 0.5) ++out.long_refs;
      if (!r.valid) continue;
      ++out.found;
      out.max_baseline_m = std::max(out.max_baseline_m, r.baseline_m);
      out.worst_centre_m = std::max(out.worst_centre_m, (r.waypoint_w - Eigen::Vector3d(kWallM, 0.0, 1.2)).norm());
      const double cos_n = std::clamp(r.wall_normal_w.dot(Eigen::Vector3d(-1.0, 0.0, 0.0)), -1.0, 1.0);
      out.worst_normal_deg = std::max(out.worst_normal_deg, std::acos(cos_n) * 180.0 / M_PI);
    }
    return out;
  }
};

}  // namespace

TEST_GROUP(IngressSearch){};

TEST(IngressSearch, OnAStraightSearchLineANearerReferenceFindsTheOpening) {
  SearchLine line(true);
  const SearchLine::Pass oldest = line.fly(0.0, 0.0), retry = line.fly(0.2, 0.0), preferred = line.fly(0.0, 0.2);
  const std::string msg = "found oldest " + std::to_string(oldest.found) + " retry " + std::to_string(retry.found) +
                          " preferred " + std::to_string(preferred.found) + ", long refs " +
                          std::to_string(oldest.long_refs) + ", worst centre retry " +
                          std::to_string(retry.worst_centre_m) + " preferred " + std::to_string(preferred.worst_centre_m);
  // The oldest reference is the whole history back, where only a few room features stay
  // tracked: no opening. A nearer reference keeps the room: the retry within 0.2 m finds it,
  // and so does the reference nearest the preferred 0.2 m baseline without a retry.
  CHECK_TEXT(oldest.long_refs >= 5, msg.c_str());
  CHECK_TEXT(oldest.found == 0, msg.c_str());
  CHECK_TEXT(retry.found >= 8, msg.c_str());
  CHECK_TEXT(retry.max_baseline_m <= 0.2 + 1e-9, msg.c_str());
  CHECK_TEXT(preferred.found >= 8, msg.c_str());
  CHECK_TEXT(preferred.max_baseline_m <= 0.3, msg.c_str());
  // A detection seeds refinement, which re-measures from the standoff: within 0.1 m.
  CHECK_TEXT(retry.worst_centre_m < 0.1, msg.c_str());
  CHECK_TEXT(preferred.worst_centre_m < 0.1, msg.c_str());
  // Every waypoint carries the wall plane's normal, pointing toward the camera.
  const std::string nmsg = "worst normal retry " + std::to_string(retry.worst_normal_deg) + " deg, preferred " +
                           std::to_string(preferred.worst_normal_deg) + " deg";
  CHECK_TEXT(retry.worst_normal_deg < 3.0, nmsg.c_str());
  CHECK_TEXT(preferred.worst_normal_deg < 3.0, nmsg.c_str());
}

TEST(IngressSearch, TheRetryFindsNoOpeningOnAPlainWall) {
  // Zero false openings: the nearer reference has less wall/room parallax, never more outliers
  // on a wall without an opening.
  SearchLine line(false);
  const SearchLine::Pass on = line.fly(0.2, 0.2);
  CHECK_EQUAL(0, on.found);
}

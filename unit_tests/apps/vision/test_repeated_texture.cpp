// Tracking on a repeated texture (tracking.hpp, matcher.hpp PoseWindow): over tiles every
// repeat inside the tracking radius looks alike, so the descriptor alone cannot say
// which is the feature. The pose window (where the pose's motion puts the feature at its
// depth, sized by the pose's and the features' noise) must pick the right repeat. Frames are
// rendered from the true poses and tracked with noisy ones; each match is checked against
// where the true geometry puts the feature.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "eval_core.hpp"
#include "synth_scene.hpp"
#include "tracking.hpp"

namespace {

constexpr double kHeightM = 1.3;    // camera height over the floor
constexpr double kTopHeightM = 0.3;  // platform top over the floor

// A tiled texture: one tile_px square of a photograph repeated (a tiled floor: every tile
// alike, so every feature has its twin one tile away).
cv::Mat tiled(const std::string& photo, int tile_px, int tiles, int x0, int y0) {
  const cv::Mat src = vision::synth::load_texture(photo);
  if (src.empty()) return src;
  cv::Mat out;
  cv::repeat(src(cv::Rect(x0, y0, tile_px, tile_px)), tiles, tiles, out);
  return out;
}

// Floor and platform top both tiled: floor tiles of 64 texels (0.16 m, about 50 px from
// 1.3 m), top tiles of 0.09 m; the gate's 144 px radius holds several twins of each feature.
vision::synth::Scene tiled_scene(double top_cy_m) {
  vision::synth::Scene s = vision::synth::landing_scene(0.0, top_cy_m, 0.45, 0.45, kTopHeightM);
  s.textures[0] = tiled("graf1.png", 64, 32, 300, 200);
  s.textures[1] = tiled("box_in_scene.png", 100, 10, 150, 100);  // top texel 0.9 mm: 0.09 m tiles
  return s;
}

// Where the true geometry puts a pixel of frame 1 in frame 2: its ray meets the top (inside
// the footprint) or the floor. False near the top's edges (a blob there straddles both).
bool true_transfer(const vision::synth::Scene& s, const vision::CameraModel& cam, const vision::VehiclePose& v1,
                   const vision::VehiclePose& v2, float x, float y, float& x2, float& y2, bool& on_top) {
  const vision::Point2 n = vision::undistort_normalise(cam, x, y);
  const Eigen::Vector3d o = vision::camera_centre_w(v1, cam);
  const Eigen::Vector3d d = vision::cam_to_world(v1, cam, Eigen::Vector3d(n.x, n.y, 1.0)) - o;
  const Eigen::Vector3d c = s.platform_centre_w;
  const double half_x = s.platform_sx_m / 2, half_y = s.platform_sy_m / 2;
  const Eigen::Vector3d p_top = o + d * ((c.z() - o.z()) / d.z());
  const double ex = std::fabs(p_top.x() - c.x()) - half_x, ey = std::fabs(p_top.y() - c.y()) - half_y;
  on_top = ex < 0 && ey < 0;
  if (std::fabs(std::max(ex, ey)) < 0.03) return false;  // near the top's edge
  const Eigen::Vector3d p = on_top ? p_top : Eigen::Vector3d(o + d * (-o.z() / d.z()));
  if (!on_top) {
    // A floor point the box hides from frame 2 (or frame 1's ray grazes a side): skip it.
    const Eigen::Vector3d o2 = vision::camera_centre_w(v2, cam);
    const Eigen::Vector3d r = o2 + (p - o2) * ((c.z() - o2.z()) / (p - o2).z());
    if (std::fabs(r.x() - c.x()) < half_x + 0.03 && std::fabs(r.y() - c.y()) < half_y + 0.03) return false;
  }
  const Eigen::Vector3d q = vision::world_to_cam(v2, cam, p);
  if (!(q.z() > 0)) return false;
  const vision::Point2 px = vision::project_normalised(cam, q.x() / q.z(), q.y() / q.z());
  x2 = static_cast<float>(px.x);
  y2 = static_cast<float>(px.y);
  return true;
}

struct Tally {
  int right_floor = 0, wrong_floor = 0, right_top = 0, wrong_top = 0;
  int references = 0;  // frames that found a reference
};

// Flies `frames` poses `step_m` apart along a line at yaw 0.3 rad over the tiled scene,
// rolling +-2 degrees on alternate frames; the tracker gets each pose with the pose source's
// noise (0.5 mm, 2 mrad per axis). Counts, for every frame after the first, the newest
// frame's matches to the frame before by whether they reached the right repeat (within 3 px
// of the true position).
Tally fly(bool pose_window, int frames, double step_m, double top_cy_m) {
  const vision::CameraModel cam = vision::synth::eval_camera();
  const vision::synth::Scene scene = tiled_scene(top_cy_m);
  CHECK(!scene.textures[0].empty() && !scene.textures[1].empty());
  vision::VisionParams p;
  p.camera = cam;
  p.tracker.history = 8;
  p.tracker.min_tracked = 60;
  p.tracker.min_baseline_m = 2.5 * step_m - 1e-6;
  p.tracker.keyframe_spacing_m = 0;
  p.matcher.pose_window = pose_window;
  vision::FrameTracker tracker;
  CHECK(tracker.init(p, vision::Mode::kLanding));
  std::mt19937 rng(7);
  std::normal_distribution<double> pos_noise(0.0, 0.0005), att_noise(0.0, 0.002);
  vision::synth::RenderOptions o;
  o.supersample = 1;
  Tally t;
  std::vector<vision::VehiclePose> truth;
  std::vector<vision::Match> m(static_cast<std::size_t>(p.detector.max_features));
  const double yaw = 0.3;
  for (int i = 0; i < frames; ++i) {
    vision::VehiclePose v;
    v.p_w = Eigen::Vector3d(-0.25 + i * step_m * std::cos(yaw), -0.05 + i * step_m * std::sin(yaw), kHeightM);
    const double roll = (i % 2 == 0 ? 2.0 : -2.0) * M_PI / 180.0;
    v.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
    truth.push_back(v);
    o.seed = 41 + static_cast<unsigned>(i);
    const cv::Mat img = vision::synth::render(scene, cam, v, o);
    vision::VehiclePose measured = v;
    measured.p_w += Eigen::Vector3d(pos_noise(rng), pos_noise(rng), pos_noise(rng));
    measured.q_wb = v.q_wb * Eigen::Quaterniond(Eigen::AngleAxisd(att_noise(rng), Eigen::Vector3d::UnitX()) *
                                                Eigen::AngleAxisd(att_noise(rng), Eigen::Vector3d::UnitY()) *
                                                Eigen::AngleAxisd(att_noise(rng), Eigen::Vector3d::UnitZ()));
    const vision::FrameIn in{&img, static_cast<std::uint64_t>(i) * 100000u, measured, true};
    CHECK(tracker.track(in));
    if (i == 0) continue;
    t.references += tracker.select_reference() >= 0 ? 1 : 0;
    const vision::TrackedFrame& cur = tracker.newest();
    const vision::TrackedFrame& prev = tracker.frame_back(1);
    const int nm = tracker.follow_tracks(1, m.data(), static_cast<int>(m.size()));
    for (int k = 0; k < nm; ++k) {
      const vision::Feature& fa = prev.feats[static_cast<std::size_t>(m[static_cast<std::size_t>(k)].a)];
      const vision::Feature& fb = cur.feats[static_cast<std::size_t>(m[static_cast<std::size_t>(k)].b)];
      float x2 = 0, y2 = 0;
      bool on_top = false;
      if (!true_transfer(scene, cam, truth[truth.size() - 2], v, fa.x, fa.y, x2, y2, on_top)) continue;
      const bool right = std::hypot(fb.x - x2, fb.y - y2) < 3.0;  // a twin is a tile (>= 29 px) away
      if (on_top) (right ? t.right_top : t.wrong_top) += 1;
      else (right ? t.right_floor : t.wrong_floor) += 1;
    }
  }
  return t;
}

}  // namespace

TEST_GROUP(RepeatedTexture){};

// A tiled floor flown at search speed (6 cm between frames): without the pose window the gate
// holds several twins of every feature, the ratio test rejects most matches and passes the
// rest by chance (most on a twin), and no frame finds a reference, the flight symptom
// (`no_reference` on every waypoint); with it the floor's features track to the right tile
// and every frame from the third on has a reference.
TEST(RepeatedTexture, TiledFloorTracksTheRightRepeatWithThePoseWindow) {
  const Tally off = fly(false, 6, 0.06, 3.0);  // the platform out of view
  const Tally on = fly(true, 6, 0.06, 3.0);
  CHECK(off.right_floor < 5 * 60);  // fewer than min_tracked a frame
  CHECK(off.wrong_floor > off.right_floor);
  CHECK_EQUAL(0, off.references);
  CHECK(on.right_floor > 5 * 300);
  CHECK(on.wrong_floor * 100 <= on.right_floor);  // at most 1 % on a twin
  CHECK(on.references >= 3);
}

// A tiled top over a tiled floor, flown slowly (2 cm between frames, a refinement leg): the
// top's features start with the floor's depth or a tracked neighbour's, are found along their
// epipolar line and then carry their own measured depth. Without the window most matches on
// both surfaces are twins (and no frame finds a reference); with it nearly all are right.
TEST(RepeatedTexture, TiledTopOverTiledFloorTracksTheRightRepeatOnBoth) {
  const Tally off = fly(false, 8, 0.02, 0.0);
  const Tally on = fly(true, 8, 0.02, 0.0);
  CHECK(off.wrong_floor > off.right_floor);
  CHECK_EQUAL(0, off.references);
  CHECK(on.right_top > 7 * 30);
  CHECK(on.wrong_top * 10 <= on.right_top);  // at most 10 % (blobs near the top's edge)
  CHECK(on.right_floor > 7 * 150);
  CHECK(on.wrong_floor * 30 <= on.right_floor);  // at most about 3 %
  CHECK(on.references >= 5);
}

// Ingress. OpeningDetector on a controlled image: a textured wall with a dark framed opening,
// wall inliers everywhere on the wall, outliers in only part of the opening (the rest is
// featureless) and a few false outliers on the wall surface: the block must be the whole
// opening, bounded by its edge lines. End to end: a plain wall gives no opening.
// Edges snap to the opening's own intensity step, not to stronger wall-texture lines; an
// opening cut by the image border is not reported.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "eval_core.hpp"
#include "pipeline.hpp"

#include <opencv2/imgproc.hpp>

namespace {

vision::VehiclePose at(double x, double y, double z) {
  vision::VehiclePose v;
  v.p_w = Eigen::Vector3d(x, y, z);
  v.q_wb = Eigen::Quaterniond::Identity();  // facing +x, toward the wall
  return v;
}

struct IngressRun {
  vision::CameraModel cam;
  vision::VisionPipeline pipe;
  IngressRun() {
    cam = vision::synth::eval_camera();
    vision::synth::set_forward_mount(cam, 0.05, 0.0, 0.0);
    vision::VisionParams p;
    p.camera = cam;
    pipe.init(p, vision::Mode::kIngress);
  }
  vision::VisionResult run(const vision::synth::Scene& sc, const vision::VehiclePose& a, const vision::VehiclePose& b) {
    vision::synth::RenderOptions o;
    o.supersample = 1;
    o.seed = 3;
    const cv::Mat ia = vision::synth::render(sc, cam, a, o);
    o.seed = 4;
    const cv::Mat ib = vision::synth::render(sc, cam, b, o);
    return pipe.process_pair(vision::FrameIn{&ia, 0, a, true}, vision::FrameIn{&ib, 1, b, true}, true);
  }
};

// The two frames a detector test hands the OpeningDetector: current and reference images, the
// wall's motion between them, and the features with their wall (1) / off-wall (0) labels.
struct DetectorFrames {
  cv::Mat cur, ref;
  Eigen::Matrix3d h_cr = Eigen::Matrix3d::Identity();  // current -> reference pixels on the wall
  std::vector<vision::Point2> px;
  std::vector<std::uint8_t> in;
  void add_feature(const vision::Point2& p, bool on_wall) {
    px.push_back(p);
    in.push_back(on_wall ? 1 : 0);
  }
  bool detect(vision::OpeningDetector& det, vision::OpeningBox& box) {
    det.set_wall_motion(&ref, h_cr);
    return det.detect(cur, px.data(), in.data(), static_cast<int>(px.size()), box);
  }
};

// A sideways sweep past a textured wall with an opening at x 240..440, y 150..340: between the
// two frames the wall moves 6 px and the room behind the opening 18 px (the sweep's parallax).
// The tests texture the wall and the room, then add the room's own features.
struct SweptOpeningScene : DetectorFrames {
  static constexpr int kWallShiftPx = 6;
  const cv::Rect open{240, 150, 200, 190};
  // Composes the frames from the 700 px wide wall and room and puts 900 draws of wall inliers
  // outside the opening (rng continues from the textures, so each test keeps its own draws).
  SweptOpeningScene(const cv::Mat& wall, const cv::Mat& room, cv::RNG& rng) {
    cur = wall(cv::Rect(40, 0, 640, 480)).clone();
    ref = wall(cv::Rect(40 - kWallShiftPx, 0, 640, 480)).clone();
    room(cv::Rect(40, 0, 640, 480))(open).copyTo(cur(open));
    const cv::Rect open_ref = open + cv::Point(kWallShiftPx, 0);  // the opening moves with its wall
    room(cv::Rect(22, 0, 640, 480))(open_ref).copyTo(ref(open_ref));
    h_cr(0, 2) = kWallShiftPx;
    for (int k = 0; k < 900; ++k) {
      const vision::Point2 p{rng.uniform(5.0, 635.0), rng.uniform(5.0, 475.0)};
      if (p.x > open.x - 4 && p.x < open.x + open.width + 4 && p.y > open.y - 4 && p.y < open.y + open.height + 4)
        continue;
      add_feature(p, true);
    }
  }
  // A Point2, not two arguments: a braced list draws x before y, as the tests were written.
  void add_room_feature(const vision::Point2& p) { add_feature(p, false); }
};

}  // namespace

TEST_GROUP(VisionIngress){};

TEST(VisionIngress, PlainWallGivesNoOpening) {
  IngressRun run;
  const vision::synth::Scene sc = vision::synth::ingress_scene(1.6, -0.3, 0.3, 0.9, 1.5, false);
  const vision::VisionResult r = run.run(sc, at(0.0, -0.15, 1.2), at(0.15, 0.15, 1.25));
  CHECK(!r.valid);
  CHECK_EQUAL(static_cast<int>(vision::Reject::kNoOpening), static_cast<int>(r.reason));
  CHECK(r.n_plane1_inliers > 100);
}

TEST(VisionIngress, DetectorFindsTheFramedBlockDespiteFeaturelessPartAndWallOutliers) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat img(480, 640, CV_8U);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, 90, 200);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  const cv::Rect open(250, 150, 180, 200);  // x 250..430, y 150..350
  img(open).setTo(cv::Scalar(25));
  std::vector<vision::Point2> px;
  std::vector<std::uint8_t> in;
  for (int k = 0; k < 400; ++k) {  // wall inliers, not inside the opening
    const vision::Point2 p{rng.uniform(5.0, 635.0), rng.uniform(5.0, 475.0)};
    if (open.contains(cv::Point(static_cast<int>(p.x), static_cast<int>(p.y)))) continue;
    px.push_back(p);
    in.push_back(1);
  }
  for (int k = 0; k < 20; ++k) {  // outliers only in the left half of the opening
    px.push_back({rng.uniform(260.0, 330.0), rng.uniform(170.0, 330.0)});
    in.push_back(0);
  }
  for (int k = 0; k < 6; ++k) {  // false outliers scattered on the wall
    px.push_back({rng.uniform(20.0, 200.0), rng.uniform(20.0, 460.0)});
    in.push_back(0);
  }
  vision::OpeningBox box;
  const bool found = det.detect(img, px.data(), in.data(), static_cast<int>(px.size()), box);
  CHECK_TEXT(found, ("v=" + std::to_string(box.n_vertical_lines) + " h=" + std::to_string(box.n_horizontal_lines)).c_str());
  DOUBLES_EQUAL(250.0, box.left_px, 4.0);
  DOUBLES_EQUAL(430.0, box.right_px, 4.0);
  DOUBLES_EQUAL(150.0, box.top_px, 4.0);
  DOUBLES_EQUAL(350.0, box.bottom_px, 4.0);
  CHECK(box.left_is_line && box.right_is_line);
  CHECK(box.inliers <= ip.max_inliers_in_opening);  // the flight limit (2): the box edges touch the wall
  CHECK(box.outliers >= 20);
}

TEST(VisionIngress, DetectorReportsNothingOnAPlainWall) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat img(480, 640, CV_8U);
  cv::RNG rng(6);
  rng.fill(img, cv::RNG::UNIFORM, 90, 200);
  std::vector<vision::Point2> px;
  std::vector<std::uint8_t> in;
  for (int k = 0; k < 400; ++k) { px.push_back({rng.uniform(5.0, 635.0), rng.uniform(5.0, 475.0)}); in.push_back(1); }
  for (int k = 0; k < 10; ++k) { px.push_back({rng.uniform(5.0, 635.0), rng.uniform(5.0, 475.0)}); in.push_back(0); }
  vision::OpeningBox box;
  CHECK(!det.detect(img, px.data(), in.data(), static_cast<int>(px.size()), box));
}

// The paper's failure: the strongest straight lines are wall texture (here bright seams on the
// wall, far stronger than the opening's edges), and the opening's edge step is weak and
// changes sign along the side (the room behind is partly brighter, partly darker than the
// wall). The box comes from the inlier/outlier geometry and its edges snap to the opening's
// own step in the gap between outliers and wall inliers, not to the seams.
TEST(VisionIngress, EdgesSnapToTheOpeningNotToStrongerWallLines) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat img(480, 640, CV_8U);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, 120, 160);
  cv::GaussianBlur(img, img, cv::Size(3, 3), 0.8);
  for (int x : {120, 226, 456, 540}) img.colRange(x, x + 3).setTo(cv::Scalar(250));  // seams
  for (int y : {90, 136, 356}) img.rowRange(y, y + 3).setTo(cv::Scalar(250));
  const cv::Rect open(240, 150, 200, 190);  // x 240..440, y 150..340
  img(cv::Rect(240, 150, 200, 95)).setTo(cv::Scalar(110));  // behind: darker above ...
  img(cv::Rect(240, 245, 200, 95)).setTo(cv::Scalar(175));  // ... brighter below
  std::vector<vision::Point2> px;
  std::vector<std::uint8_t> in;
  for (int k = 0; k < 900; ++k) {
    const vision::Point2 p{rng.uniform(5.0, 635.0), rng.uniform(5.0, 475.0)};
    if (open.contains(cv::Point(static_cast<int>(p.x), static_cast<int>(p.y)))) continue;
    px.push_back(p);
    in.push_back(1);
  }
  for (int k = 0; k < 40; ++k) {  // outliers well inside the opening (edges are featureless)
    px.push_back({rng.uniform(262.0, 420.0), rng.uniform(170.0, 320.0)});
    in.push_back(0);
  }
  vision::OpeningBox box;
  CHECK(det.detect(img, px.data(), in.data(), static_cast<int>(px.size()), box));
  DOUBLES_EQUAL(239.5, box.left_px, 1.0);
  DOUBLES_EQUAL(439.5, box.right_px, 1.0);
  DOUBLES_EQUAL(149.5, box.top_px, 1.0);
  DOUBLES_EQUAL(339.5, box.bottom_px, 1.0);
  CHECK(box.left_is_line && box.right_is_line && box.top_is_line && box.bottom_is_line);
  CHECK_EQUAL(0, box.inliers);
}

// An opening partly out of view is not a measurable opening: with the closed-box rule the
// block must not touch the border.
TEST(VisionIngress, OpeningCutByTheBorderIsNotReported) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat img(480, 640, CV_8U);
  cv::RNG rng(8);
  rng.fill(img, cv::RNG::UNIFORM, 120, 160);
  const cv::Rect open(500, 150, 140, 190);  // runs off the right border
  img(open).setTo(cv::Scalar(40));
  std::vector<vision::Point2> px;
  std::vector<std::uint8_t> in;
  for (int k = 0; k < 900; ++k) {
    const vision::Point2 p{rng.uniform(5.0, 635.0), rng.uniform(5.0, 475.0)};
    if (open.contains(cv::Point(static_cast<int>(p.x), static_cast<int>(p.y)))) continue;
    px.push_back(p);
    in.push_back(1);
  }
  for (int k = 0; k < 40; ++k) { px.push_back({rng.uniform(510.0, 636.0), rng.uniform(160.0, 330.0)}); in.push_back(0); }
  vision::OpeningBox box;
  CHECK(!det.detect(img, px.data(), in.data(), static_cast<int>(px.size()), box));
}

// Forward camera: flying straight at the wall gives almost no wall/room parallax near the
// focus of expansion, so no frame may serve as the reference; the same distance flown along
// the wall gives references (the pipeline then solves, whatever the opening outcome).
TEST(VisionIngress, ReferenceFrameNeedsBaselineAcrossTheForwardAxis) {
  IngressRun run;
  const vision::synth::Scene sc = vision::synth::ingress_scene(1.6, -0.3, 0.3, 0.9, 1.5, true);
  vision::synth::RenderOptions o;
  o.supersample = 1;
  auto fly = [&](double dx_m, double dy_m) {
    run.pipe.reset();
    int no_ref = 0, solved = 0;
    for (int k = 0; k < 8; ++k) {
      const vision::VehiclePose v = at(dx_m * k / 7.0, -0.1 + dy_m * k / 7.0, 1.2);
      o.seed = 10 + k;
      const cv::Mat img = vision::synth::render(sc, run.cam, v, o);
      const vision::VisionResult r = run.pipe.process_frame(vision::FrameIn{&img, 33333u * k, v, true});
      no_ref += r.reason == vision::Reject::kNoReference ? 1 : 0;
      solved += (r.valid || r.n_plane1_inliers > 0) ? 1 : 0;
    }
    return std::make_pair(no_ref, solved);
  };
  const auto towards = fly(0.25, 0.0);
  CHECK_EQUAL(8, towards.first);
  CHECK_EQUAL(0, towards.second);
  const auto along = fly(0.0, 0.25);
  CHECK(along.second >= 2);
}

// One side of the opening without wall features (plain wall strip up to the image border):
// the block is accepted only because that edge is a measured depth step (the room behind the
// opening moves differently from the wall between the reference and the current frame).
TEST(VisionIngress, FeaturelessSideIsMeasuredAtTheDepthStep) {
  vision::IngressParams ip;
  ip.max_inliers_in_opening = 2;
  ip.min_opening_outliers = 16;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat wall(480, 640, CV_8U), room(480, 700, CV_8U);
  cv::RNG rng(21);
  rng.fill(wall, cv::RNG::UNIFORM, 90, 200);
  cv::GaussianBlur(wall, wall, cv::Size(5, 5), 1.5);
  rng.fill(room, cv::RNG::UNIFORM, 20, 120);
  cv::GaussianBlur(room, room, cv::Size(5, 5), 1.5);
  const cv::Rect open(120, 140, 260, 220);  // x 120..380, y 140..360
  cv::Mat cur = wall.clone(), ref = wall.clone();
  // Identity wall motion; the room behind shifts 12 px between the frames (parallax).
  room(cv::Rect(40, 0, 640, 480))(open).copyTo(cur(open));
  room(cv::Rect(28, 0, 640, 480))(open).copyTo(ref(open));
  std::vector<vision::Point2> px;
  std::vector<std::uint8_t> in;
  for (int k = 0; k < 900; ++k) {  // wall inliers, none left of the opening (featureless strip)
    const vision::Point2 p{rng.uniform(30.0, 610.0), rng.uniform(30.0, 450.0)};
    if (p.x < open.x + open.width + 4 && p.x > open.x - 200 && p.y > open.y - 4 && p.y < open.y + open.height + 4) continue;
    px.push_back(p);
    in.push_back(1);
  }
  for (int k = 0; k < 40; ++k) {
    px.push_back({rng.uniform(140.0, 360.0), rng.uniform(160.0, 340.0)});
    in.push_back(0);
  }
  vision::OpeningBox box;
  // Without the wall's motion there is no depth step: the open side cannot be measured.
  CHECK(!det.detect(cur, px.data(), in.data(), static_cast<int>(px.size()), box) || !box.left_is_line);
  det.set_wall_motion(&ref, Eigen::Matrix3d::Identity());
  CHECK(det.detect(cur, px.data(), in.data(), static_cast<int>(px.size()), box));
  CHECK(box.left_is_line);
  DOUBLES_EQUAL(120.0, box.left_px, 3.0);
  DOUBLES_EQUAL(380.0, box.right_px, 3.0);
}

// A sideways sweep moves the room behind a horizontal edge along that edge: its wall-motion
// residual shows only where the room has texture across the motion (a line of print, a crate's
// top) and the "depth step" then lands on that line inside the opening. With wall features
// beside such a side, its edge is the wall's own intensity step.
TEST(VisionIngress, HorizontalEdgesUnderASidewaysSweepStayOnTheWallEdge) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat wall(480, 700, CV_8U), room(480, 700, CV_8U, cv::Scalar(100));
  cv::RNG rng(5);
  rng.fill(wall, cv::RNG::UNIFORM, 120, 160);
  cv::GaussianBlur(wall, wall, cv::Size(3, 3), 0.8);
  for (int band_y : {180, 300})  // dashed lines behind the opening, across the sweep
    for (int x = 0; x < 700; x += 20) room(cv::Rect(x, band_y, 10, 6)).setTo(cv::Scalar(30));
  SweptOpeningScene sc(wall, room, rng);
  for (int k = 0; k < 40; ++k) {  // the room's features: dash ends on the two lines
    sc.add_room_feature({rng.uniform(250.0, 430.0), (k % 2 == 0 ? 185.0 : 301.0) + rng.uniform(-1.0, 1.0)});
  }
  vision::OpeningBox box;
  CHECK(sc.detect(det, box));
  CHECK(box.top_is_line && box.bottom_is_line && box.left_is_line && box.right_is_line);
  DOUBLES_EQUAL(149.5, box.top_px, 1.5);
  DOUBLES_EQUAL(339.5, box.bottom_px, 1.5);
  DOUBLES_EQUAL(239.5, box.left_px, 1.5);
  DOUBLES_EQUAL(439.5, box.right_px, 1.5);
}

// The session-4 fault behind every low height: a crate behind the opening, its top a bright
// line (stronger than the opening's own bottom edge) between the outliers and the wall. Under a
// sideways sweep the wall's motion runs along the bottom edge, so the depth step cannot place
// it, and the first strong intensity step from the wall took the crate's top, 25 px inside.
// The rows of textured crate side just inside the edge move with the room, not the wall: the
// edge is between the last row the wall's motion explains and the first it does not.
TEST(VisionIngress, BottomEdgeBehindWhichACrateTopShowsStaysOnTheWallEdge) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat wall(480, 700, CV_8U), room(480, 700, CV_8U);
  cv::RNG rng(9);
  rng.fill(wall, cv::RNG::UNIFORM, 100, 180);
  cv::GaussianBlur(wall, wall, cv::Size(3, 3), 0.8);
  rng.fill(room, cv::RNG::UNIFORM, 60, 140);  // the room and the crate's side: textured
  cv::GaussianBlur(room, room, cv::Size(3, 3), 0.8);
  room(cv::Rect(0, 305, 700, 10)).setTo(cv::Scalar(230));  // the crate's top: bright, uniform along the sweep
  SweptOpeningScene sc(wall, room, rng);
  for (int k = 0; k < 40; ++k) {  // the room's features, none on the crate below its top
    sc.add_room_feature({rng.uniform(250.0, 430.0), rng.uniform(170.0, 295.0)});
  }
  vision::OpeningBox box;
  CHECK(sc.detect(det, box));
  CHECK(box.bottom_is_line && box.top_is_line);
  DOUBLES_EQUAL(339.5, box.bottom_px, 1.5);
  DOUBLES_EQUAL(149.5, box.top_px, 1.5);
}

// Seed 8 run 29 (a 0.574 m opening refused at 0.537 m): under the sideways sweep a vertical
// side was placed at the depth step, the split of the wall-motion residual, and a uniform strip
// of room next to the edge (no residual whatever its motion) moved that split 30 px inside. The
// wall band puts the edge after the last column the wall's motion explains, before the first
// room column it does not, at the wall's own step.
TEST(VisionIngress, VerticalEdgeWithAUniformStripBehindItStaysOnTheWallEdge) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat wall(480, 700, CV_8U), room(480, 700, CV_8U);
  cv::RNG rng(11);
  rng.fill(wall, cv::RNG::UNIFORM, 100, 180);
  cv::GaussianBlur(wall, wall, cv::Size(3, 3), 0.8);
  rng.fill(room, cv::RNG::UNIFORM, 20, 100);
  cv::GaussianBlur(room, room, cv::Size(3, 3), 0.8);
  room(cv::Rect(445, 0, 35, 480)).setTo(cv::Scalar(60));  // current image columns 405..440
  SweptOpeningScene sc(wall, room, rng);
  for (int k = 0; k < 40; ++k) {  // the room's features, none on the strip
    sc.add_room_feature({rng.uniform(250.0, 395.0), rng.uniform(165.0, 325.0)});
  }
  vision::OpeningBox box;
  CHECK(sc.detect(det, box));
  CHECK_TEXT(box.left_is_line && box.right_is_line,
             ("left " + std::to_string(box.left_px) + " right " + std::to_string(box.right_px)).c_str());
  DOUBLES_EQUAL(439.5, box.right_px, 1.5);
  DOUBLES_EQUAL(239.5, box.left_px, 1.5);
}

// The check that keeps a plane behind the real wall from being taken for the wall: the
// features inside a found opening must triangulate behind the wall plane. (Campaign seed 8
// run 4: a sparse gravel wall around a 0.93 m opening was out-featured by the room behind it;
// the room wall became the "wall", a crate in front of it the "opening", and the opening was
// put 2.9 m behind the real wall: the vehicle flew into the wall.)
TEST(VisionIngress, OpeningFeaturesMustTriangulateBehindTheWallPlane) {
  // Camera 2 looks along +z; the wall plane is z = 2 m in camera 2 (n = (0, 0, 1), d = 2).
  // Camera 1 sits 0.2 m to the side: X2 = X1 + T with T = (-0.2, 0, 0).
  vision::CamPlane wall;
  wall.n = Eigen::Vector3d(0, 0, 1);
  wall.d_m = 2.0;
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d T(-0.2, 0, 0);
  auto pair_at = [&](double x, double y, double z, vision::Point2& a, vision::Point2& b) {
    const Eigen::Vector3d X2(x, y, z), X1 = X2 - T;
    a = {X1.x() / X1.z(), X1.y() / X1.z()};
    b = {X2.x() / X2.z(), X2.y() / X2.z()};
  };
  vision::Point2 x1[20], x2[20];
  std::uint8_t mask[20];
  for (int k = 0; k < 20; ++k) {  // a room 1.5 m behind the wall
    pair_at(-0.3 + 0.03 * k, 0.1 * (k % 5) - 0.2, 3.5, x1[k], x2[k]);
    mask[k] = 1;
  }
  int behind = 0, front = 0;
  CHECK(vision::opening_behind_plane(x1, x2, mask, 20, R, T, wall, 0.05, 0.6, &behind, &front));
  CHECK_EQUAL(20, behind);
  CHECK_EQUAL(0, front);
  for (int k = 0; k < 20; ++k) pair_at(-0.3 + 0.03 * k, 0.1 * (k % 5) - 0.2, 1.6, x1[k], x2[k]);  // in front
  CHECK_FALSE(vision::opening_behind_plane(x1, x2, mask, 20, R, T, wall, 0.05, 0.6, &behind, &front));
  CHECK_EQUAL(0, behind);
  CHECK_EQUAL(20, front);
  // A few bad matches on the wall itself (undecided) or in front do not veto a real opening.
  for (int k = 0; k < 20; ++k) pair_at(-0.3 + 0.03 * k, 0.1 * (k % 5) - 0.2, k < 14 ? 3.5 : (k < 17 ? 2.0 : 1.5), x1[k], x2[k]);
  CHECK(vision::opening_behind_plane(x1, x2, mask, 20, R, T, wall, 0.05, 0.6, &behind, &front));
  CHECK_EQUAL(14, behind);
  CHECK_EQUAL(3, front);
  // No parallax (no baseline): nothing decided, so not an opening.
  CHECK_FALSE(vision::opening_behind_plane(x2, x2, mask, 20, R, Eigen::Vector3d::Zero(), wall, 0.05, 0.6));
}

// A quadrotor rolls 10-17 degrees when it starts or stops a sideways leg (60 cm series seed 3
// run 7: 41 of 249 refinement views read more than 15 mm wide, the flight's width +12 mm). The
// opening's sides are then slanted in the image, the edge profiles (summed along each side)
// smear, and the box grows to the slanted sides' outer ends. Given the camera's roll, the
// detector turns the image upright first and finds the level view's box. (With the turn
// disabled this view's left edge is 243.8 px, not 239.5: checked.)
TEST(VisionIngress, RolledCameraFindsTheLevelBoxWhenTurnedUpright) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat wall(480, 700, CV_8U), room(480, 700, CV_8U);
  cv::RNG rng(17);
  rng.fill(wall, cv::RNG::UNIFORM, 100, 180);
  cv::GaussianBlur(wall, wall, cv::Size(3, 3), 0.8);
  rng.fill(room, cv::RNG::UNIFORM, 20, 100);
  cv::GaussianBlur(room, room, cv::Size(3, 3), 0.8);
  SweptOpeningScene sc(wall, room, rng);
  for (int k = 0; k < 40; ++k) sc.add_room_feature({rng.uniform(250.0, 430.0), rng.uniform(165.0, 325.0)});
  // The same view from a camera rolled 12 degrees about its axis (through the principal point):
  // image pixel x shows level pixel up(x); the wall's motion starts from the level pixel.
  const double roll = 12.0 * M_PI / 180.0, c = std::cos(roll), s = std::sin(roll), cx = 319.5, cy = 239.5;
  cv::Mat up_of(2, 3, CV_64F);
  up_of.at<double>(0, 0) = c; up_of.at<double>(0, 1) = s; up_of.at<double>(0, 2) = cx - c * cx - s * cy;
  up_of.at<double>(1, 0) = -s; up_of.at<double>(1, 1) = c; up_of.at<double>(1, 2) = cy + s * cx - c * cy;
  cv::Mat rolled;
  cv::warpAffine(sc.cur, rolled, up_of, sc.cur.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  std::vector<vision::Point2> px_rolled;
  for (const vision::Point2& p : sc.px) {  // image of a level pixel: the inverse turn
    const double dx = p.x - cx, dy = p.y - cy;
    px_rolled.push_back({cx + c * dx - s * dy, cy + s * dx + c * dy});
  }
  Eigen::Matrix3d up_h = Eigen::Matrix3d::Identity();
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < 3; ++k) up_h(r, k) = up_of.at<double>(r, k);
  const int n = static_cast<int>(sc.px.size());
  auto detect_rolled = [&](vision::OpeningBox& box) {
    det.set_wall_motion(&sc.ref, sc.h_cr * up_h);
    det.set_roll(roll, cx, cy);
    return det.detect(rolled, px_rolled.data(), sc.in.data(), n, box);
  };
  vision::OpeningBox level, upright;
  CHECK(sc.detect(det, level));
  DOUBLES_EQUAL(239.5, level.left_px, 1.5);
  DOUBLES_EQUAL(439.5, level.right_px, 1.5);
  CHECK(detect_rolled(upright));
  CHECK(upright.left_is_line && upright.right_is_line && upright.top_is_line && upright.bottom_is_line);
  DOUBLES_EQUAL(239.5, upright.left_px, 1.5);
  DOUBLES_EQUAL(439.5, upright.right_px, 1.5);
  DOUBLES_EQUAL(149.5, upright.top_px, 1.5);
  DOUBLES_EQUAL(339.5, upright.bottom_px, 1.5);
  // The box maps back onto the rolled image's opening: its upright centre is the image of the
  // opening's centre.
  double x = 0, y = 0;
  det.to_image(339.5, 244.5, x, y);
  DOUBLES_EQUAL(cx + c * 20.0 - s * 5.0, x, 1e-9);
  DOUBLES_EQUAL(cy + s * 20.0 + c * 5.0, y, 1e-9);
  CHECK(det.in_box(upright, px_rolled.back()));
}

// The roll the pipeline gives the detector turns a rolled camera's image of a vertical line
// (a door post in front of it) upright, whichever way the vehicle rolls.
TEST(VisionIngress, CameraRollTurnsAVerticalLineUpright) {
  vision::CameraModel cam = vision::synth::eval_camera();
  vision::synth::set_forward_mount(cam, 0.05, 0.0, 0.0);
  for (double roll_deg : {-15.0, -3.0, 0.0, 12.0}) {
    vision::VehiclePose v = at(0.0, 0.0, 1.2);
    v.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(roll_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()));
    const double roll = vision::camera_roll_rad(v, cam);
    DOUBLES_EQUAL(std::fabs(roll_deg) * M_PI / 180.0, std::fabs(roll), 1e-6);
    vision::Point2 q[2];
    for (int k = 0; k < 2; ++k) {  // a post 1.5 m ahead, 0.3 m to the left, 0.4 m tall
      const Eigen::Vector3d X_c = vision::world_to_cam(v, cam, Eigen::Vector3d(1.55, 0.3, 1.0 + 0.4 * k));
      q[k] = vision::project_normalised(cam, X_c.x() / X_c.z(), X_c.y() / X_c.z());
    }
    // Upright (as OpeningDetector::to_upright): turned by -roll about the principal point.
    auto upright_x = [&](const vision::Point2& p) {
      return cam.cx + std::cos(roll) * (p.x - cam.cx) + std::sin(roll) * (p.y - cam.cy);
    };
    CHECK(std::fabs(q[1].x - q[0].x) > (roll_deg == 0.0 ? -1.0 : 5.0));  // slanted in the image
    DOUBLES_EQUAL(upright_x(q[0]), upright_x(q[1]), 0.5);                // upright: vertical
  }
}

// Session 5's rule inside the wall band: the edge is the band's STRONGEST step, not the first
// strong one from the wall side (the rule without a band). A band may also hold a step of the
// wall's own surface the wall's motion cannot confirm: here a uniform painted strip along the
// top edge (rows 138..149, no texture along the sweep: neither wall nor room), brighter than
// the wall, whose rim with the textured wall is about 0.85 of the opening's edge. The first
// step at least 0.8 of the peak from the wall side would be that rim, 12 px outside the edge
// (seed 3 run 12 of the 60 cm series: width 0.621 -> 0.606 m with the strongest step).
TEST(VisionIngress, InTheWallBandTheEdgeIsTheStrongestStepNotTheFirstStrongOne) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  cv::Mat wall(480, 700, CV_8U), room(480, 700, CV_8U);
  cv::RNG rng(23);
  rng.fill(wall, cv::RNG::UNIFORM, 125, 155);
  cv::GaussianBlur(wall, wall, cv::Size(3, 3), 0.8);
  wall(cv::Rect(0, 138, 700, 12)).setTo(cv::Scalar(190));  // the strip, 50 DN above the wall
  rng.fill(room, cv::RNG::UNIFORM, 110, 150);                // the room, ~60 DN below the strip
  cv::GaussianBlur(room, room, cv::Size(3, 3), 0.8);
  SweptOpeningScene sc(wall, room, rng);
  // The strip is uniform: no wall features on it (nothing to track).
  for (std::size_t k = 0; k < sc.px.size();) {
    if (sc.px[k].y >= 134.0 && sc.px[k].y < 150.0) {
      sc.px.erase(sc.px.begin() + static_cast<std::ptrdiff_t>(k));
      sc.in.erase(sc.in.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      ++k;
    }
  }
  for (int k = 0; k < 40; ++k) sc.add_room_feature({rng.uniform(250.0, 430.0), rng.uniform(165.0, 325.0)});
  vision::OpeningBox box;
  CHECK(sc.detect(det, box));
  CHECK(box.top_is_line);
  DOUBLES_EQUAL(149.5, box.top_px, 1.5);
  DOUBLES_EQUAL(339.5, box.bottom_px, 1.5);
}

namespace {

// Seed 62 run 14 of the 60 cm series (session 7), as a controlled image: the opening's bottom
// edge near the image's lower border with no wall features below it (the border's
// feature-free margin), and behind it a crate: its front face, textured but moving with the
// room, fills the opening's lowest rows; above it the crate's top (bright, uniform) and the far
// room (strongly textured). The room's features all lie above the crate's top. The wall's
// motion is wall_dx_px across, wall_dy_px down the image (the reference then does not see the
// image's last wall_dy_px rows).
struct CrateBelowOpeningScene : DetectorFrames {
  const cv::Rect open{240, 150, 200, 190};  // bottom edge between rows 339 and 340
  CrateBelowOpeningScene(int wall_dx_px, int wall_dy_px, std::uint64_t seed) {
    cv::RNG rng(seed);
    cv::Mat wall(520, 720, CV_8U), room(520, 720, CV_8U);
    rng.fill(wall, cv::RNG::UNIFORM, 100, 180);
    cv::GaussianBlur(wall, wall, cv::Size(3, 3), 0.8);
    rng.fill(room, cv::RNG::UNIFORM, 20, 220);  // the far room: print, a back wall
    cv::Mat face = room(cv::Rect(0, 310, 720, 210));  // the crate's face (from image row 290 down)
    rng.fill(face, cv::RNG::UNIFORM, 130, 200);  // brighter than the wall (lit from above), as in the run
    room(cv::Rect(0, 300, 720, 10)).setTo(cv::Scalar(230));  // its top: image rows 280..290
    cv::GaussianBlur(room, room, cv::Size(3, 3), 0.8);
    // Current pixel (x, y) is wall (40 + x, 20 + y); the reference sees the wall moved by
    // (wall_dx_px, wall_dy_px) and the room by a third of that across (it is farther).
    cur = wall(cv::Rect(40, 20, 640, 480)).clone();
    ref = wall(cv::Rect(40 - wall_dx_px, 20 - wall_dy_px, 640, 480)).clone();
    room(cv::Rect(40, 20, 640, 480))(open).copyTo(cur(open));
    const cv::Rect open_ref = open + cv::Point(wall_dx_px, wall_dy_px);
    room(cv::Rect(40 - wall_dx_px / 3, 20, 640, 480))(open).copyTo(ref(open_ref));
    h_cr(0, 2) = wall_dx_px;
    h_cr(1, 2) = wall_dy_px;
    for (int k = 0; k < 900; ++k) {  // wall inliers; none below the opening across its columns
      const vision::Point2 p{rng.uniform(5.0, 635.0), rng.uniform(5.0, 475.0)};
      if (p.x > open.x - 40 && p.x < open.x + open.width + 40 && p.y > open.y - 4) continue;
      add_feature(p, true);
    }
    for (int k = 0; k < 40; ++k) {  // beside the opening, at its rows (its sides are walled)
      const vision::Point2 p{k % 2 == 0 ? rng.uniform(170.0, 232.0) : rng.uniform(448.0, 510.0), rng.uniform(155.0, 335.0)};
      add_feature(p, true);
    }
    for (int k = 0; k < 40; ++k) {  // the room's features: none on the crate
      const vision::Point2 p{rng.uniform(250.0, 430.0), rng.uniform(165.0, 262.0)};
      add_feature(p, false);
    }
  }
};

}  // namespace

// The bottom side has no wall features beside it, so before session 7 it was placed only at
// the depth step: the split of the gap's wall-motion residual with the largest mean change,
// which lies at the far room (strong residual) above the crate's top, not at the wall's end
// below the crate's face (moderate residual): the edge 60 px inside (seed 62 run 14: 148 mm,
// refused as too low). The band (the wall rows the wall's motion explains, up to the first
// two it does not) is the wall, measured: the edge is at its end.
TEST(VisionIngress, BottomEdgeWithoutWallFeaturesBelowIsTheWallsEndNotTheFarRoom) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  CrateBelowOpeningScene sc(6, 0, 31);
  vision::OpeningBox box;
  CHECK(sc.detect(det, box));
  CHECK_TEXT(box.bottom_is_line, ("bottom " + std::to_string(box.bottom_px)).c_str());
  DOUBLES_EQUAL(339.5, box.bottom_px, 1.5);
  DOUBLES_EQUAL(149.5, box.top_px, 1.5);
  DOUBLES_EQUAL(239.5, box.left_px, 1.5);
  DOUBLES_EQUAL(439.5, box.right_px, 1.5);
}

// The same with the wall moving down the image as well: the reference does not see the image's
// last rows, so the gap's wall end starts with rows that have no residual at all. They are no
// evidence: the wall's run starts after them (else the band had no wall rows and the side fell
// back to the depth step, on the far room).
TEST(VisionIngress, RowsTheReferenceDoesNotSeeDoNotEndTheWallRun) {
  vision::IngressParams ip;
  vision::OpeningDetector det;
  CHECK(det.init(640, 480, ip));
  CrateBelowOpeningScene sc(6, 6, 32);
  vision::OpeningBox box;
  CHECK(sc.detect(det, box));
  CHECK_TEXT(box.bottom_is_line, ("bottom " + std::to_string(box.bottom_px)).c_str());
  DOUBLES_EQUAL(339.5, box.bottom_px, 1.5);
}

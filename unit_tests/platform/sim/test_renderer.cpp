// Renderer geometry and photometry: projection accuracy, plane-induced homography, occlusion,
// openings, exposure and noise.
#include <cmath>
#include <vector>

#include <CppUTest/TestHarness.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <unistd.h>

#include "renderer.hpp"
#include "rng.hpp"
#include "scenario.hpp"
#include "texture.hpp"

namespace {

// Black floor, one small white square (the top of a 2 x 2 cm box with black sides).
sim::Scenario dot_scene(double k1, double k2) {
  sim::Scenario sc;
  sc.name = "dot";
  sc.scene.floor = sim::make_texture(sim::TextureKind::kPlain, 0.01, 0.0, 0);
  sc.scene.floor.size_px = 64;
  sc.scene.background_dn = 0.0;
  sim::BoxSpec b;
  b.name = "dot";
  b.size_m = {0.02, 0.02, 0.01};
  b.center_xy_m = {0.3, 0.2};
  b.top = sim::make_texture(sim::TextureKind::kPlain, 0.001, 200.0, 0);
  b.top.size_px = 64;
  b.side = sim::make_texture(sim::TextureKind::kPlain, 0.001, 0.0, 0);
  b.side.size_px = 64;
  sc.scene.boxes.push_back(b);
  sc.mission.target_box = "dot";
  sc.vehicle.start_xy_m = {-1.0, -1.0};
  sc.camera.k1 = k1;
  sc.camera.k2 = k2;
  sc.camera.noise_dn = 0.0;
  return sc;
}

// Intensity-weighted centroid in a window.
Eigen::Vector2d centroid(const std::vector<std::uint8_t>& img, int W, int H, const Eigen::Vector2d& around, int half) {
  double sx = 0, sy = 0, s = 0;
  for (int y = std::max(0, static_cast<int>(around.y()) - half); y <= std::min(H - 1, static_cast<int>(around.y()) + half); ++y) {
    for (int x = std::max(0, static_cast<int>(around.x()) - half); x <= std::min(W - 1, static_cast<int>(around.x()) + half); ++x) {
      const double v = img[static_cast<std::size_t>(y * W + x)];
      sx += v * x;
      sy += v * y;
      s += v;
    }
  }
  return s > 0 ? Eigen::Vector2d(sx / s, sy / s) : Eigen::Vector2d(-1, -1);
}

void check_dot_projection(double k1, double k2) {
  sim::Scenario sc = dot_scene(k1, k2);
  sim::Renderer r;
  std::string err;
  CHECK_TEXT(r.init(sc, &err), err.c_str());
  r.set_noise_enabled(false);
  std::vector<std::uint8_t> img(r.frame_bytes());
  const Eigen::Vector3d top_centre(0.3, 0.2, 0.01);
  // Several vehicle poses: the dot near the centre and well off-axis, with tilt.
  const double poses[][6] = {{0.3, 0.2, 1.0, 0, 0, 0},         {0.1, 0.05, 1.1, 0.05, -0.08, 0.4},
                             {0.4, 0.3, 0.9, -0.1, 0.05, 1.2}, {0.15, 0.3, 1.3, 0.0, -0.1, -0.7}};
  for (const auto& p : poses) {
    const Eigen::Matrix3d R = sim::rotation_from_euler_zyx(p[3], p[4], p[5]);
    const Eigen::Vector3d pos(p[0], p[1], p[2]);
    CHECK(r.render_body(R, pos, sc.camera.exposure_us, 0, img.data(), img.size()));
    Eigen::Matrix3d R_wc;
    Eigen::Vector3d C_w;
    r.camera().camera_pose(R, pos, R_wc, C_w);
    Eigen::Vector2d px;
    CHECK(r.camera().project_world(R_wc, C_w, top_centre, px));
    CHECK_TEXT(px.x() > 20 && px.x() < 620 && px.y() > 20 && px.y() < 460,
               ("dot out of view at " + std::to_string(px.x()) + "," + std::to_string(px.y())).c_str());
    const Eigen::Vector2d c = centroid(img, r.width(), r.height(), px, 15);
    const double e = (c - px).norm();
    CHECK_TEXT(e < 0.3, ("projection error " + std::to_string(e) + " px").c_str());
  }
}

sim::Scenario floor_scene() {
  sim::Scenario sc;
  sc.name = "floor";
  sc.scene.floor = sim::make_texture(sim::TextureKind::kGravel, 0.002, 120.0, 7);
  sc.scene.floor.size_px = 1024;
  sim::BoxSpec b;  // a landing mission needs a target; keep it out of view
  b.name = "far";
  b.size_m = {0.2, 0.2, 0.1};
  b.center_xy_m = {10.0, 10.0};
  sc.scene.boxes.push_back(b);
  sc.mission.target_box = "far";
  sc.camera.noise_dn = 0.0;
  return sc;
}

}  // namespace

TEST_GROUP(SimRenderer){};

TEST(SimRenderer, KnownPointProjectsWithinTenthsOfPixel) { check_dot_projection(0.0, 0.0); }

TEST(SimRenderer, KnownPointProjectsWithDistortion) { check_dot_projection(-0.25, 0.08); }

TEST(SimRenderer, MountAxesFollowConventions) {
  // Down camera, level vehicle: a point ahead of the vehicle appears in the upper image half,
  // a point to its left in the left half.
  sim::CameraModel cam = sim::CameraModel::from_spec(sim::CameraSpec{});
  Eigen::Matrix3d R_wc;
  Eigen::Vector3d C;
  cam.camera_pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1), R_wc, C);
  Eigen::Vector2d ahead, left;
  CHECK(cam.project_world(R_wc, C, Eigen::Vector3d(0.3, 0, 0), ahead));
  CHECK(cam.project_world(R_wc, C, Eigen::Vector3d(0, 0.3, 0), left));
  CHECK(ahead.y() < 239.5);
  DOUBLES_EQUAL(319.5, ahead.x(), 1e-9);
  CHECK(left.x() < 319.5);
  DOUBLES_EQUAL(239.5, left.y(), 1e-9);
}

TEST(SimRenderer, FloorHomographyMatchesPlaneInducedHomography) {
  sim::Scenario sc = floor_scene();
  sim::Renderer r;
  std::string err;
  CHECK_TEXT(r.init(sc, &err), err.c_str());
  r.set_noise_enabled(false);
  std::vector<std::uint8_t> a(r.frame_bytes()), b(r.frame_bytes());
  const Eigen::Matrix3d R1 = sim::rotation_from_euler_zyx(0.02, -0.03, 0.1);
  const Eigen::Vector3d p1(0.0, 0.0, 1.0);
  const Eigen::Matrix3d R2 = sim::rotation_from_euler_zyx(-0.04, 0.05, 0.18);
  const Eigen::Vector3d p2(0.08, -0.05, 0.95);
  CHECK(r.render_body(R1, p1, sc.camera.exposure_us, 0, a.data(), a.size()));
  CHECK(r.render_body(R2, p2, sc.camera.exposure_us, 1, b.data(), b.size()));
  // Analytic homography of the floor z = 0 from camera 1 to camera 2: x2 ~ K R21 (I - t n^T / d) K^-1 x1.
  Eigen::Matrix3d Rw1, Rw2;
  Eigen::Vector3d C1, C2;
  r.camera().camera_pose(R1, p1, Rw1, C1);
  r.camera().camera_pose(R2, p2, Rw2, C2);
  const Eigen::Matrix3d K = r.camera().K();
  const Eigen::Matrix3d R21 = Rw2.transpose() * Rw1;
  const Eigen::Vector3d t21 = Rw2.transpose() * (C1 - C2);
  const Eigen::Vector3d n1 = Rw1.transpose() * Eigen::Vector3d(0, 0, 1);  // floor normal, camera 1
  const double d1 = -C1.z();  // n1 . X1 for every floor point X1 (camera-1 coordinates)
  const Eigen::Matrix3d H = K * (R21 + t21 * n1.transpose() / d1) * K.inverse();
  // Dense check: refine a homography from the analytic one by ECC image alignment of the two
  // renders. If the renderer's geometry were off, the refined warp would move away from H.
  cv::Mat ma(r.height(), r.width(), CV_8UC1, a.data()), mb(r.height(), r.width(), CV_8UC1, b.data());
  cv::Mat Hcv(3, 3, CV_32F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Hcv.at<float>(i, j) = static_cast<float>(H(i, j) / H(2, 2));
  }
  cv::Mat Hr = Hcv.clone();
  double cc = 0.0;
  try {
    cc = cv::findTransformECC(ma, mb, Hr, cv::MOTION_HOMOGRAPHY,
                              cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-7), cv::noArray(), 1);
  } catch (const cv::Exception& e) {
    FAIL(e.what());
  }
  CHECK_TEXT(cc > 0.95, ("correlation after alignment " + std::to_string(cc)).c_str());
  double worst = 0;
  for (double u = 40; u < 620; u += 90) {
    for (double v = 40; v < 460; v += 90) {
      const Eigen::Vector3d x2 = H * Eigen::Vector3d(u, v, 1);
      const double w = Hr.at<float>(2, 0) * u + Hr.at<float>(2, 1) * v + Hr.at<float>(2, 2);
      const double fu = (Hr.at<float>(0, 0) * u + Hr.at<float>(0, 1) * v + Hr.at<float>(0, 2)) / w;
      const double fv = (Hr.at<float>(1, 0) * u + Hr.at<float>(1, 1) * v + Hr.at<float>(1, 2)) / w;
      worst = std::max(worst, std::hypot(fu - x2.x() / x2.z(), fv - x2.y() / x2.z()));
    }
  }
  CHECK_TEXT(worst < 0.2, ("image-aligned vs analytic homography differ by " + std::to_string(worst) + " px").c_str());
  // A wrong homography (the floor 2 cm higher) must be detectably worse: the test can fail.
  const Eigen::Matrix3d Hwrong = K * (R21 + t21 * n1.transpose() / (d1 + 0.02)) * K.inverse();
  double moved = 0;
  for (double u = 40; u < 620; u += 90) {
    const Eigen::Vector3d x2 = H * Eigen::Vector3d(u, 240, 1), y2 = Hwrong * Eigen::Vector3d(u, 240, 1);
    moved = std::max(moved, (x2.hnormalized() - y2.hnormalized()).norm());
  }
  CHECK(moved > 4 * worst);
}

TEST(SimRenderer, PlatformOccludesFloorAndLooksDifferent) {
  sim::Scenario sc;
  CHECK(sim::load_scenario_file("tables/scenarios/landing_a.toml", sc).ok);
  sim::Renderer r;
  std::string err;
  CHECK_TEXT(r.init(sc, &err), err.c_str());
  std::vector<std::uint8_t> img(r.frame_bytes());
  const sim::BoxSpec& b = sc.scene.boxes[0];
  // Directly above the platform centre at 1 m: the image centre shows the platform top.
  const Eigen::Vector3d pos(b.center_xy_m[0], b.center_xy_m[1], 1.0);
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), pos, sc.camera.exposure_us, 0, img.data(), img.size()));
  cv::Mat m(r.height(), r.width(), CV_8UC1, img.data());
  const double centre_mean = cv::mean(m(cv::Rect(300, 220, 40, 40)))[0];
  const double corner_mean = cv::mean(m(cv::Rect(0, 0, 60, 60)))[0];
  // Paper top (mean 175 DN) is much brighter than the carpet floor (105 DN).
  CHECK_TEXT(centre_mean > corner_mean + 30, (std::to_string(centre_mean) + " vs " + std::to_string(corner_mean)).c_str());
}

TEST(SimRenderer, APhotographOnAWallStandsUprightAndReadsAsPrintedFromItsFront) {
  // A photograph bright in its top-left quarter only, one repeat covering the wall's width.
  const std::string path = "/tmp/sim_renderer_upright_" + std::to_string(getpid()) + ".png";
  cv::Mat photo(32, 64, CV_8UC1, cv::Scalar(40));
  photo(cv::Rect(0, 0, 32, 16)).setTo(cv::Scalar(220));  // image rows 0..15, columns 0..31
  CHECK(cv::imwrite(path, photo));
  sim::Scenario sc = sim::default_ingress_scenario();
  sim::WallSpec& w = sc.scene.walls[0];
  w.texture.kind = sim::TextureKind::kFile;
  w.texture.file = path;
  w.texture.contrast = 1.0;
  w.texture.texel_m = w.width_m / 64.0;  // 4 m wide, 2 m high: rows 0..15 from 1 to 2 m up
  sc.camera.noise_dn = 0.0;
  sim::Renderer r;
  std::string err;
  const bool ok = r.init(sc, &err);
  std::remove(path.c_str());
  CHECK_TEXT(ok, err.c_str());
  std::vector<std::uint8_t> img(r.frame_bytes());
  // From the wall's front (its normal's side, the start side), facing it 1.5 m away, 1 m up.
  const Eigen::Vector3d pos(1.5, 0.0, 1.0);
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), pos, sc.camera.exposure_us, 0, img.data(), img.size()));
  cv::Mat m(r.height(), r.width(), CV_8UC1, img.data());
  // About 1.3 m up, 0.55 m left and right of the wall's centre (beside the opening); and 0.7 m
  // up on the left.
  const double upper_left = cv::mean(m(cv::Rect(50, 90, 20, 20)))[0];
  const double upper_right = cv::mean(m(cv::Rect(570, 90, 20, 20)))[0];
  const double lower_left = cv::mean(m(cv::Rect(50, 380, 20, 20)))[0];
  CHECK_TEXT(upper_left > 2.0 * upper_right && upper_left > 2.0 * lower_left,
             (std::to_string(upper_left) + " upper left, " + std::to_string(upper_right) + " upper right, " +
              std::to_string(lower_left) + " lower left")
                 .c_str());
}

TEST(SimRenderer, OpeningShowsWhatIsBehind) {
  sim::Scenario sc = sim::default_ingress_scenario();
  sc.scene.walls[0].texture = sim::make_texture(sim::TextureKind::kPlain, 0.002, 200.0, 0);
  sc.scene.walls[0].texture.size_px = 64;
  sc.scene.walls[1].texture = sim::make_texture(sim::TextureKind::kPlain, 0.002, 40.0, 0);
  sc.scene.walls[1].texture.size_px = 64;
  sc.camera.noise_dn = 0.0;
  sim::Renderer r;
  std::string err;
  CHECK_TEXT(r.init(sc, &err), err.c_str());
  std::vector<std::uint8_t> img(r.frame_bytes());
  // Facing +x (the wall) from 1.5 m, camera at the opening's height (lever arm is along x).
  const Eigen::Vector3d pos(1.5, 0.0, 1.2);
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), pos, sc.camera.exposure_us, 0, img.data(), img.size()));
  cv::Mat m(r.height(), r.width(), CV_8UC1, img.data());
  const double inside = cv::mean(m(cv::Rect(310, 230, 20, 20)))[0];   // through the opening: back wall
  const double wall = cv::mean(m(cv::Rect(310, 20, 20, 20)))[0];      // above the opening: front wall
  // Front wall 200 DN and back wall 40 DN, both under the same side light.
  CHECK_TEXT(inside < 0.3 * wall && wall > 80, (std::to_string(inside) + " / " + std::to_string(wall)).c_str());
  // The opening's edges land where the pinhole model puts them (60 cm at 1.5 m - 0.08 m lever arm).
  const double half_px = r.camera().fx() * 0.3 / (3.0 - 1.5 - 0.08);
  const int row = 240;
  int left_edge = -1;
  for (int x = 0; x < 319; ++x) {
    if (img[static_cast<std::size_t>(row * r.width() + x)] < 70) {
      left_edge = x;
      break;
    }
  }
  DOUBLES_EQUAL(319.5 - half_px, left_edge, 1.0);
}

TEST(SimRenderer, ExposureScalesBrightnessAndNoiseIsSeeded) {
  sim::Scenario sc = floor_scene();
  sc.camera.noise_dn = 2.0;
  sim::Renderer r;
  std::string err;
  CHECK_TEXT(r.init(sc, &err), err.c_str());
  std::vector<std::uint8_t> a(r.frame_bytes()), b(r.frame_bytes()), c(r.frame_bytes());
  const Eigen::Vector3d pos(0, 0, 1.0);
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), pos, 5000.0, 3, a.data(), a.size()));
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), pos, 5000.0, 3, b.data(), b.size()));
  CHECK(a == b);  // same frame index: same noise, same image
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), pos, 5000.0, 4, b.data(), b.size()));
  CHECK(a != b);  // next frame: fresh noise
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), pos, 2500.0, 3, c.data(), c.size()));
  cv::Mat ma(r.height(), r.width(), CV_8UC1, a.data()), mc(r.height(), r.width(), CV_8UC1, c.data());
  DOUBLES_EQUAL(0.5, cv::mean(mc)[0] / cv::mean(ma)[0], 0.03);
}

TEST(SimRenderer, RejectsBadCallsWithoutCrashing) {
  sim::Renderer r;
  std::vector<std::uint8_t> img(640 * 480);
  CHECK_FALSE(r.render_body(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1), 5000, 0, img.data(), img.size()));
  sim::Scenario bad = floor_scene();
  bad.scene.floor.kind = sim::TextureKind::kFile;
  bad.scene.floor.file = "/nonexistent.png";
  std::string err;
  CHECK_FALSE(r.init(bad, &err));
  CHECK(err.find("scene.floor.file") != std::string::npos);
  CHECK(r.init(floor_scene(), &err));
  CHECK_FALSE(r.render_body(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 1), 5000, 0, img.data(), img.size() - 1));
  CHECK_FALSE(r.render_body(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, NAN), 5000, 0, img.data(), img.size()));
}

TEST(SimRenderer, MipmappingAveragesFineTexture) {
  // A 1-texel checker seen from far away must render as its mean grey (no aliasing pattern).
  sim::Scenario sc = floor_scene();
  sc.scene.floor = sim::make_texture(sim::TextureKind::kChecker, 0.002, 128.0, 0);
  sc.scene.floor.checker_m = 0.002;
  sc.scene.floor.size_px = 256;
  sim::Renderer r;
  std::string err;
  CHECK_TEXT(r.init(sc, &err), err.c_str());
  r.set_noise_enabled(false);
  std::vector<std::uint8_t> img(r.frame_bytes());
  CHECK(r.render_body(sim::rotation_from_euler_zyx(0.1, 0.2, 0.3), Eigen::Vector3d(0, 0, 3.0), 5000, 0, img.data(), img.size()));
  cv::Mat m(r.height(), r.width(), CV_8UC1, img.data());
  cv::Scalar mean, sd;
  cv::meanStdDev(m, mean, sd);
  CHECK_TEXT(sd[0] < 6.0, ("aliasing: stddev " + std::to_string(sd[0])).c_str());
}

// The helper thread only changes who computes a row of tiles, never the pixels: frames of the
// landing scene (platform edges, occlusion, supersampled boundaries) and of the ingress scene
// (wall with an opening, what lies behind) are byte-identical with one thread and with two,
// noise included. The SIL telemetry hash depends on this.
namespace {
void check_threads_match(const sim::Scenario& sc, const Eigen::Vector3d& base) {
  sim::Renderer one, two;
  one.set_threads(1);
  std::string err;
  CHECK_TEXT(one.init(sc, &err), err.c_str());
  CHECK_TEXT(two.init(sc, &err), err.c_str());
  CHECK_EQUAL(1, one.threads());
  CHECK_EQUAL(2, two.threads());
  std::vector<std::uint8_t> a(one.frame_bytes()), b(two.frame_bytes());
  for (std::uint32_t k = 0; k < 12; ++k) {
    const double t = 0.4 * k;
    const Eigen::Matrix3d R = sim::rotation_from_euler_zyx(0.15 * std::sin(t), 0.15 * std::cos(t), 0.3 * t);
    const Eigen::Vector3d p = base + Eigen::Vector3d(0.25 * std::cos(t), 0.25 * std::sin(t), 0.1 * std::sin(2 * t));
    std::fill(a.begin(), a.end(), 0);
    std::fill(b.begin(), b.end(), 255);
    CHECK(one.render_body(R, p, sc.camera.exposure_us, k, a.data(), a.size()));
    CHECK(two.render_body(R, p, sc.camera.exposure_us, k, b.data(), b.size()));
    std::size_t diff = 0;
    for (std::size_t i = 0; i < a.size(); ++i) diff += a[i] != b[i] ? 1 : 0;
    CHECK_EQUAL_TEXT(0u, diff, ("frame " + std::to_string(k) + ": pixels differ").c_str());
  }
}
}  // namespace

TEST(SimRenderer, TwoThreadsRenderTheSameLandingFramesAsOne) {
  const sim::Scenario sc = sim::default_landing_scenario();
  const auto& b = sc.scene.boxes.front();
  check_threads_match(sc, Eigen::Vector3d(b.center_xy_m[0] - 0.2, b.center_xy_m[1], 1.1));
}

TEST(SimRenderer, TwoThreadsRenderTheSameIngressFramesAsOne) {
  check_threads_match(sim::default_ingress_scenario(), Eigen::Vector3d(1.5, 0.0, 1.2));
}

TEST(SimRenderer, OneThreadAfterTwoStillRenders) {
  // Switching a started renderer to one thread keeps working (the helper just idles).
  sim::Renderer r;
  std::string err;
  CHECK_TEXT(r.init(sim::default_landing_scenario(), &err), err.c_str());
  std::vector<std::uint8_t> a(r.frame_bytes()), b(r.frame_bytes());
  const Eigen::Vector3d p(0.5, 0.5, 1.2);
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), p, 5000.0, 7, a.data(), a.size()));
  r.set_threads(1);
  CHECK_EQUAL(1, r.threads());
  CHECK(r.render_body(Eigen::Matrix3d::Identity(), p, 5000.0, 7, b.data(), b.size()));
  CHECK(a == b);
}


TEST(SimRenderer, FourLaneTextureSampleEqualsScalarSample) {
  // The renderer's runs filter four pixels at once; each lane must be exactly the scalar
  // sample() (bit for bit), for lanes at different levels, blended or not, wrapped, clamped.
  sim::TextureSpec spec = sim::make_texture(sim::TextureKind::kCarpet, 0.0025, 120.0, 3);
  spec.size_px = 256;
  sim::Texture tex;
  std::string err;
  CHECK_TEXT(tex.build(spec, 42, &err), err.c_str());
  sim::Rng rng(7);
  const float max_lod = static_cast<float>(tex.levels()) + 1.0f;
  int blended = 0;
  for (int i = 0; i < 20000; ++i) {
    sim::v4f u, v, lod;
    for (int k = 0; k < 4; ++k) {
      u[k] = static_cast<float>(rng.uniform(-3000.0, 3000.0));
      v[k] = static_cast<float>(rng.uniform(-3000.0, 3000.0));
      // Half the quads share a level (as neighbouring pixels do), half mix levels.
      lod[k] = static_cast<float>(i % 2 == 0 && k > 0 ? lod[0] + 0.01f * k : rng.uniform(-1.0, max_lod));
    }
    const sim::v4f got = tex.sample4(u, v, lod);
    for (int k = 0; k < 4; ++k) {
      const float want = tex.sample(u[k], v[k], lod[k]);
      if (got[k] != want) {
        FAIL(("lane " + std::to_string(k) + " u " + std::to_string(u[k]) + " v " + std::to_string(v[k]) + " lod " +
              std::to_string(lod[k]) + ": " + std::to_string(got[k]) + " != " + std::to_string(want)).c_str());
      }
      const float frac = lod[k] - std::floor(lod[k]);
      blended += (lod[k] > 0.0f && lod[k] < tex.levels() - 1 && frac > 0.3f && frac < 0.7f) ? 1 : 0;
    }
  }
  CHECK(blended > 10000);  // the two-level path was exercised, not just the single-level one
}

#include <CppUTest/TestHarness.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "wait_until.hpp"
#include "plat/camera.hpp"

using namespace plat;
using fsw::dev::CameraFrameMeta;
using fsw::dev::DevStatus;

namespace {
std::string make_tmp_dir() {
  char tmpl[] = "/tmp/plat_cam_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? std::string(d) : std::string("/tmp");
}
void remove_dir(const std::string& d) {
  const std::string cmd = "rm -rf '" + d + "'";
  CHECK_EQUAL(0, std::system(cmd.c_str()));
}
}  // namespace

TEST_GROUP(Convert) {};

TEST(Convert, BgrGray16AndBgraBecomeMono8) {
  std::vector<std::uint8_t> out(8 * 4);
  cv::Mat bgr(4, 8, CV_8UC3, cv::Scalar(0, 0, 255));  // pure red
  CHECK(convert_to_mono8(bgr, 8, 4, out.data(), out.size()) == ConvertResult::kOk);
  CHECK_EQUAL(76, out[0]);  // 0.299 * 255
  cv::Mat g16(4, 8, CV_16UC1, cv::Scalar(0x8000));
  CHECK(convert_to_mono8(g16, 8, 4, out.data(), out.size()) == ConvertResult::kOk);
  CHECK_EQUAL(128, out[31]);
  cv::Mat g8(4, 8, CV_8UC1, cv::Scalar(17));
  CHECK(convert_to_mono8(g8, 8, 4, out.data(), out.size()) == ConvertResult::kOk);
  CHECK_EQUAL(17, out[5]);
  cv::Mat bgra(4, 8, CV_8UC4, cv::Scalar(255, 255, 255, 0));
  CHECK(convert_to_mono8(bgra, 8, 4, out.data(), out.size()) == ConvertResult::kOk);
  CHECK_EQUAL(255, out[0]);
}

TEST(Convert, WrongInputIsReportedNotRescaled) {
  std::vector<std::uint8_t> out(8 * 4, 9);
  CHECK(convert_to_mono8(cv::Mat(), 8, 4, out.data(), out.size()) == ConvertResult::kEmpty);
  CHECK(convert_to_mono8(cv::Mat(5, 8, CV_8UC1), 8, 4, out.data(), out.size()) == ConvertResult::kWrongSize);
  CHECK(convert_to_mono8(cv::Mat(4, 8, CV_32FC1), 8, 4, out.data(), out.size()) == ConvertResult::kUnsupportedFormat);
  CHECK(convert_to_mono8(cv::Mat(4, 8, CV_8UC1), 8, 4, out.data(), 10) == ConvertResult::kBufferTooSmall);
  CHECK_EQUAL(9, out[0]);
}

TEST_GROUP(V4l2Camera) {
  ManualClock clock;
};

TEST(V4l2Camera, MissingDeviceIsNotOpenAndCounted) {
  V4l2Camera cam(clock);
  V4l2CameraConfig cfg;
  cfg.device = "/dev/video-does-not-exist";
  CHECK(cam.open(cfg) == DevStatus::kNotOpen);
  CHECK_EQUAL(1u, cam.counters().open_failures);
  std::vector<std::uint8_t> buf(640 * 480);
  CameraFrameMeta m;
  CHECK(cam.grab(buf.data(), buf.size(), m) == DevStatus::kNotOpen);
  CHECK(cam.state() == CameraState::kClosed);
}

TEST(V4l2Camera, CaptureThreadDeliversFramesAndReportsWrongFormatAndEnd) {
  const std::string dir = make_tmp_dir();
  // Three good 32x24 frames, then one of the wrong size: the camera must count it.
  for (int i = 0; i < 3; ++i) {
    cv::Mat img(24, 32, CV_8UC3, cv::Scalar(10 * (i + 1), 10 * (i + 1), 10 * (i + 1)));
    char name[256];
    std::snprintf(name, sizeof name, "%s/f_%03d.png", dir.c_str(), i);
    CHECK(cv::imwrite(name, img));
  }
  char bad[256];
  std::snprintf(bad, sizeof bad, "%s/f_%03d.png", dir.c_str(), 3);
  CHECK(cv::imwrite(bad, cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))));

  V4l2Camera cam(clock);
  V4l2CameraConfig cfg;
  cfg.device = dir + "/f_%03d.png";
  cfg.backend = V4l2CameraConfig::Backend::kImageSequence;
  cfg.width = 32;
  cfg.height = 24;
  cfg.frame_rate_hz = 200.0;
  cfg.lost_after_failures = 3;
  CHECK(cam.open(cfg) == DevStatus::kOk);
  std::vector<std::uint8_t> buf(32 * 24);
  CameraFrameMeta m;
  int got = 0;
  std::uint8_t first_value = 0;
  // Until the capture thread reports the end of the sequence (bounded in wall time, not in
  // polls: on a loaded machine the thread may be scheduled late).
  int wrong_width = 0;
  (void)test_support::wait_until(
      [&] {
        const DevStatus st = cam.grab(buf.data(), buf.size(), m);
        if (st == DevStatus::kOk) {
          if (got == 0) first_value = buf[0];
          ++got;
          if (m.width != 32) ++wrong_width;
        }
        return cam.state() != CameraState::kRunning;
      },
      30000, 1000);
  CHECK_EQUAL(0, wrong_width);
  CHECK(got >= 1);
  CHECK(first_value == 10 || first_value == 20 || first_value == 30);
  CHECK(cam.state() == CameraState::kEnded);
  const CameraCounters c = cam.counters();
  CHECK_EQUAL(3u, c.frames_captured);
  CHECK_EQUAL(1u, c.wrong_format);
  CHECK_EQUAL(3u, c.frames_delivered + c.frames_dropped);
  CHECK(cam.grab(buf.data(), 10, m) == DevStatus::kError);
  CHECK_EQUAL(1u, cam.counters().small_buffer);
  cam.close();
  remove_dir(dir);
}

TEST_GROUP(ReplayCamera) {
  ManualClock clock;
};

TEST(ReplayCamera, PlaysIndexWithPosesInOrder) {
  const std::string dir = make_tmp_dir();
  std::ofstream idx(dir + "/index.csv");
  idx << "sequence,exposure_mid_us,exposure_us,file,x_m,y_m,z_m,qw,qx,qy,qz\n";
  for (int i = 0; i < 3; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06d.pgm", i);
    CHECK(cv::imwrite(dir + "/" + name, cv::Mat(6, 8, CV_8UC1, cv::Scalar(100 + i))));
    idx << (i + 1) << "," << (1000 + 33333 * i) << ",2000," << name << "," << i << ",0,1.5,1,0,0,0\n";
  }
  idx << "garbage line\n";
  idx.close();
  ReplayCamera cam(clock);
  ReplayConfig cfg{dir, 8, 6, 10, false, false};
  CHECK(cam.open(cfg) == DevStatus::kOk);
  CHECK_EQUAL(3u, cam.frame_count());
  CHECK_EQUAL(1u, cam.skipped_files());
  std::vector<std::uint8_t> buf(48);
  CameraFrameMeta m;
  fsw::dev::PoseSample p;
  for (int i = 0; i < 3; ++i) {
    CHECK(cam.grab(buf.data(), buf.size(), m) == DevStatus::kOk);
    CHECK_EQUAL(100 + i, buf[47]);
    CHECK_EQUAL(static_cast<std::uint64_t>(1000 + 33333 * i), m.exposure_mid_us);
    CHECK(cam.last_pose(p));
    DOUBLES_EQUAL(i, p.position_m[0], 0);
  }
  CHECK(cam.grab(buf.data(), buf.size(), m) == DevStatus::kNoData);
  CHECK(cam.ended());
  remove_dir(dir);
}

TEST(ReplayCamera, FolderOfImagesWithoutIndexAndBadInputs) {
  const std::string dir = make_tmp_dir();
  CHECK(cv::imwrite(dir + "/b.png", cv::Mat(6, 8, CV_8UC1, cv::Scalar(2))));
  CHECK(cv::imwrite(dir + "/a.png", cv::Mat(6, 8, CV_8UC1, cv::Scalar(1))));
  CHECK(cv::imwrite(dir + "/c.png", cv::Mat(3, 3, CV_8UC1, cv::Scalar(3))));  // wrong size
  ReplayCamera cam(clock);
  CHECK(cam.open(ReplayConfig{dir, 8, 6, 10, true, true}) == DevStatus::kOk);
  CHECK_EQUAL(2u, cam.frame_count());
  CHECK_EQUAL(1u, cam.skipped_files());
  std::vector<std::uint8_t> buf(48);
  CameraFrameMeta m;
  clock.set(777);
  CHECK(cam.grab(buf.data(), buf.size(), m) == DevStatus::kOk);
  CHECK_EQUAL(1, buf[0]);  // name order
  CHECK_EQUAL(777u, m.exposure_mid_us);
  fsw::dev::PoseSample p;
  CHECK_FALSE(cam.last_pose(p));
  CHECK(cam.grab(buf.data(), buf.size(), m) == DevStatus::kOk);
  CHECK(cam.grab(buf.data(), buf.size(), m) == DevStatus::kOk);  // loops
  CHECK_EQUAL(1, buf[0]);
  ReplayCamera none(clock);
  CHECK(none.open(ReplayConfig{dir + "/nope", 8, 6, 10, false, false}) == DevStatus::kNotOpen);
  CHECK(none.grab(buf.data(), buf.size(), m) == DevStatus::kNotOpen);
  CHECK(!none.last_error().empty());
  remove_dir(dir);
}

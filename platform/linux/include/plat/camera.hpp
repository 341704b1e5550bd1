// Cameras for the flight software: a V4L2 camera through OpenCV's VideoCapture, and a replay
// source that plays a logger recording or a folder of images (with their poses when an
// index.csv is present). Both implement fsw::dev::CameraSource: 8-bit mono into the caller's
// buffer, never blocking, never throwing (every OpenCV call is inside try/catch).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fsw/devices.hpp"
#include "plat/clock.hpp"

namespace cv {
class Mat;
}

namespace plat {

// What converting a captured image to 8-bit mono can report.
enum class ConvertResult : std::uint8_t { kOk = 0, kEmpty, kWrongSize, kUnsupportedFormat, kBufferTooSmall };
const char* to_string(ConvertResult r);

// Converts 8UC1 / 8UC3 (BGR) / 8UC4 (BGRA) / 16UC1 (top 8 bits) into out (w*h bytes, stride w).
// The image must already be w x h: a camera delivering another size is misconfigured and is
// reported, not silently rescaled (the intrinsics would no longer match).
ConvertResult convert_to_mono8(const cv::Mat& in, std::uint16_t w, std::uint16_t h,
                               std::uint8_t* out, std::size_t capacity);

// Filled by the camera app from tables/camera.toml (keys: device, width, height, exposure_us,
// frame_rate_hz). backend kImageSequence opens an OpenCV image-sequence pattern such as
// "dir/frame_%03d.png" through the same capture thread (bench and tests).
struct V4l2CameraConfig {
  enum class Backend : std::uint8_t { kV4l2 = 0, kImageSequence = 1 };
  std::string device = "/dev/video0";
  Backend backend = Backend::kV4l2;
  std::uint16_t width = 640;
  std::uint16_t height = 480;
  std::uint32_t exposure_us = 0;      // 0 = camera's auto exposure
  double frame_rate_hz = 30.0;
  std::uint32_t lost_after_failures = 30;  // consecutive read failures before "device lost"
};

struct CameraCounters {
  std::uint32_t frames_captured = 0;
  std::uint32_t frames_delivered = 0;
  std::uint32_t frames_dropped = 0;    // captured but overwritten before grab() took them
  std::uint32_t read_failures = 0;
  std::uint32_t wrong_format = 0;      // frames of the wrong size or pixel format
  std::uint32_t open_failures = 0;
  std::uint32_t device_lost_events = 0;
  std::uint32_t small_buffer = 0;      // grab() given less than width*height bytes
};

enum class CameraState : std::uint8_t { kClosed = 0, kRunning, kLost, kEnded };
const char* to_string(CameraState s);

class V4l2Camera final : public fsw::dev::CameraSource {
 public:
  explicit V4l2Camera(const TimeSource& clock);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  // Opens the device, applies resolution/exposure/rate, allocates the frame buffers and starts
  // the capture thread. kNotOpen (counted) when the device is missing or refuses the format.
  fsw::dev::DevStatus open(const V4l2CameraConfig& cfg);
  void close();

  std::uint16_t width() const override { return cfg_.width; }
  std::uint16_t height() const override { return cfg_.height; }
  // Copies the newest frame. kNoData if none since the last call, kNotOpen when closed or the
  // device was lost, kError if the buffer is too small.
  fsw::dev::DevStatus grab(std::uint8_t* pixels, std::size_t capacity_bytes,
                           fsw::dev::CameraFrameMeta& meta) override;

  CameraState state() const { return state_.load(); }
  CameraCounters counters() const;
  void reset_counters();

 private:
  void capture_loop();
  bool read_one(std::uint8_t* dst);

  const TimeSource& clock_;
  V4l2CameraConfig cfg_;
  struct Impl;
  Impl* impl_ = nullptr;  // OpenCV objects, kept out of the header
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<CameraState> state_{CameraState::kClosed};

  mutable std::mutex mu_;  // guards the buffers, meta and counters below
  std::vector<std::uint8_t> latest_;  // newest converted frame (allocated at open)
  std::vector<std::uint8_t> work_;    // capture thread's conversion target
  fsw::dev::CameraFrameMeta latest_meta_{};
  std::uint32_t delivered_seq_ = 0;
  bool have_latest_ = false;
  CameraCounters counters_{};
};

// Replay of a recording. Folder layout (what apps/logger writes, and what a hand-made
// dataset provides):
//   <dir>/index.csv   header line, then one line per frame:
//                     sequence,exposure_mid_us,exposure_us,file,x_m,y_m,z_m,qw,qx,qy,qz
//                     (pose columns optional; file relative to <dir>)
//   <dir>/*.pgm|png   the frames
// Without index.csv every .png/.pgm/.jpg in the folder is played in name order, no poses.
struct ReplayConfig {
  std::string path;
  std::uint16_t width = 640;   // every frame must be this size (checked at open)
  std::uint16_t height = 480;
  std::uint32_t max_frames = 600;  // bounds the memory taken at open
  bool loop = false;
  bool retime_to_clock = false;  // stamp frames with clock time (live fsw) instead of recorded
};

class ReplayCamera final : public fsw::dev::CameraSource {
 public:
  explicit ReplayCamera(const TimeSource& clock) : clock_(clock) {}

  // Loads (and converts) every frame at open: no file I/O or allocation in grab().
  fsw::dev::DevStatus open(const ReplayConfig& cfg);
  std::uint16_t width() const override { return cfg_.width; }
  std::uint16_t height() const override { return cfg_.height; }
  fsw::dev::DevStatus grab(std::uint8_t* pixels, std::size_t capacity_bytes,
                           fsw::dev::CameraFrameMeta& meta) override;

  std::size_t frame_count() const { return metas_.size(); }
  bool ended() const { return ended_; }
  // Pose recorded with the frame grab() returned last (false if the recording has none).
  bool last_pose(fsw::dev::PoseSample& out) const;
  const std::string& last_error() const { return error_; }
  std::uint32_t skipped_files() const { return skipped_; }

 private:
  bool load_index(const std::string& dir);
  bool load_folder(const std::string& dir);
  bool load_image(const std::string& file, std::size_t slot);

  const TimeSource& clock_;
  ReplayConfig cfg_;
  std::vector<std::uint8_t> pixels_;
  std::vector<fsw::dev::CameraFrameMeta> metas_;
  std::vector<fsw::dev::PoseSample> poses_;
  std::vector<bool> has_pose_;
  std::size_t next_ = 0;
  std::size_t last_ = SIZE_MAX;
  bool open_ = false;
  bool ended_ = false;
  std::uint32_t skipped_ = 0;
  std::string error_;
};

}  // namespace plat

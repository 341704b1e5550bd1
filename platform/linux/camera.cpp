#include "plat/camera.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace plat {

using fsw::dev::CameraFrameMeta;
using fsw::dev::DevStatus;

const char* to_string(ConvertResult r) {
  switch (r) {
    case ConvertResult::kOk: return "ok";
    case ConvertResult::kEmpty: return "empty";
    case ConvertResult::kWrongSize: return "wrong_size";
    case ConvertResult::kUnsupportedFormat: return "unsupported_format";
    case ConvertResult::kBufferTooSmall: return "buffer_too_small";
  }
  return "unknown";
}

const char* to_string(CameraState s) {
  switch (s) {
    case CameraState::kClosed: return "closed";
    case CameraState::kRunning: return "running";
    case CameraState::kLost: return "lost";
    case CameraState::kEnded: return "ended";
  }
  return "unknown";
}

ConvertResult convert_to_mono8(const cv::Mat& in, std::uint16_t w, std::uint16_t h,
                               std::uint8_t* out, std::size_t capacity) {
  const std::size_t need = static_cast<std::size_t>(w) * h;
  if (out == nullptr || capacity < need) return ConvertResult::kBufferTooSmall;
  try {
    if (in.empty()) return ConvertResult::kEmpty;
    if (in.cols != w || in.rows != h) return ConvertResult::kWrongSize;
    // dst wraps the caller's buffer: OpenCV writes straight into it, no reallocation since
    // size and type already match.
    cv::Mat dst(h, w, CV_8UC1, out);
    switch (in.type()) {
      case CV_8UC1: in.copyTo(dst); break;
      case CV_8UC3: cv::cvtColor(in, dst, cv::COLOR_BGR2GRAY); break;
      case CV_8UC4: cv::cvtColor(in, dst, cv::COLOR_BGRA2GRAY); break;
      case CV_16UC1: in.convertTo(dst, CV_8UC1, 1.0 / 256.0); break;
      default: return ConvertResult::kUnsupportedFormat;
    }
    if (dst.data != out) return ConvertResult::kUnsupportedFormat;  // OpenCV reallocated
  } catch (const cv::Exception&) {
    return ConvertResult::kUnsupportedFormat;
  }
  return ConvertResult::kOk;
}

struct V4l2Camera::Impl {
  cv::VideoCapture cap;
  cv::Mat raw;
};

V4l2Camera::V4l2Camera(const TimeSource& clock) : clock_(clock) {}

V4l2Camera::~V4l2Camera() { close(); }

void V4l2Camera::close() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (impl_ != nullptr) {
    try {
      impl_->cap.release();
    } catch (...) {
      // release failing leaves nothing to clean up on our side
    }
    delete impl_;
    impl_ = nullptr;
  }
  state_.store(CameraState::kClosed);
}

DevStatus V4l2Camera::open(const V4l2CameraConfig& cfg) {
  close();
  cfg_ = cfg;
  if (cfg_.width == 0 || cfg_.height == 0 || cfg_.frame_rate_hz <= 0.0) {
    std::lock_guard<std::mutex> lk(mu_);
    ++counters_.open_failures;
    return DevStatus::kNotOpen;
  }
  impl_ = new Impl;
  bool ok = false;
  try {
    const int api = cfg_.backend == V4l2CameraConfig::Backend::kV4l2 ? cv::CAP_V4L2 : cv::CAP_IMAGES;
    ok = impl_->cap.open(cfg_.device, api);
    if (ok && cfg_.backend == V4l2CameraConfig::Backend::kV4l2) {
      // Ask for the configured mode; success is checked on real frames (drivers ignore
      // unsupported settings silently).
      (void)impl_->cap.set(cv::CAP_PROP_FRAME_WIDTH, cfg_.width);
      (void)impl_->cap.set(cv::CAP_PROP_FRAME_HEIGHT, cfg_.height);
      (void)impl_->cap.set(cv::CAP_PROP_FPS, cfg_.frame_rate_hz);
      (void)impl_->cap.set(cv::CAP_PROP_BUFFERSIZE, 1);  // newest frame, not a backlog
      if (cfg_.exposure_us > 0) {
        (void)impl_->cap.set(cv::CAP_PROP_AUTO_EXPOSURE, 1);  // V4L2 manual mode
        // V4L2 absolute exposure is in 100 us units.
        (void)impl_->cap.set(cv::CAP_PROP_EXPOSURE, cfg_.exposure_us / 100.0);
      }
    }
    ok = ok && impl_->cap.isOpened();
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) {
    delete impl_;
    impl_ = nullptr;
    std::lock_guard<std::mutex> lk(mu_);
    ++counters_.open_failures;
    return DevStatus::kNotOpen;
  }
  const std::size_t n = static_cast<std::size_t>(cfg_.width) * cfg_.height;
  {
    std::lock_guard<std::mutex> lk(mu_);
    latest_.assign(n, 0);
    work_.assign(n, 0);
    have_latest_ = false;
    delivered_seq_ = 0;
    latest_meta_ = CameraFrameMeta{};
  }
  stop_.store(false);
  state_.store(CameraState::kRunning);
  thread_ = std::thread(&V4l2Camera::capture_loop, this);
  return DevStatus::kOk;
}

bool V4l2Camera::read_one(std::uint8_t* dst) {
  bool got = false;
  try {
    got = impl_->cap.read(impl_->raw);
  } catch (const cv::Exception&) {
    got = false;
  }
  if (!got) return false;
  const ConvertResult r = convert_to_mono8(impl_->raw, cfg_.width, cfg_.height, dst, work_.size());
  if (r != ConvertResult::kOk) {
    std::lock_guard<std::mutex> lk(mu_);
    ++counters_.wrong_format;
    return false;
  }
  return true;
}

void V4l2Camera::capture_loop() {
  using clk = std::chrono::steady_clock;
  const auto period = std::chrono::microseconds(static_cast<std::int64_t>(1e6 / cfg_.frame_rate_hz));
  auto next = clk::now();
  std::uint32_t consecutive_failures = 0;
  std::uint32_t seq = 0;
  while (!stop_.load()) {
    next += period;
    if (read_one(work_.data())) {
      consecutive_failures = 0;
      const std::uint64_t t = clock_.now_us();
      std::lock_guard<std::mutex> lk(mu_);
      latest_.swap(work_);
      ++seq;
      ++counters_.frames_captured;
      if (have_latest_) ++counters_.frames_dropped;  // previous frame never grabbed
      have_latest_ = true;
      latest_meta_.sequence = seq;
      latest_meta_.width = cfg_.width;
      latest_meta_.height = cfg_.height;
      latest_meta_.exposure_us = cfg_.exposure_us;
      // read() returns at end of readout; mid-exposure is half an exposure earlier.
      latest_meta_.exposure_mid_us = t > cfg_.exposure_us / 2 ? t - cfg_.exposure_us / 2 : 0;
    } else {
      ++consecutive_failures;
      std::lock_guard<std::mutex> lk(mu_);
      ++counters_.read_failures;
      if (consecutive_failures == cfg_.lost_after_failures) {
        ++counters_.device_lost_events;
        state_.store(cfg_.backend == V4l2CameraConfig::Backend::kImageSequence ? CameraState::kEnded
                                                                              : CameraState::kLost);
      }
    }
    // Image sequences return at once; pace them like a camera. V4L2 read() already blocks.
    std::this_thread::sleep_until(next);
    if (clk::now() > next + period) next = clk::now();  // don't try to catch up after a stall
  }
}

DevStatus V4l2Camera::grab(std::uint8_t* pixels, std::size_t capacity_bytes, CameraFrameMeta& meta) {
  std::lock_guard<std::mutex> lk(mu_);
  if (latest_.empty()) return DevStatus::kNotOpen;
  if (pixels == nullptr || capacity_bytes < latest_.size()) {
    ++counters_.small_buffer;
    return DevStatus::kError;
  }
  if (!have_latest_) {
    return state_.load() == CameraState::kRunning ? DevStatus::kNoData : DevStatus::kNotOpen;
  }
  std::memcpy(pixels, latest_.data(), latest_.size());
  meta = latest_meta_;
  have_latest_ = false;
  delivered_seq_ = latest_meta_.sequence;
  ++counters_.frames_delivered;
  return DevStatus::kOk;
}

CameraCounters V4l2Camera::counters() const {
  std::lock_guard<std::mutex> lk(mu_);
  return counters_;
}

void V4l2Camera::reset_counters() {
  std::lock_guard<std::mutex> lk(mu_);
  counters_ = CameraCounters{};
}

// ---------------------------------------------------------------- replay

namespace {
bool has_image_ext(const std::string& n) {
  const auto dot = n.rfind('.');
  if (dot == std::string::npos) return false;
  std::string e = n.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e == "png" || e == "pgm" || e == "jpg" || e == "jpeg" || e == "bmp";
}
}  // namespace

bool ReplayCamera::load_image(const std::string& file, std::size_t slot) {
  const std::size_t n = static_cast<std::size_t>(cfg_.width) * cfg_.height;
  try {
    const cv::Mat img = cv::imread(file, cv::IMREAD_UNCHANGED);
    return convert_to_mono8(img, cfg_.width, cfg_.height, pixels_.data() + slot * n, n) == ConvertResult::kOk;
  } catch (const cv::Exception&) {
    return false;
  }
}

bool ReplayCamera::load_index(const std::string& dir) {
  std::ifstream in(dir + "/index.csv");
  if (!in) return false;
  std::string line;
  if (!std::getline(in, line)) return false;  // header
  std::size_t lineno = 1;
  while (std::getline(in, line) && metas_.size() < cfg_.max_frames) {
    ++lineno;
    if (line.empty()) continue;
    std::istringstream ss(line);
    std::string f[11];
    std::size_t k = 0;
    while (k < 11 && std::getline(ss, f[k], ',')) ++k;
    if (k < 4) {
      ++skipped_;
      continue;
    }
    CameraFrameMeta m{};
    fsw::dev::PoseSample p{};
    bool pose = false;
    try {
      m.sequence = static_cast<std::uint32_t>(std::stoul(f[0]));
      m.exposure_mid_us = std::stoull(f[1]);
      m.exposure_us = static_cast<std::uint32_t>(std::stoul(f[2]));
      if (k == 11) {
        for (int i = 0; i < 3; ++i) p.position_m[i] = std::stod(f[4 + i]);
        for (int i = 0; i < 4; ++i) p.quat_wxyz[i] = std::stod(f[7 + i]);
        p.time_us = m.exposure_mid_us;
        p.frame_number = m.sequence;
        pose = true;
      }
    } catch (const std::exception&) {
      ++skipped_;  // a malformed line is skipped, not fatal: the rest of the log still plays
      continue;
    }
    m.width = cfg_.width;
    m.height = cfg_.height;
    const std::size_t slot = metas_.size();
    if (!load_image(dir + "/" + f[3], slot)) {
      ++skipped_;
      continue;
    }
    metas_.push_back(m);
    poses_.push_back(p);
    has_pose_.push_back(pose);
  }
  return true;
}

bool ReplayCamera::load_folder(const std::string& dir) {
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return false;
  std::vector<std::string> names;
  for (dirent* e = readdir(d); e != nullptr; e = readdir(d)) {
    const std::string n = e->d_name;
    if (has_image_ext(n)) names.push_back(n);
  }
  (void)closedir(d);
  std::sort(names.begin(), names.end());
  for (const std::string& n : names) {
    if (metas_.size() >= cfg_.max_frames) break;
    if (!load_image(dir + "/" + n, metas_.size())) {
      ++skipped_;
      continue;
    }
    CameraFrameMeta m{};
    m.sequence = static_cast<std::uint32_t>(metas_.size() + 1);
    m.width = cfg_.width;
    m.height = cfg_.height;
    metas_.push_back(m);
    poses_.push_back(fsw::dev::PoseSample{});
    has_pose_.push_back(false);
  }
  return true;
}

DevStatus ReplayCamera::open(const ReplayConfig& cfg) {
  cfg_ = cfg;
  open_ = false;
  ended_ = false;
  next_ = 0;
  last_ = SIZE_MAX;
  skipped_ = 0;
  metas_.clear();
  poses_.clear();
  has_pose_.clear();
  error_.clear();
  if (cfg_.width == 0 || cfg_.height == 0 || cfg_.max_frames == 0) {
    error_ = "replay: width, height and max_frames must be > 0";
    return DevStatus::kNotOpen;
  }
  try {
    pixels_.assign(static_cast<std::size_t>(cfg_.width) * cfg_.height * cfg_.max_frames, 0);
    metas_.reserve(cfg_.max_frames);
    poses_.reserve(cfg_.max_frames);
  } catch (const std::bad_alloc&) {
    error_ = "replay: not enough memory for max_frames";
    return DevStatus::kNotOpen;
  }
  const bool ok = load_index(cfg_.path) || load_folder(cfg_.path);
  if (!ok) {
    error_ = "replay: cannot read " + cfg_.path;
    return DevStatus::kNotOpen;
  }
  if (metas_.empty()) {
    error_ = "replay: no playable frames of the configured size in " + cfg_.path;
    return DevStatus::kNotOpen;
  }
  open_ = true;
  return DevStatus::kOk;
}

DevStatus ReplayCamera::grab(std::uint8_t* pixels, std::size_t capacity_bytes, CameraFrameMeta& meta) {
  if (!open_) return DevStatus::kNotOpen;
  const std::size_t n = static_cast<std::size_t>(cfg_.width) * cfg_.height;
  if (pixels == nullptr || capacity_bytes < n) return DevStatus::kError;
  if (next_ >= metas_.size()) {
    if (!cfg_.loop) {
      ended_ = true;
      return DevStatus::kNoData;
    }
    next_ = 0;
  }
  std::memcpy(pixels, pixels_.data() + next_ * n, n);
  meta = metas_[next_];
  if (cfg_.retime_to_clock) meta.exposure_mid_us = clock_.now_us();
  last_ = next_;
  ++next_;
  return DevStatus::kOk;
}

bool ReplayCamera::last_pose(fsw::dev::PoseSample& out) const {
  if (last_ >= metas_.size() || !has_pose_[last_]) return false;
  out = poses_[last_];
  return true;
}

}  // namespace plat

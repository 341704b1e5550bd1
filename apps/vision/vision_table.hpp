// Vision table schema (tables/vision.toml) and its typed view (vision::VisionParams).
#pragma once

#include <cstdint>

#include "fsw/table.hpp"
#include "pipeline.hpp"
#include "vision_params.hpp"

namespace vision {

struct AppParams {
  VisionParams pipeline;       // camera part is filled from tables/camera.toml
  Mode mode = Mode::kLanding;
  std::int64_t diag_period_frames = 30;  // diagnostic image every N processed frames, 0 = off
  std::int64_t diag_jpeg_quality = 60;
  std::int64_t hk_divisor = 30;          // housekeeping every N cycles
  std::int64_t worker_latency_us = 30000;  // lockstep model of one pipeline run
  // Frames processed per second out of the camera's stream (every 3rd frame at 30 Hz). The
  // paper's waypoints came at a few Hz; refinement takes <= max_per_vantage per vantage point.
  double process_rate_hz = 10.0;
  // false: VISION.SET_ACTIVE 0 is refused (vision processes all flight: ground debugging, A/B).
  bool allow_idle = true;
  double camera_rate_hz = 30.0;  // from tables/camera.toml (rate check, frame tolerance)
};

extern const fsw::TableSchema kTableSchema;
bool params_from_table(const fsw::TableImage& t, AppParams& out);
// process_rate_hz against the camera's rate: false (why filled) if vision would ask for
// frames faster than the camera makes them.
bool rate_valid(const AppParams& p, char* why, std::size_t cap);
// Frame period vision takes (us) and the half-camera-frame tolerance of camera::RateGate.
std::uint32_t process_period_us(const AppParams& p);
std::uint32_t frame_tolerance_us(const AppParams& p);

}  // namespace vision

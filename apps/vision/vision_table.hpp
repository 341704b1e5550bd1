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
};

extern const fsw::TableSchema kTableSchema;
bool params_from_table(const fsw::TableImage& t, AppParams& out);

}  // namespace vision

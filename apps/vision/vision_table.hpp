// Vision table schema (tables/vision.toml) and its typed view, vision::AppParams: the
// pipeline's parameters (vision_params.hpp) plus the shell's own keys, declared once here.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/table.hpp"
#include "pipeline.hpp"
#include "vision_params.hpp"

namespace vision {

#define VISION_MODE_PARAMS(F, I, B, S, A, E) \
  E(top, mode, Mode, kLanding, "landing", fsw::kTunable, "landing or ingress (VISION.SET_MODE changes it in flight)")

#define VISION_DIAG_PARAMS(F, I, B, S, A, E)                                                                   \
  I(diag, period_frames, std::int64_t, "frames", 0, 10000, 30, fsw::kTunable, "diagnostic image every N frames (0 off)") \
  I(diag, jpeg_quality, std::int64_t, "", 1, 100, 60, fsw::kTunable, "diagnostic JPEG quality")

#define VISION_SHELL_PARAMS(F, I, B, S, A, E)                                                                  \
  I(top, hk_divisor, std::int64_t, "cycles", 1, 1000, 30, fsw::kTunable, "housekeeping every N cycles")   \
  I(top, worker_latency_us, std::int64_t, "us", 0, 1000000, 100000, fsw::kStartupOnly,                    \
    "SIL and bench lockstep: the modelled time of one pipeline run on the target board (the worker is "  \
    "created with it at init; on the board the pipeline takes what it takes)")                          \
  F(top, process_rate_hz, "Hz", 0, 120, 0.0, fsw::kTunable,                                               \
    "rate cap, frames per second (<= camera rate_hz); 0 = uncapped: the worker takes the newest frame "  \
    "whenever it is free, as fast as the CPU allows")                                                    \
  B(top, allow_idle, true, fsw::kTunable, "VISION.SET_ACTIVE may idle vision (false: always processing)")

struct DiagParams {
  FSW_SECTION_FIELDS(VISION_DIAG_PARAMS)
};

struct AppParams {
  FSW_SECTION_FIELDS(VISION_MODE_PARAMS)
  VisionParams pipeline;  // camera part is filled from tables/camera.toml
  DiagParams diag;
  FSW_SECTION_FIELDS(VISION_SHELL_PARAMS)
  double camera_rate_hz = 30.0;  // from tables/camera.toml (rate check, frame tolerance)
};

extern const fsw::TableSchema kTableSchema;
// The copy of a validated vision table into the parameters (the camera part untouched);
// false if the image is not a vision table. Also derives pipeline.descriptor.
bool read_params(const fsw::TableImage& t, AppParams& out);
// Names of the E rows; false (out unchanged) for a name the enum does not have.
bool read_name(const fsw::TableImage& t, const char* key, Mode& out);
bool read_name(const fsw::TableImage& t, const char* key, DetectorKind& out);
// process_rate_hz against the camera's rate: false (why filled) if vision would ask for
// frames faster than the camera makes them.
bool rate_valid(const AppParams& p, char* why, std::size_t cap);
// The key-frame history reaches the landing reference's largest baseline: false (why
// filled) if tracker.history x keyframe_spacing_m < max_baseline_m.
bool tracker_valid(const AppParams& p, char* why, std::size_t cap);
// Frame period vision takes (us) and the half-camera-frame tolerance of camera::RateGate.
std::uint32_t process_period_us(const AppParams& p);
std::uint32_t frame_tolerance_us(const AppParams& p);

}  // namespace vision

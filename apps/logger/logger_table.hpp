// logger parameters (tables/logger.toml): declared once, here, with the table schema.
#pragma once

#include <cstdint>

#include "fsw/params.hpp"
#include "record_policy.hpp"

namespace logger {

// name, [type,] unit, min, max, default, flags, description. The store's geometry and the
// data pipe are set up once at start-up: restart to change them.
#define LOGGER_PARAMS(F, I, B, S, A)                                                                   \
  B(enabled, true, fsw::kTunable, "record from start-up (commands START/STOP change it)")             \
  S(root_dir, 1, fsw::kTableMaxString - 1, "build/logs", fsw::kStartupOnly,                           \
    "directory that holds one run_<time>_<pid>/ folder per boot")                                     \
  I(max_total_mb, std::uint32_t, "MiB", 1, 65536, 256, fsw::kStartupOnly,                             \
    "hard cap on all files this app writes; oldest files/segments are deleted first")                 \
  I(tlm_file_kb, std::uint32_t, "KiB", 4, 262144, 4096, fsw::kStartupOnly, "telemetry files rotate at this size") \
  I(frames_per_segment, std::uint32_t, "frames", 1, 10000, 100, fsw::kStartupOnly,                    \
    "frames per frames_NNNNNN/ folder (the unit of deletion)")                                        \
  B(record_frames, true, fsw::kTunable, "record camera frames from the frame pool")                   \
  I(frame_every, std::uint32_t, "frames", 1, 1000, 3, fsw::kTunable, "record every Nth new camera frame") \
  A(record_mids, std::uint16_t, "", 0x0800, 0x08FF, 1, RecordPolicy::kMaxIds, (0x0821), fsw::kTunable, \
    "telemetry message ids to record")                                                                \
  A(record_every, std::uint32_t, "packets", 1, 100000, 1, RecordPolicy::kMaxIds, (1), fsw::kTunable,  \
    "per id in record_mids: record every Nth packet")                                                 \
  I(pipe_depth, std::uint16_t, "packets", 4, 256, 64, fsw::kStartupOnly, "depth of the logger's input pipe") \
  I(max_packets_per_cycle, std::uint16_t, "packets", 1, 1024, 64, fsw::kTunable, "bound on packets written per cycle") \
  I(hk_period_us, std::uint32_t, "us", 100000, 60000000, 1000000, fsw::kTunable, "housekeeping period")

struct Params {
  FSW_PARAM_FIELDS(LOGGER_PARAMS)
};

extern const fsw::TableSchema kTableSchema;
bool read_params(const fsw::TableImage& t, Params& out);

}  // namespace logger

// logger table schema (tables/logger.toml) and its typed view.
#pragma once

#include <cstdint>

#include "fsw/table.hpp"
#include "record_policy.hpp"

namespace logger {

struct Params {
  bool enabled = true;
  char root_dir[fsw::kTableMaxString] = "build/logs";
  std::uint64_t max_total_bytes = 256ull << 20;
  std::uint32_t tlm_file_bytes = 4u << 20;
  std::uint32_t frames_per_segment = 100;
  bool record_frames = true;
  std::uint32_t frame_every = 3;
  std::uint16_t record_mids[RecordPolicy::kMaxIds] = {};
  std::uint32_t record_every[RecordPolicy::kMaxIds] = {};
  std::uint16_t record_count = 0;
  std::uint16_t pipe_depth = 64;
  std::uint16_t max_packets_per_cycle = 64;
  std::uint32_t hk_period_us = 1000000;
};

extern const fsw::TableSchema kTableSchema;

bool params_from_table(const fsw::TableImage& t, Params& out);

}  // namespace logger

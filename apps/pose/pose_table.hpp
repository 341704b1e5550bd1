// pose table schema (tables/pose.toml) and its typed view.
#pragma once

#include "fsw/table.hpp"
#include "pose_monitor.hpp"

namespace pose {

extern const fsw::TableSchema kPoseTableSchema;

struct PoseParams {
  PoseMonitorConfig monitor;
  std::uint64_t hk_period_us = 1000000;
};

PoseParams read_params(const fsw::TableImage& t);

}  // namespace pose

// touchdown table schema (tables/touchdown.toml) and its typed view.
#pragma once

#include "fsw/table.hpp"
#include "touchdown_detector.hpp"

namespace touchdown {

extern const fsw::TableSchema kTouchdownTableSchema;

struct TouchdownParams {
  DetectorConfig detector;
  std::uint32_t imu_silent_cycles = 4;  // armed and no sample for this many cycles: event
  std::uint64_t hk_period_us = 1000000;
};

TouchdownParams read_params(const fsw::TableImage& t);

}  // namespace touchdown

// autonomy table schema (tables/autonomy.toml) and its typed view.
#pragma once

#include "fsw/table.hpp"
#include "state_machine.hpp"

namespace autonomy {

extern const fsw::TableSchema kAutonomyTableSchema;

struct AutonomyParams {
  AutonomyConfig sm;
  std::uint64_t hk_period_us = 1000000;
};

// Reads a validated image; false (with why) if the state machine's own checks refuse it.
bool read_params(const fsw::TableImage& t, AutonomyParams& out, const char** why);

}  // namespace autonomy

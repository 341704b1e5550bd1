// autonomy table schema (tables/autonomy.toml) and its typed view.
#pragma once

#include "fsw/table.hpp"
#include "autonomy_params.hpp"
#include "mission_core.hpp"

namespace autonomy {

extern const fsw::TableSchema kAutonomyTableSchema;

struct AutonomyParams {
  AutonomyConfig sm;     // the mission core's and the missions' parts
  AutonomyAppConfig app;  // the shell's (housekeeping period)
};

// Reads a validated image; false (with why) if the mission core's checks (every part's) refuse it.
bool read_params(const fsw::TableImage& t, AutonomyParams& out, const char** why);

}  // namespace autonomy

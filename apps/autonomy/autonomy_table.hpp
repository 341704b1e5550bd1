// autonomy table schema (tables/autonomy.toml) and its typed view.
#pragma once

#include "autonomy_params.hpp"
#include "fsw/table.hpp"
#include "mission_core.hpp"

namespace autonomy {

extern const fsw::TableSchema kAutonomyTableSchema;

struct AutonomyParams {
  AutonomyConfig sm;      // the mission core's and the missions' parts
  AutonomyAppConfig app;  // the shell's (housekeeping period)
  MissionPlanKeys plan;   // mission and search pattern as the table writes them (typed in sm.common)
};

// The typed copy of a validated image (every part, the plan typed into sm.common); false only
// for an image of another schema. Whether the missions accept the values is
// MissionCore::config_valid(out.sm, ...).
bool read_params(const fsw::TableImage& t, AutonomyParams& out);

}  // namespace autonomy

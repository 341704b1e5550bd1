// control table schema (tables/control.toml), from the declarations in control_params.hpp.
#pragma once

#include "control_params.hpp"
#include "fsw/table.hpp"

namespace control {

extern const fsw::TableSchema kControlTableSchema;
bool read_params(const fsw::TableImage& t, ControlParams& out);

}  // namespace control

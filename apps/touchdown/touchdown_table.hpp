// touchdown table schema (tables/touchdown.toml), from the declarations in touchdown_params.hpp.
#pragma once

#include "fsw/table.hpp"
#include "touchdown_params.hpp"

namespace touchdown {

extern const fsw::TableSchema kTouchdownTableSchema;
bool read_params(const fsw::TableImage& t, TouchdownParams& out);

}  // namespace touchdown

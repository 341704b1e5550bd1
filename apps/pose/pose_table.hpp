// pose table schema (tables/pose.toml), from the declarations in pose_params.hpp.
#pragma once

#include "fsw/table.hpp"
#include "pose_params.hpp"

namespace pose {

extern const fsw::TableSchema kPoseTableSchema;
bool read_params(const fsw::TableImage& t, PoseParams& out);

}  // namespace pose

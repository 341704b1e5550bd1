// The vision pipeline parameters exactly as the flight app takes them, for the evaluation
// tools: tables/vision.toml read through the vision app's own schema (range and cross-field
// rules included) and vision::read_params. The camera model is not in that table; the
// tools take it from their scenario.
#pragma once

#include <string>

#include "vision_params.hpp"

namespace vision {

// false (err says file, key and rule) when the table does not load or validate.
bool load_flight_params(const std::string& vision_table_path, VisionParams& out, std::string& err);

}  // namespace vision

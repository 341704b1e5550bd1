#include "flight_params.hpp"

#include <memory>

#include "vision_table.hpp"

namespace vision {

bool load_flight_params(const std::string& vision_table_path, VisionParams& out, std::string& err) {
  // Two table images of the largest schema: too big for a tool's stack.
  auto table = std::make_unique<fsw::Table>(kTableSchema);
  if (table->load(vision_table_path.c_str()) != fsw::TableStatus::kOk || !table->activate()) {
    err = table->last_error();
    if (err.empty()) err = vision_table_path + ": not activated";
    return false;
  }
  AppParams app;
  if (!read_params(table->active(), app)) {
    err = vision_table_path + ": not a vision table (detector.kind or worker_latency_us missing)";
    return false;
  }
  const CameraModel camera = out.camera;
  out = app.pipeline;
  out.camera = camera;  // the caller's camera (from its scenario) stays
  return true;
}

}  // namespace vision

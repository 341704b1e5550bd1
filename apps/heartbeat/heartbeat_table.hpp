// Heartbeat table schema (tables/heartbeat.toml) and its typed view.
#pragma once

#include <cstdint>

#include "fsw/table.hpp"
#include "heartbeat_msgs.hpp"

namespace heartbeat {

struct Params {
  double nominal_rate_hz = 1.0;   // rate the schedule runs the app at
  double late_tolerance = 0.2;    // fraction of the period a cycle may be late
  std::int64_t beat_divisor = 1;  // a beat every N cycles
  std::int64_t hk_divisor = 1;    // housekeeping every N cycles
  char label[kLabelMax] = "heartbeat";
  bool beat_events = true;        // INFO event on every beat
};

extern const fsw::TableSchema kTableSchema;

// Copy the validated table into the typed view. Returns false if a key is missing from the
// schema (a programming error caught by the unit tests).
bool params_from_table(const fsw::TableImage& t, Params& out);

}  // namespace heartbeat

// Heartbeat parameters (tables/heartbeat.toml): declared once, here.
#pragma once

#include <cstdint>

#include "fsw/params.hpp"
#include "msg/heartbeat_msgs.hpp"

namespace heartbeat {

// name, [type,] unit, min, max, default, flags, description
#define HEARTBEAT_PARAMS(F, I, B, S, A)                                                              \
  F(nominal_rate_hz, "Hz", 0.1, 200.0, 1.0, fsw::kTunable,                                           \
    "rate at which the schedule runs the app; sets the expected cycle interval")                     \
  F(late_tolerance, "", 0.0, 1.0, 0.2, fsw::kTunable,                                                \
    "a cycle later than (1 + tolerance) / rate after the previous one counts as late")               \
  I(beat_divisor, std::int64_t, "cycles", 1, 1000, 1, fsw::kTunable, "publish a beat every N cycles") \
  I(hk_divisor, std::int64_t, "cycles", 1, 1000, 1, fsw::kTunable, "publish housekeeping every N cycles") \
  S(label, 1, kLabelMax - 1, "heartbeat", fsw::kTunable, "text carried in every beat")                          \
  B(beat_events, true, fsw::kTunable, "raise an INFO event on every beat")

struct Params {
  FSW_PARAM_FIELDS(HEARTBEAT_PARAMS)
};

extern const fsw::TableSchema kTableSchema;
bool read_params(const fsw::TableImage& t, Params& out);

}  // namespace heartbeat

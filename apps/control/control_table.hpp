// control table schema (tables/control.toml) and its typed view.
#pragma once

#include "fsw/table.hpp"
#include "position_controller.hpp"

namespace control {

extern const fsw::TableSchema kControlTableSchema;

struct ControlParams {
  ControlGains gains;
  double blind_hover_fraction = 0.92;    // thrust fraction of hover when flying blind
  std::uint64_t setpoint_timeout_us = 200000;  // autonomy status older than this: hold/blind
  std::uint64_t hk_period_us = 1000000;
};

ControlParams read_params(const fsw::TableImage& t);

}  // namespace control

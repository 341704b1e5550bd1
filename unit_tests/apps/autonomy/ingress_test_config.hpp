// Shared by the ingress autonomy tests: the wall along world x at y = 3, the camera facing +y
// (yaw 90 deg), the opening centre at (0.4, 3, 1.2), a 0.50 m vehicle with 2 cm a side, the
// refinement's convergence thresholds. Each test file adds its own search line and keys.
#pragma once

#include <cmath>

#include "state_machine.hpp"

namespace autonomy {

inline AutonomyConfig ingress_test_config() {
  AutonomyConfig c;
  c.mission = Mission::kIngress;
  c.ingress_yaw_rad = M_PI / 2;
  c.takeoff_alt_m = 1.2;
  c.refine.n_min = 12;
  c.refine.eps_horz_m = 0.01;
  c.refine.eps_vert_m = 0.02;
  c.refine_dwell_s = 0.0;
  c.max_per_vantage = 2;
  c.vehicle_width_m = 0.50;
  c.vehicle_height_m = 0.50;
  c.fit_margin_m = 0.02;
  c.wall_standoff_m = 1.5;
  return c;
}

}  // namespace autonomy

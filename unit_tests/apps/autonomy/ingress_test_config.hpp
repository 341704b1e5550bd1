// Shared by the ingress autonomy tests: the wall along world x at y = 3, the camera facing +y
// (yaw 90 deg), the opening centre at (0.4, 3, 1.2), a 0.50 m vehicle with 2 cm a side, the
// refinement's convergence thresholds. Each test file adds its own search line and keys.
#pragma once

#include <cmath>

#include "mission_core.hpp"

namespace autonomy {

inline AutonomyConfig ingress_test_config() {
  AutonomyConfig c;
  c.common.mission = MissionKind::kIngress;
  c.ingress.ingress_yaw_rad = M_PI / 2;
  c.common.takeoff_alt_m = 1.2;
  c.common.refine.n_min = 12;
  c.common.refine.eps_horz_m = 0.01;
  c.common.refine.eps_vert_m = 0.02;
  c.common.refine_dwell_s = 0.0;
  c.common.max_per_vantage = 2;
  c.ingress.vehicle_width_m = 0.50;
  c.ingress.vehicle_height_m = 0.50;
  c.ingress.fit_margin_m = 0.02;
  c.ingress.wall_standoff_m = 1.5;
  // The SIL forward camera's field of view (640 x 480, fx = fy = 667): the app takes it from
  // the camera table; the tests' geometry is written for it.
  c.ingress.view_tan_half_w = 0.48;
  c.ingress.view_tan_half_h = 0.36;
  return c;
}

}  // namespace autonomy

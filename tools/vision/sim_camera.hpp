// The vision camera model that matches a simulated scenario's camera (intrinsics, distortion,
// mount and lever arm), for the evaluation tools that render with platform/sim.
#pragma once

#include <cstddef>

#include "scenario.hpp"
#include "synth_scene.hpp"

namespace vision::synth {

inline void camera_from_scenario(const sim::CameraSpec& s, CameraModel& c) {
  c.width = s.width_px;
  c.height = s.height_px;
  c.fx = s.fx_px;
  c.fy = s.fy_px;
  c.cx = s.cx_px;
  c.cy = s.cy_px;
  c.k1 = s.k1;
  c.k2 = s.k2;
  if (s.mount == sim::MountKind::kDown) {
    set_down_mount(c, 0, 0, 0);
  } else if (s.mount == sim::MountKind::kForward) {
    set_forward_mount(c, 0, 0, 0);
  } else {
    for (std::size_t i = 0; i < 9; ++i) c.r_cb[i] = s.rotation_cb[i];
  }
  for (std::size_t i = 0; i < 3; ++i) c.t_cb_m[i] = s.lever_arm_m[i];
}

}  // namespace vision::synth

// When autonomy needs vision, and the VISION.SET_ACTIVE command that tells vision so. Kept
// apart from the state machine: which modes consume waypoints is read off on_waypoint()
// (detection and refinement only), and vision_input.cpp stays the waypoint decoder.
#include "autonomy_app.hpp"

#include <cstring>

#if __has_include("msg/vision_msgs.hpp")
#include "msg/vision_msgs.hpp"
#define AUTONOMY_HAVE_VISION_CMDS 1
#endif

namespace autonomy {

bool vision_needed(Mode m) {
  // MissionCore::on_waypoint() uses waypoints only in these two modes; the estimate is frozen
  // everywhere else, and the vision-loss check runs only in refinement, which is always
  // entered from detection with vision already processing.
  return m == Mode::kDetection || m == Mode::kRefinement;
}

#ifdef AUTONOMY_HAVE_VISION_CMDS
std::size_t build_vision_active_cmd(bool active, void* buf, std::size_t cap) {
  vision::SetActiveCmd c{};
  if (buf == nullptr || cap < sizeof c) return 0;
  fsw::init_packet(&c, vision::kCmdMid, sizeof c);
  fsw::set_function_code(&c, vision::kFcSetActive);
  c.active = active ? 1 : 0;
  fsw::set_checksum(&c, sizeof c);
  std::memcpy(buf, &c, sizeof c);
  return sizeof c;
}
#else
std::size_t build_vision_active_cmd(bool, void*, std::size_t) { return 0; }  // no vision app
#endif

}  // namespace autonomy

// The one place that knows the vision app's VISION.WAYPOINT layout (apps/vision/vision_msgs.hpp).
#include "autonomy_app.hpp"

#include <cmath>
#include <cstring>

#if __has_include("apps/vision/vision_msgs.hpp")
#include "apps/vision/vision_msgs.hpp"
#define AUTONOMY_HAVE_VISION_MSGS 1
#endif

namespace autonomy {

#ifdef AUTONOMY_HAVE_VISION_MSGS
#error "vision_msgs.hpp present: write the decoder"
#else
// Without the vision app there are no waypoints: detection ends in no_target at its timeout.
fsw::MsgId vision_waypoint_mid() { return fsw::make_tlm_mid(0x41); }
bool decode_vision_waypoint(const void*, std::size_t, VisionWaypoint&) { return false; }
#endif

}  // namespace autonomy

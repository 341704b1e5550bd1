#include "app_registry.hpp"

#include "heartbeat_app.hpp"
#include "autonomy_app.hpp"
#include "control_app.hpp"
#include "pose_app.hpp"
#include "touchdown_app.hpp"
#include "ci_app.hpp"
#include "to_app.hpp"
#include "logger_app.hpp"
#include "camera_app.hpp"
#include "vision_app.hpp"
#include "driver_health.hpp"

void register_all_apps(fsw::AppRegistry& registry) {
  // One line per app: the name is what tables/startup.toml and tables/schedule.toml use.
  (void)registry.add("heartbeat", &heartbeat::make_app);
  (void)registry.add("pose", &pose::make_pose_app);
  (void)registry.add("autonomy", &autonomy::make_autonomy_app);
  (void)registry.add("control", &control::make_control_app);
  (void)registry.add("touchdown", &touchdown::make_touchdown_app);
  (void)registry.add("ci", &ci::make_ci_app);
  (void)registry.add("to", &to::make_to_app);
  (void)registry.add("logger", &logger::make_app);
  (void)registry.add("camera", &camera::make_app);
  (void)registry.add("vision", &vision::make_app);
  (void)registry.add("drivers", &plat::make_drivers_app);  // real-driver health (platform/linux/exec)
}

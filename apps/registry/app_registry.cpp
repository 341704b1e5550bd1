#include "app_registry.hpp"

#include "heartbeat_app.hpp"

void register_all_apps(fsw::AppRegistry& registry) {
  // One line per app: the name is what tables/startup.toml and tables/schedule.toml use.
  (void)registry.add("heartbeat", &heartbeat::make_app);
}

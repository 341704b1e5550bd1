// The ground dictionary is the flight software's: every app of the configuration describes
// its own messages (fsw::describe_all over the app registry), exactly as the executive does.
#include <fsw/event.hpp>
#include <fsw/msg.hpp>

#include "gnd_tool.hpp"

#ifdef GND_HAVE_REGISTRY
#include <fsw/executive.hpp>
#include "app_registry.hpp"
#else
#include "ci_app.hpp"
#include "to_app.hpp"
#endif

namespace gnd {

void build_dictionary(fsw::MessageDictionary& dict) {
#ifdef GND_HAVE_REGISTRY
  fsw::AppRegistry registry;
  register_all_apps(registry);
  fsw::TableCatalog cat;
  fsw::describe_all(registry, dict, cat);
#else
  // Registry not built yet: the framework's own messages plus ground's apps.
  fsw::EventService::describe(dict);
  ci::CiApp().register_messages(dict);
  to::ToApp().register_messages(dict);
#endif
}

}  // namespace gnd

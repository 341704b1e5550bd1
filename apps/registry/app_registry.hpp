// Every app the flight executable can start. Add one line per app in app_registry.cpp and
// link its <name>_app target in CMakeLists.txt.
#pragma once

#include "fsw/executive.hpp"

void register_all_apps(fsw::AppRegistry& registry);

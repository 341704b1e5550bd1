// The shipped autonomy table as text, and a copy with one key changed: for tests that load a
// variant of the flight table.
#pragma once

#include <string>

#include "app_bus_rig.hpp"
#include "table_text.hpp"

namespace test_support {

inline std::string shipped_autonomy_table() { return read_text("tables/autonomy.toml"); }

// The shipped table with one key set (lib/table_text: "landing.refine_height_m" goes into
// [landing]; a key the table leaves at its default is added where it belongs).
inline std::string autonomy_table_with(const std::string& key, const std::string& value) {
  std::string t = shipped_autonomy_table();
  table_text::set_key(t, key, value);
  return t;
}

}  // namespace test_support

// The shipped autonomy table as text, and a copy with one key changed: for tests that load a
// variant of the flight table.
#pragma once

#include <string>

#include "app_bus_rig.hpp"

namespace test_support {

inline std::string shipped_autonomy_table() { return read_text("tables/autonomy.toml"); }

// The shipped table with one "key = value" line replaced (appended when the table leaves the
// key at its default).
inline std::string autonomy_table_with(const std::string& key, const std::string& value) {
  std::string t = shipped_autonomy_table();
  const std::size_t at = t.find("\n" + key + " ");
  if (at == std::string::npos) return t + key + " = " + value + "\n";
  const std::size_t eol = t.find('\n', at + 1);
  t.replace(at + 1, eol - at - 1, key + " = " + value);
  return t;
}

}  // namespace test_support

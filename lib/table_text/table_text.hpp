// One key of a table file set as text, the way a reader of the file would write it: a key
// "sec.name" goes into the file's [sec] section (as `name = value`), a key without a dot into
// the root, before the first section. Tooling only (start-up, tests): never on the scheduled
// path.
#pragma once

#include <string>

namespace table_text {

// Replaces the value of `key` in the TOML text, or adds the line where the key belongs:
// - "name": the root's `name = ...` line; added after the root's last line if absent.
// - "sec.name": `name = ...` inside [sec] (or a root line `sec.name = ...`); added at the end of
//   [sec], or, when the file has no [sec], as `sec.name = ...` in a file without sections and
//   as a new [sec] section at the end of a file with sections.
// Comments on replaced lines are dropped; every other line is kept as it was.
void set_key(std::string& toml, const std::string& key, const std::string& value);

}  // namespace table_text

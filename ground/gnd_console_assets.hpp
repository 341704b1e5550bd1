// The console page's files (ground/console/), embedded in gnd at build time so the
// binary serves exactly the page it was built with (ground/console/embed_assets.cmake).
#pragma once

#include <cstddef>
#include <vector>

namespace gnd {

struct ConsoleAsset {
  const char* name;  // "index.html", "console.js", ...
  const char* mime;
  const char* data;
  std::size_t size;
};

const std::vector<ConsoleAsset>& console_assets();

}  // namespace gnd

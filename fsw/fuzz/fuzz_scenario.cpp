// libFuzzer: scenario files (platform/sim/scenario): TOML text parsed, typed, ranged and
// validated into a sim::Scenario. Anything but a clean error or a valid scenario is a bug.
#include <string>

#include "scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sim::Scenario sc;
  (void)sim::load_scenario_string(text, sc);
  return 0;
}

// libFuzzer: arbitrary bytes as a table file and as a schedule table. Must never crash,
// hang or leak; every input is either accepted or rejected with a reason.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fsw/scheduler.hpp"
#include "fsw/table.hpp"

namespace {
const fsw::ParamDesc kParams[] = {
    {"rate_hz", fsw::ParamType::kFloat, "Hz", 1.0, 500.0, true, "rate"},
    {"count", fsw::ParamType::kInt, "", 0, 10, false, "count", 1},
    {"on", fsw::ParamType::kBool, "", 0, 0, false, "switch"},
    {"name", fsw::ParamType::kString, "", 1, 8, false, "name", 0, "x"},
    {"g.kp", fsw::ParamType::kFloat, "", 0, 5, false, "gain"},
    {"v", fsw::ParamType::kFloatArray, "m", -1, 1, false, "vector", 0, "", 1, 4},
};
const fsw::TableSchema kSchema = {"fuzz", "fuzz.toml", "fuzz", kParams, 6, nullptr, 0};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);  // NUL-terminated copy
  fsw::Table t(kSchema);
  if (t.load_string(text.c_str(), "fuzz.toml") == fsw::TableStatus::kOk) {
    t.activate();
    char buf[4096];
    (void)t.dump_to(buf, sizeof buf);
  } else if (t.last_error()[0] == '\0') {
    __builtin_trap();  // a rejection must say why
  }
  static fsw::ScheduleTable sched;
  char err[200];
  (void)fsw::parse_schedule(text.c_str(), "fuzz_schedule.toml", sched, nullptr, err, sizeof err);
  return 0;
}

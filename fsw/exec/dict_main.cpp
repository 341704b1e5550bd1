// build/bin/fsw_dict: writes the message dictionary and the generated docs.
//   fsw_dict --json build/dictionary.json   dictionary for the ground tool
//   fsw_dict --icd docs/icd.md              interface control document
//   fsw_dict --tables docs/tables.md        tables reference
// Every app in apps/registry is instantiated (constructor only, no init) to describe itself.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "app_registry.hpp"
#include "fsw/executive.hpp"

namespace {
// The executive's own tables are parsed by dedicated code (not a TableSchema): documented here.
bool append_exec_tables(const char* path) {
  std::FILE* f = std::fopen(path, "a");
  if (f == nullptr) return false;
  std::fputs(
      "\n## schedule (`tables/schedule.toml`)\n\n"
      "Static schedule read by the executive at start-up (fsw/src/scheduler.cpp). Unknown keys,\n"
      "wrong types and out-of-range values reject the table (event SCHED 23) and the executive\n"
      "does not start.\n\n"
      "| key | type | unit | range | required | description |\n| --- | --- | --- | --- | --- | --- |\n"
      "| `minor_frame_hz` | int | Hz | 1 .. 2000, divides 1e6 | yes | minor frame rate (200) |\n"
      "| `minor_frames` | int | frames | 1 .. 400 | yes | minor frames per major frame |\n"
      "| `entry` | array of tables | - | 1 .. 24 entries | yes | one per scheduled app, run in file order |\n"
      "| `entry.app` | string | - | length 1 .. 19, unique | yes | app name as in startup.toml / registry |\n"
      "| `entry.budget_us` | int | us | 1 .. minor period | yes | time budget per run; overrun = event SCHED 20 |\n"
      "| `entry.rate_hz` | float | Hz | rate x major period = whole number 1 .. minor_frames | one of rate_hz / frames | "
      "runs spread evenly: frame(i) = offset + floor(i * minor_frames / n) |\n"
      "| `entry.offset` | int | frames | 0 .. minor_frames-1 | no (0) | first frame of a rate entry |\n"
      "| `entry.frames` | int[] | frames | each 0 .. minor_frames-1 | one of rate_hz / frames | explicit minor frames |\n"
      "\nAt most 16 apps per minor frame and 8 distinct rates (rate groups).\n"
      "\n## startup (`tables/startup.toml`)\n\n"
      "Apps the executive creates, in order (fsw/src/executive.cpp). A syntax error or unknown\n"
      "top-level key stops start-up (event EXEC 43); an app that is unknown or fails init is\n"
      "reported (EXEC 42 / 41) and the others run.\n\n"
      "| key | type | unit | range | required | description |\n| --- | --- | --- | --- | --- | --- |\n"
      "| `app` | array of tables | - | up to 24 | yes | apps to start |\n"
      "| `app.name` | string | - | length 1 .. 19 | yes | registry name |\n"
      "| `app.enabled` | bool | - | - | no (true) | false keeps the entry without starting it |\n"
      "| `frame_pool.slots` | int | frames | 1 .. 64 | no (8) | camera frame slots |\n"
      "| `frame_pool.width` | int | px | 16 .. 4096 | no (640) | frame width |\n"
      "| `frame_pool.height` | int | px | 16 .. 4096 | no (480) | frame height |\n",
      f);
  return std::fclose(f) == 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"quadfsw message dictionary and docs generator"};
  std::string json, icd, tables;
  cli.add_option("--json", json, "write the dictionary as JSON");
  cli.add_option("--icd", icd, "write the ICD markdown");
  cli.add_option("--tables", tables, "write the tables reference markdown");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }
  fsw::AppRegistry registry;
  register_all_apps(registry);
  auto dict = std::make_unique<fsw::MessageDictionary>();
  fsw::TableCatalog cat;
  fsw::describe_all(registry, *dict, cat);
  int rc = 0;
  if (!json.empty() && !fsw::write_dictionary_json(*dict, json.c_str())) {
    std::fprintf(stderr, "fsw_dict: cannot write %s\n", json.c_str());
    rc = 1;
  }
  if (!icd.empty() && !fsw::write_dictionary_markdown(*dict, icd.c_str())) {
    std::fprintf(stderr, "fsw_dict: cannot write %s\n", icd.c_str());
    rc = 1;
  }
  if (!tables.empty() && (!fsw::write_tables_markdown(cat, tables.c_str()) || !append_exec_tables(tables.c_str()))) {
    std::fprintf(stderr, "fsw_dict: cannot write %s\n", tables.c_str());
    rc = 1;
  }
  if (json.empty() && icd.empty() && tables.empty()) {
    std::printf("%zu messages, %zu tables (use --json/--icd/--tables to write them)\n", dict->size(), cat.size());
  }
  return rc;
}

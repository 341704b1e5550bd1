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
  if (!tables.empty() && !fsw::write_tables_markdown(cat, tables.c_str())) {
    std::fprintf(stderr, "fsw_dict: cannot write %s\n", tables.c_str());
    rc = 1;
  }
  if (json.empty() && icd.empty() && tables.empty()) {
    std::printf("%zu messages, %zu tables (use --json/--icd/--tables to write them)\n", dict->size(), cat.size());
  }
  return rc;
}

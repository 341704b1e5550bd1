// build/bin/scenario_doc: the key tables of docs/scenarios.md, generated from the scenario
// schema (platform/sim/scenario_schema.cpp) as fsw_dict generates docs/tables.md.
//
//   scenario_doc --write docs/scenarios.md   rewrite every generated block in place
//   scenario_doc --check docs/scenarios.md   exit 1 if a block differs from the schema
//
// A block is the text between "<!-- scenario-keys: SECTION -->" and "<!-- end scenario-keys -->";
// the prose around the blocks is the doc's own. Every schema section must have its block.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_schema.hpp"

namespace {

using sim::schema::Field;
using sim::schema::Section;
using sim::schema::show_number;

const char* const kBegin = "<!-- scenario-keys: ";
const char* const kEnd = "<!-- end scenario-keys -->";

template <class S>
std::string type_of(const Field<S>& f) {
  const fsw::ParamDesc& d = f.desc;
  if (d.type == fsw::ParamType::kFloatArray) return "float[" + std::to_string(d.max_len) + "]";
  return fsw::to_string(d.type);
}

template <class S>
std::string range_of(const Field<S>& f) {
  const fsw::ParamDesc& d = f.desc;
  if (f.choices != nullptr) return f.choices;
  if (d.type == fsw::ParamType::kString || d.type == fsw::ParamType::kBool || !(d.max > d.min)) return "";
  if (d.max >= 1e15) return ">= " + show_number(d.min);
  const std::string r = show_number(d.min) + " .. " + show_number(d.max);
  return d.type == fsw::ParamType::kFloatArray ? r + " each" : r;
}

// The markdown table of one section, defaults read from a default-constructed struct.
template <class S>
std::string keys_table(const Section<S>& sec) {
  const S defaults{};
  std::string t = "| key | type | default | range | unit | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const Field<S>& f : sec.fields()) {
    t += std::string("| `") + f.desc.key + "` | " + type_of(f) + " | " + f.show(defaults) + " | " + range_of(f) +
         " | " + f.desc.unit + " | " + f.desc.description + " |\n";
  }
  return t;
}

struct Block {
  std::string name;
  std::string text;
};

std::vector<Block> all_blocks() {
  namespace s = sim::schema;
  return {
      {s::scenario_section().name(), keys_table(s::scenario_section())},
      {s::vehicle_section().name(), keys_table(s::vehicle_section())},
      {s::contact_section().name(), keys_table(s::contact_section())},
      {s::camera_section().name(), keys_table(s::camera_section())},
      {s::exposure_change_section().name(), keys_table(s::exposure_change_section())},
      {s::flight_camera_section().name(), keys_table(s::flight_camera_section())},
      {s::pose_section().name(), keys_table(s::pose_section())},
      {s::imu_section().name(), keys_table(s::imu_section())},
      {s::range_section().name(), keys_table(s::range_section())},
      {s::baro_section().name(), keys_table(s::baro_section())},
      {s::wind_section().name(), keys_table(s::wind_section())},
      {s::scene_section().name(), keys_table(s::scene_section())},
      {s::texture_section().name(), keys_table(s::texture_section())},
      {s::box_section().name(), keys_table(s::box_section())},
      {s::wall_section().name(), keys_table(s::wall_section())},
      {s::opening_section().name(), keys_table(s::opening_section())},
      {s::mission_section().name(), keys_table(s::mission_section())},
      {s::fault_section().name(), keys_table(s::fault_section())},
  };
}

// The doc with every block regenerated; false (with why) on a block the schema does not
// have, an unterminated block, or a schema section with no block.
bool regenerate(const std::string& in, std::string& out, std::string& why) {
  const std::vector<Block> blocks = all_blocks();
  std::vector<bool> used(blocks.size(), false);
  out.clear();
  std::size_t at = 0;
  for (;;) {
    const std::size_t b = in.find(kBegin, at);
    if (b == std::string::npos) break;
    const std::size_t name_end = in.find(" -->", b);
    const std::size_t e = in.find(kEnd, b);
    if (name_end == std::string::npos || e == std::string::npos || name_end > e) {
      why = "unterminated block at offset " + std::to_string(b);
      return false;
    }
    const std::string name = in.substr(b + std::string(kBegin).size(), name_end - b - std::string(kBegin).size());
    std::size_t k = 0;
    while (k < blocks.size() && blocks[k].name != name) ++k;
    if (k == blocks.size()) {
      why = "block for a section the schema does not have: " + name;
      return false;
    }
    used[k] = true;
    out += in.substr(at, name_end + 4 - at) + "\n" + blocks[k].text;
    at = e;
  }
  out += in.substr(at);
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    if (!used[k]) {
      why = "no block for schema section " + blocks[k].name;
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"scenario key tables of docs/scenarios.md, from the scenario schema"};
  std::string write_path, check_path;
  cli.add_option("--write", write_path, "regenerate the blocks of this file in place");
  cli.add_option("--check", check_path, "exit 1 if this file's blocks differ from the schema");
  CLI11_PARSE(cli, argc, argv);
  const std::string& path = write_path.empty() ? check_path : write_path;
  if (path.empty()) {
    std::fprintf(stderr, "scenario_doc: give --write FILE or --check FILE\n");
    return 2;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "scenario_doc: cannot read %s\n", path.c_str());
    return 2;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  std::string out, why;
  if (!regenerate(ss.str(), out, why)) {
    std::fprintf(stderr, "scenario_doc: %s: %s\n", path.c_str(), why.c_str());
    return 1;
  }
  if (!write_path.empty()) {
    std::ofstream o(path, std::ios::binary | std::ios::trunc);
    o << out;
    if (!o) {
      std::fprintf(stderr, "scenario_doc: cannot write %s\n", path.c_str());
      return 2;
    }
    return 0;
  }
  if (out != ss.str()) {
    std::printf("FAIL: %s: the scenario key tables differ from the schema (platform/sim/scenario_schema.cpp); "
                "regenerate them:\n  build/bin/scenario_doc --write %s\n", path.c_str(), path.c_str());
    return 1;
  }
  std::printf("%s: scenario key tables match the schema\n", path.c_str());
  return 0;
}

// Scenario files: the TOML document is split into its sections (and the elements of its
// arrays of tables), and each is validated and read through its schema
// (scenario_schema.hpp: an fsw::Table per section checks types, ranges and unknown keys).
// validate_scenario() then applies the cross-field rules.
#include <exception>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include <toml++/toml.h>

#include "scenario.hpp"
#include "scenario_schema.hpp"

namespace sim {
namespace {

using schema::fail;
using schema::key_path;

const toml::table* sub_table(const toml::table& t, const char* key, const std::string& path, ScenarioError& err) {
  const toml::node* n = t.get(key);
  if (n == nullptr || !err.ok) return nullptr;
  if (!n->is_table()) {
    fail(err, key_path(path, key), "must be a table");
    return nullptr;
  }
  return n->as_table();
}

const toml::array* table_array(const toml::table& t, const char* key, const std::string& path, ScenarioError& err) {
  const toml::node* n = t.get(key);
  if (n == nullptr || !err.ok) return nullptr;
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    fail(err, key_path(path, key), "must be an array of tables ([[" + key_path(path, key) + "]])");
    return nullptr;
  }
  return a;
}

std::string element_path(const std::string& path, const char* key, std::size_t i) {
  return key_path(path, key) + "[" + std::to_string(i) + "]";
}

// Reads table t (without the keys in children, which the caller reads itself) into out.
template <class S>
bool read_section(const toml::table& t, const std::string& path, const schema::Section<S>& sec, S& out,
                  ScenarioError& err, std::initializer_list<const char*> children = {},
                  std::vector<bool>* present = nullptr) {
  if (!err.ok) return false;
  toml::table own = t;
  own.is_inline(false);  // an inline table ({ ... }) prints as one value, not as a document
  for (const char* c : children) own.erase(c);
  if (own.empty()) {
    if (present != nullptr) present->assign(sec.fields().size(), false);
    return true;
  }
  std::ostringstream text;
  text << own;
  return schema::load_section(sec, text.str(), path, out, err, present);
}

std::size_t field_index(const schema::Section<TextureSpec>& sec, const char* key) {
  for (std::size_t i = 0; i < sec.fields().size(); ++i) {
    if (std::string(sec.fields()[i].desc.key) == key) return i;
  }
  return sec.fields().size();
}

void read_texture(const toml::table& parent, const char* key, const std::string& path, TextureSpec& tex,
                  ScenarioError& err) {
  const toml::table* t = sub_table(parent, key, path, err);
  if (t == nullptr) return;
  const schema::Section<TextureSpec>& sec = schema::texture_section();
  std::vector<bool> present;
  if (!read_section(*t, key_path(path, key), sec, tex, err, {}, &present)) return;
  const std::size_t kind = field_index(sec, "kind"), file = field_index(sec, "file");
  // A file given without a kind is a file texture.
  if (file < present.size() && present[file] && !(kind < present.size() && present[kind])) tex.kind = TextureKind::kFile;
}

void read_camera(const toml::table& root, CameraSpec& c, ScenarioError& err) {
  const toml::table* t = sub_table(root, "camera", "", err);
  if (t == nullptr || !read_section(*t, "camera", schema::camera_section(), c, err, {"exposure_change"})) return;
  const toml::array* ch = table_array(*t, "exposure_change", "camera", err);
  for (std::size_t i = 0; ch != nullptr && i < ch->size() && err.ok; ++i) {
    CameraSpec::ExposureChange x;
    if (read_section(*(*ch)[i].as_table(), element_path("camera", "exposure_change", i),
                     schema::exposure_change_section(), x, err)) {
      c.exposure_changes.push_back(x);
    }
  }
}

void read_box(const toml::table& t, const std::string& path, BoxSpec& b, ScenarioError& err) {
  if (!read_section(t, path, schema::box_section(), b, err, {"top", "side"})) return;
  read_texture(t, "top", path, b.top, err);
  read_texture(t, "side", path, b.side, err);
}

void read_wall(const toml::table& t, const std::string& path, WallSpec& w, ScenarioError& err) {
  if (!read_section(t, path, schema::wall_section(), w, err, {"texture", "openings"})) return;
  read_texture(t, "texture", path, w.texture, err);
  const toml::array* ops = table_array(t, "openings", path, err);
  for (std::size_t i = 0; ops != nullptr && i < ops->size() && err.ok; ++i) {
    OpeningSpec o;
    if (read_section(*(*ops)[i].as_table(), element_path(path, "openings", i), schema::opening_section(), o, err)) {
      w.openings.push_back(o);
    }
  }
}

void read_scene(const toml::table& root, SceneSpec& s, ScenarioError& err) {
  const toml::table* t = sub_table(root, "scene", "", err);
  if (t == nullptr || !read_section(*t, "scene", schema::scene_section(), s, err, {"floor", "boxes", "walls"})) return;
  read_texture(*t, "floor", "scene", s.floor, err);
  const toml::array* boxes = table_array(*t, "boxes", "scene", err);
  for (std::size_t i = 0; boxes != nullptr && i < boxes->size() && err.ok; ++i) {
    BoxSpec b;
    read_box(*(*boxes)[i].as_table(), element_path("scene", "boxes", i), b, err);
    s.boxes.push_back(b);
  }
  const toml::array* walls = table_array(*t, "walls", "scene", err);
  for (std::size_t i = 0; walls != nullptr && i < walls->size() && err.ok; ++i) {
    WallSpec w;
    read_wall(*(*walls)[i].as_table(), element_path("scene", "walls", i), w, err);
    s.walls.push_back(w);
  }
}

// A plain section at the top of the file ([vehicle], [pose], ...).
template <class S>
void read_top(const toml::table& root, const char* key, const schema::Section<S>& sec, S& out, ScenarioError& err) {
  const toml::table* t = sub_table(root, key, "", err);
  if (t != nullptr) (void)read_section(*t, key, sec, out, err);
}

ScenarioError read_root(const toml::table& root, Scenario& sc) {
  ScenarioError err;
  // Start from an empty scene so that a file describes everything it shows.
  sc = Scenario{};
  static const char* const kSections[] = {"scenario", "vehicle", "contact", "camera", "flight_camera",
                                          "pose",     "imu",     "range",   "baro",   "wind",
                                          "scene",    "mission", "faults"};
  for (const auto& kv : root) {
    bool known = false;
    for (const char* s : kSections) known = known || kv.first.str() == s;
    if (!known) {
      fail(err, std::string(kv.first.str()), "unknown key");
      return err;
    }
  }
  read_top(root, "scenario", schema::scenario_section(), sc, err);
  read_top(root, "vehicle", schema::vehicle_section(), sc.vehicle, err);
  read_top(root, "contact", schema::contact_section(), sc.contact, err);
  read_camera(root, sc.camera, err);
  read_top(root, "flight_camera", schema::flight_camera_section(), sc.flight_camera, err);
  read_top(root, "pose", schema::pose_section(), sc.pose, err);
  read_top(root, "imu", schema::imu_section(), sc.imu, err);
  read_top(root, "range", schema::range_section(), sc.range, err);
  read_top(root, "baro", schema::baro_section(), sc.baro, err);
  read_top(root, "wind", schema::wind_section(), sc.wind, err);
  read_scene(root, sc.scene, err);
  read_top(root, "mission", schema::mission_section(), sc.mission, err);
  const toml::array* faults = table_array(root, "faults", "", err);
  for (std::size_t i = 0; faults != nullptr && i < faults->size() && err.ok; ++i) {
    FaultSpec f;
    if (read_section(*(*faults)[i].as_table(), element_path("", "faults", i), schema::fault_section(), f, err)) {
      sc.faults.push_back(f);
    }
  }
  return err;
}

}  // namespace

ScenarioError load_scenario_string(const std::string& text, Scenario& out) {
  ScenarioError err;
  try {
    toml::table root = toml::parse(text);
    err = read_root(root, out);
  } catch (const toml::parse_error& e) {
    err.ok = false;
    std::ostringstream m;
    m << "TOML syntax error at line " << e.source().begin.line << ": " << e.description();
    err.key = "(file)";
    err.message = m.str();
  } catch (const std::exception& e) {
    err.ok = false;
    err.key = "(file)";
    err.message = e.what();
  }
  if (!err.ok) return err;
  return validate_scenario(out);
}

ScenarioError load_scenario_file(const std::string& path, Scenario& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f.good()) {
    ScenarioError err;
    err.ok = false;
    err.key = "(file)";
    err.message = "cannot open scenario file '" + path + "'";
    return err;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  return load_scenario_string(ss.str(), out);
}

}  // namespace sim

// The scenario file's schema: every key of every section, declared once as an fsw::ParamDesc
// (name, type, unit, range, description -- the flight tables' schema machinery,
// fsw/include/fsw/table.hpp) together with the struct member it fills.
//
// From these declarations come: the type, range and unknown-key checks of a scenario file
// (each section is validated by an fsw::Table), the range checks of a scenario built or
// perturbed in code (validate_scenario), and the key tables of docs/scenarios.md
// (build/bin/scenario_doc). Defaults are the struct initialisers in scenario.hpp; the docs
// read them from a default-constructed struct. Cross-field rules (geometry, a rotation that
// must be proper, ...) are validate_scenario() in scenario.cpp.
#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "fsw/table.hpp"
#include "scenario.hpp"

namespace sim {
namespace schema {

// One key of a section whose values live in struct S.
template <class S>
struct Field {
  fsw::ParamDesc desc;
  const char* choices;  // string keys with a fixed set of values: "a, b, c"; else nullptr
  // Copies a validated value into s; false (why: the value given) when a choice is not in the list.
  bool (*set)(S& s, const fsw::ParamValue& v, std::string& why);
  // The field's numbers in s (range checks of scenarios built in code); returns the count.
  std::size_t (*numbers)(const S& s, double* out, std::size_t cap);
  // The value in s as the docs show it.
  std::string (*show)(const S& s);
};

// A section: a TOML table of scenario keys (e.g. [vehicle], one [[scene.boxes]] element, a
// texture inline table), with the fsw::TableSchema that validates it.
template <class S>
class Section {
 public:
  Section(const char* name, const char* description, std::vector<Field<S>> fields)
      : fields_(std::move(fields)) {
    for (const Field<S>& f : fields_) descs_.push_back(f.desc);
    schema_.name = name;
    schema_.description = description;
    schema_.params = descs_.data();
    schema_.param_count = descs_.size();
  }
  Section(const Section&) = delete;
  Section& operator=(const Section&) = delete;
  const char* name() const { return schema_.name; }
  const fsw::TableSchema& table_schema() const { return schema_; }
  const std::vector<Field<S>>& fields() const { return fields_; }

 private:
  std::vector<Field<S>> fields_;
  std::vector<fsw::ParamDesc> descs_;
  fsw::TableSchema schema_{};
};

// ---- making fields from member pointers ----

template <class T>
struct MemberOf;
template <class C, class V>
struct MemberOf<V C::*> {
  using Class = C;
  using Value = V;
};
template <auto M>
using ClassOf = typename MemberOf<decltype(M)>::Class;
template <auto M>
using ValueOf = typename MemberOf<decltype(M)>::Value;

template <class V>
struct IsDoubleArray : std::false_type {};
template <std::size_t N>
struct IsDoubleArray<std::array<double, N>> : std::true_type {};

template <class V>
constexpr fsw::ParamType param_type() {
  if constexpr (std::is_same_v<V, double>) return fsw::ParamType::kFloat;
  else if constexpr (std::is_same_v<V, bool>) return fsw::ParamType::kBool;
  else if constexpr (std::is_integral_v<V>) return fsw::ParamType::kInt;
  else if constexpr (std::is_same_v<V, std::string>) return fsw::ParamType::kString;
  else {
    static_assert(IsDoubleArray<V>::value, "scenario fields are numbers, flags, strings or double arrays");
    return fsw::ParamType::kFloatArray;
  }
}

std::string show_number(double v);

template <auto M>
bool set_member(ClassOf<M>& s, const fsw::ParamValue& v, std::string&) {
  using V = ValueOf<M>;
  if constexpr (std::is_same_v<V, double>) s.*M = v.f;
  else if constexpr (std::is_same_v<V, bool>) s.*M = v.b;
  else if constexpr (std::is_integral_v<V>) s.*M = static_cast<V>(v.i);
  else if constexpr (std::is_same_v<V, std::string>) s.*M = v.s;
  else
    for (std::size_t i = 0; i < std::tuple_size<V>::value; ++i) (s.*M)[i] = v.arr[i];
  return true;
}

template <auto M>
std::size_t member_numbers(const ClassOf<M>& s, double* out, std::size_t cap) {
  using V = ValueOf<M>;
  if constexpr (std::is_same_v<V, bool> || std::is_same_v<V, std::string>) {
    return 0;
  } else if constexpr (std::is_arithmetic_v<V>) {
    if (cap < 1) return 0;
    out[0] = static_cast<double>(s.*M);
    return 1;
  } else {
    std::size_t n = 0;
    for (; n < std::tuple_size<V>::value && n < cap; ++n) out[n] = (s.*M)[n];
    return n;
  }
}

template <auto M>
std::string show_member(const ClassOf<M>& s) {
  using V = ValueOf<M>;
  if constexpr (std::is_same_v<V, bool>) return s.*M ? "true" : "false";
  else if constexpr (std::is_same_v<V, std::string>) return (s.*M).empty() ? "" : "\"" + s.*M + "\"";
  else if constexpr (std::is_arithmetic_v<V>) return show_number(static_cast<double>(s.*M));
  else {
    std::string t = "[";
    for (std::size_t i = 0; i < std::tuple_size<V>::value; ++i) t += (i ? ", " : "") + show_number((s.*M)[i]);
    return t + "]";
  }
}

// A number, flag, string or fixed-size array key. lo == hi: no range (strings: lengths).
template <auto M>
Field<ClassOf<M>> field(const char* key, const char* unit, double lo, double hi, const char* description) {
  using V = ValueOf<M>;
  fsw::ParamDesc d;
  d.key = key;
  d.type = param_type<V>();
  d.unit = unit;
  d.min = lo;
  d.max = hi;
  d.required = false;
  d.description = description;
  if constexpr (IsDoubleArray<V>::value) {
    d.min_len = static_cast<std::uint16_t>(std::tuple_size<V>::value);
    d.max_len = d.min_len;
  }
  return {d, nullptr, &set_member<M>, &member_numbers<M>, &show_member<M>};
}

// A string key naming one of a fixed set of values: Parse(text, value) -> bool, Name(value).
template <auto M, auto Parse, auto Name>
bool set_choice(ClassOf<M>& s, const fsw::ParamValue& v, std::string& why) {
  if (Parse(std::string(v.s), s.*M)) return true;
  why = std::string("got '") + v.s + "'";
  return false;
}
template <auto M, auto Name>
std::string show_choice(const ClassOf<M>& s) {
  return std::string("\"") + Name(s.*M) + "\"";
}
template <auto M>
std::size_t no_numbers(const ClassOf<M>&, double*, std::size_t) {
  return 0;
}
template <auto M, auto Parse, auto Name>
Field<ClassOf<M>> choice(const char* key, const char* choices, const char* description) {
  fsw::ParamDesc d;
  d.key = key;
  d.type = fsw::ParamType::kString;
  d.required = false;
  d.description = description;
  return {d, choices, &set_choice<M, Parse, Name>, &no_numbers<M>, &show_choice<M, Name>};
}

// ---- the sections ----

const Section<Scenario>& scenario_section();  // [scenario]: name, seed, duration
const Section<VehicleSpec>& vehicle_section();
const Section<ContactSpec>& contact_section();
const Section<CameraSpec>& camera_section();
const Section<CameraSpec::ExposureChange>& exposure_change_section();
const Section<FlightCameraSpec>& flight_camera_section();
const Section<PoseSpec>& pose_section();
const Section<ImuSpec>& imu_section();
const Section<RangeSpec>& range_section();
const Section<BaroSpec>& baro_section();
const Section<WindSpec>& wind_section();
const Section<SceneSpec>& scene_section();
const Section<TextureSpec>& texture_section();
const Section<BoxSpec>& box_section();
const Section<WallSpec>& wall_section();
const Section<OpeningSpec>& opening_section();
const Section<MissionSpec>& mission_section();
const Section<FaultSpec>& fault_section();

bool parse_texture_kind(const std::string& s, TextureKind& k);
bool parse_mount(const std::string& s, MountKind& k);
bool parse_mission_kind(const std::string& s, MissionKind& k);
// parse_fault_kind: faults.hpp

// ---- using a section ----

// Validates TOML text of one section with an fsw::Table (types, ranges, unknown keys). On
// failure fills err (key prefixed with path) and returns nullptr; the Table stays in keep.
const fsw::TableImage* check_section_text(const fsw::TableSchema& schema, const std::string& text,
                                          const std::string& path, std::unique_ptr<fsw::Table>& keep,
                                          ScenarioError& err);
void fail(ScenarioError& err, const std::string& key, const std::string& message);
std::string key_path(const std::string& path, const char* key);

// Loads a section's TOML text into s: only the keys present change s (the rest keep the
// struct's defaults). present (optional) gets, per field, whether the file gave it.
template <class S>
bool load_section(const Section<S>& sec, const std::string& text, const std::string& path, S& s, ScenarioError& err,
                  std::vector<bool>* present = nullptr) {
  std::unique_ptr<fsw::Table> keep;
  const fsw::TableImage* img = check_section_text(sec.table_schema(), text, path, keep, err);
  if (img == nullptr) return false;
  if (present != nullptr) present->assign(sec.fields().size(), false);
  for (std::size_t i = 0; i < sec.fields().size(); ++i) {
    const fsw::ParamValue& v = img->value(i);
    if (!v.present) continue;
    if (present != nullptr) (*present)[i] = true;
    const Field<S>& f = sec.fields()[i];
    std::string why;
    if (!f.set(s, v, why)) {
      fail(err, key_path(path, f.desc.key), std::string("must be one of: ") + (f.choices ? f.choices : "") + " (" + why + ")");
      return false;
    }
  }
  return true;
}

// The ranges of a section checked on a struct (a scenario built or perturbed in code).
template <class S>
void check_ranges(const Section<S>& sec, const S& s, const std::string& path, ScenarioError& err) {
  for (const Field<S>& f : sec.fields()) {
    if (!err.ok) return;
    if (!(f.desc.max > f.desc.min) || f.desc.type == fsw::ParamType::kString) continue;
    double v[fsw::kTableMaxArray];
    const std::size_t n = f.numbers(s, v, fsw::kTableMaxArray);
    for (std::size_t i = 0; i < n; ++i) {
      if (v[i] >= f.desc.min && v[i] <= f.desc.max) continue;
      fail(err, key_path(path, f.desc.key),
           "out of range: " + show_number(v[i]) + " not in [" + show_number(f.desc.min) + ", " +
               show_number(f.desc.max) + "]");
      return;
    }
  }
}

}  // namespace schema
}  // namespace sim

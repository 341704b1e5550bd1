// One declaration per parameter.
//
// An app lists its parameters once, as an X-macro in <name>_params.hpp. Every row names the
// key (also the struct member), its type, unit, range, default, flags and description:
//
//   #define HEARTBEAT_PARAMS(F, I, B, S, A)
//     F(nominal_rate_hz, "Hz", 0.1, 200.0, 1.0, fsw::kTunable, "rate the schedule runs at")
//     I(beat_divisor, std::int64_t, "cycles", 1, 1000, 1, fsw::kTunable, "a beat every N")
//     S(label, 1, 31, "heartbeat", fsw::kTunable, "text carried in every beat")
//   (each row but the last ends in a backslash: the list is one macro)
//
//   F(name, unit, min, max, default, flags, description)                    double
//   I(name, type, unit, min, max, default, flags, description)              integer of `type`
//   B(name, default, flags, description)                                    bool
//   S(name, min_len, max_len, "default", flags, description)                char[max_len + 1]
//   A(name, type, unit, min, max, min_len, max_len, (d0, d1, ...), flags, description)
//                                           type[max_len] and std::uint16_t name_count
//   flags: fsw::kTunable, fsw::kStartupOnly (a ground table may not change it),
//          fsw::kRequired (the file must give it; the default then only serves tests)
//
// From the list come, with no second copy anywhere:
//   struct Params { FSW_PARAM_FIELDS(HEARTBEAT_PARAMS) };   the typed struct, members set to
//       the defaults; the compiler checks every default against its range and its type
//   const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(HEARTBEAT_PARAMS)};   the schema rows
//       (fsw::Table validates against them; fsw_dict writes docs/tables.md from them)
//   FSW_PARAM_READER(Params, HEARTBEAT_PARAMS)   defines
//       bool read_params(const fsw::TableImage&, Params&), the copy of a validated table into
//       the struct (FSW_PARAM_READER2 for a struct that extends another list's struct).
// Lists compose: a schema may concatenate FSW_PARAM_DESCS of several lists, and a struct may
// derive from another list's struct (the logic's config plus the shell's own keys).
//
// A table in sections: when a table's keys fall into TOML sections ([landing], [detector], ...;
// the key of `name` in section `sec` is "sec.name"), each section is its own list and every row
// names its section first. The rows are those above with the section in front, plus E:
//   #define PAD_FRAME_PARAMS(F, I, B, S, A, E)
//     F(frame, arm_m, "m", 0.05, 1, 0.2, fsw::kTunable, "arm length")        key frame.arm_m
//     E(frame, kind, FrameKind, kQuad, "quad", fsw::kTunable, "quad or hex")
//   E(sec, name, EnumType, kDefault, "default", flags, description): a name in the table (a
//       string of 1..15 characters), an EnumType member in the struct; the list's owner
//       declares bool read_name(const fsw::TableImage&, const char* key, EnumType&), found by
//       argument-dependent lookup, and a rule that refuses unknown names.
// Section `top` is the file's root (no prefix). Every other section is declared once, next to
// the lists that use it, by the line that gives its prefix:
//   #define FSW_PARAM_KEY_frame(name) frame.name
// (two apps may both declare a section of the same name: the lines are then identical.)
// From each list, with no second copy:
//   struct Frame { FSW_SECTION_FIELDS(PAD_FRAME_PARAMS) };        the typed struct
//   FSW_SECTION_DESCS(PAD_FRAME_PARAMS)                           schema rows (concatenate the
//       sections' rows in one ParamDesc array: that order is the table's dump and CRC order)
//   FSW_SECTION_READ(PAD_FRAME_PARAMS, out.frame)                 the copy into the struct, a
//       statement for a function with `const fsw::TableImage& t` and `bool ok` in scope
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <type_traits>

#include "fsw/table.hpp"

namespace fsw {

constexpr unsigned kTunable = 0;      // may change in any ground table
constexpr unsigned kStartupOnly = 1;  // sizes memory/pipes/devices at init: restart to change
constexpr unsigned kRequired = 2;     // must be given by the file

template <class... T>
constexpr std::uint16_t param_count(T...) {
  return static_cast<std::uint16_t>(sizeof...(T));
}
constexpr bool param_in_range(double, double) { return true; }
template <class... T>
constexpr bool param_in_range(double lo, double hi, double x, T... rest) {
  return (!(hi > lo) || (x >= lo && x <= hi)) && param_in_range(lo, hi, rest...);
}
// ParamRange{lo, hi}(a, b, c): every element in [lo, hi] (any count, also none).
struct ParamRange {
  double lo, hi;
  template <class... T>
  constexpr bool operator()(T... xs) const {
    return param_in_range(lo, hi, static_cast<double>(xs)...);
  }
};
template <class T>
constexpr bool param_range_fits(double lo, double hi) {
  return lo >= static_cast<double>(std::numeric_limits<T>::lowest()) &&
         hi <= static_cast<double>(std::numeric_limits<T>::max());
}
template <std::size_t N>
constexpr bool param_string_fits(const char (&)[N], std::size_t lo, std::size_t hi) {
  return N - 1 >= lo && N - 1 <= hi;
}
template <class T>
constexpr ParamType param_array_type() {
  return std::is_integral<T>::value ? ParamType::kIntArray : ParamType::kFloatArray;
}

// Typed copies out of a validated image; false if the key is not in the image's schema or has
// another type (impossible for a reader generated from the same list as the schema).
bool param_read(const TableImage& t, const char* key, double& out);
bool param_read(const TableImage& t, const char* key, bool& out);
bool param_read_int(const TableImage& t, const char* key, std::int64_t& out);
bool param_read_string(const TableImage& t, const char* key, char* out, std::size_t cap);
std::size_t param_read_array(const TableImage& t, const char* key, double* out, std::size_t cap, bool& ok);

template <class T, class = std::enable_if_t<std::is_integral<T>::value && !std::is_same<T, bool>::value>>
bool param_read(const TableImage& t, const char* key, T& out) {
  std::int64_t v = 0;
  if (!param_read_int(t, key, v)) return false;
  out = static_cast<T>(v);  // the schema's range fits T (checked where the struct is declared)
  return true;
}
template <std::size_t N>
bool param_read(const TableImage& t, const char* key, char (&out)[N]) {
  return param_read_string(t, key, out, N);
}
template <class T, std::size_t N>
bool param_read_array(const TableImage& t, const char* key, T (&out)[N], std::uint16_t& count) {
  static_assert(N <= kTableMaxArray, "array parameter longer than a table holds");
  double tmp[N];
  bool ok = false;
  const std::size_t n = param_read_array(t, key, tmp, N, ok);
  for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<T>(tmp[k]);
  count = static_cast<std::uint16_t>(n);
  return ok;
}

// A cross-field rule written on the typed struct, so it names members the compiler checks
// rather than key strings:  {"name", "what it requires", fsw::typed_rule<Params, &check>}
// with bool check(const Params&, char* msg, std::size_t cap). P is read from the validated
// image with read_params (found next to P); rules run at load, never on the scheduled path.
template <class P, bool (*Check)(const P&, char*, std::size_t)>
bool typed_rule(const TableImage& t, char* msg, std::size_t cap) {
  P p{};
  if (!read_params(t, p)) {
    std::snprintf(msg, cap, "table does not match the parameter declaration");
    return false;
  }
  return Check(p, msg, cap);
}

// The name of the first start-up-only parameter whose value differs between two images of the
// same schema, or nullptr if none does.
const char* startup_only_change(const TableImage& active, const TableImage& next);

}  // namespace fsw

#define FSW_PARAM_UNPAREN(...) __VA_ARGS__

// ---- struct members (with compile-time checks of each default) ----
#define FSW_PF_F(name, unit, lo, hi, def, flags, desc) \
  static_assert(::fsw::param_in_range(lo, hi, def), #name ": default outside its range"); \
  double name = def;
#define FSW_PF_I(name, type, unit, lo, hi, def, flags, desc)                                   \
  static_assert(::fsw::param_range_fits<type>(lo, hi), #name ": range does not fit its type"); \
  static_assert(::fsw::param_in_range(lo, hi, def), #name ": default outside its range");     \
  type name = def;
#define FSW_PF_B(name, def, flags, desc) bool name = def;
#define FSW_PF_S(name, lo, hi, def, flags, desc)                                            \
  static_assert((hi) < ::fsw::kTableMaxString, #name ": longer than a table string holds"); \
  static_assert(::fsw::param_string_fits(def, lo, hi), #name ": default length outside its range"); \
  char name[(hi) + 1] = def;
#define FSW_PF_A(name, type, unit, lo, hi, nmin, nmax, defs, flags, desc)                            \
  static_assert((nmax) <= ::fsw::kTableMaxArray, #name ": longer than a table array holds");       \
  static_assert(::fsw::param_range_fits<type>(lo, hi), #name ": range does not fit its type");     \
  static_assert(::fsw::ParamRange{lo, hi} defs, #name ": default outside its range"); \
  static_assert((((flags) & ::fsw::kRequired) != 0) ||                                             \
                    (::fsw::param_count defs >= (nmin) && ::fsw::param_count defs <= (nmax)),        \
                #name ": default element count outside its range");                               \
  type name[nmax] = {FSW_PARAM_UNPAREN defs};                                                      \
  std::uint16_t name##_count = ::fsw::param_count defs;
#define FSW_PARAM_FIELDS(LIST) LIST(FSW_PF_F, FSW_PF_I, FSW_PF_B, FSW_PF_S, FSW_PF_A)

// ---- schema rows ----
#define FSW_PD_REQUIRED(flags) (((flags) & ::fsw::kRequired) != 0)
#define FSW_PD_STARTUP(flags) (((flags) & ::fsw::kStartupOnly) != 0)
#define FSW_PD_F(name, unit, lo, hi, def, flags, desc)                                                      \
  ::fsw::ParamDesc{#name, ::fsw::ParamType::kFloat, unit, lo, hi, FSW_PD_REQUIRED(flags), desc, def, "", 1, 1, \
                   FSW_PD_STARTUP(flags)},
#define FSW_PD_I(name, type, unit, lo, hi, def, flags, desc)                                      \
  ::fsw::ParamDesc{#name, ::fsw::ParamType::kInt, unit, lo, hi, FSW_PD_REQUIRED(flags), desc,       \
                   static_cast<double>(def), "", 1, 1, FSW_PD_STARTUP(flags)},
#define FSW_PD_B(name, def, flags, desc)                                                                      \
  ::fsw::ParamDesc{#name, ::fsw::ParamType::kBool, "", 0, 0, FSW_PD_REQUIRED(flags), desc, (def) ? 1.0 : 0.0, "", \
                   1, 1, FSW_PD_STARTUP(flags)},
#define FSW_PD_S(name, lo, hi, def, flags, desc) \
  ::fsw::ParamDesc{#name, ::fsw::ParamType::kString, "", lo, hi, FSW_PD_REQUIRED(flags), desc, 0, def, 1, 1, \
                   FSW_PD_STARTUP(flags)},
#define FSW_PD_A(name, type, unit, lo, hi, nmin, nmax, defs, flags, desc)                             \
  ::fsw::ParamDesc{#name, ::fsw::param_array_type<type>(), unit, lo, hi, FSW_PD_REQUIRED(flags), desc, 0, \
                   "", nmin, nmax, FSW_PD_STARTUP(flags),                                            \
                   []() -> const double* {                                                            \
                     static const double d[(nmax) > 0 ? (nmax) : 1] = {FSW_PARAM_UNPAREN defs};       \
                     return d;                                                                        \
                   }(),                                                                               \
                   ::fsw::param_count defs},
#define FSW_PARAM_DESCS(LIST) LIST(FSW_PD_F, FSW_PD_I, FSW_PD_B, FSW_PD_S, FSW_PD_A)

// ---- reader ----
#define FSW_PR_ONE(name, ...) ok = ::fsw::param_read(t, #name, out.name) && ok;
#define FSW_PR_A(name, ...) ok = ::fsw::param_read_array(t, #name, out.name, out.name##_count) && ok;
#define FSW_PARAM_READ_LIST(LIST) LIST(FSW_PR_ONE, FSW_PR_ONE, FSW_PR_ONE, FSW_PR_ONE, FSW_PR_A)
#define FSW_PARAM_READER(Type, LIST)                                 \
  bool read_params(const ::fsw::TableImage& t, Type& out) {          \
    bool ok = true;                                                  \
    FSW_PARAM_READ_LIST(LIST)                                        \
    return ok;                                                       \
  }
#define FSW_PARAM_READER2(Type, BASE_LIST, LIST)                     \
  bool read_params(const ::fsw::TableImage& t, Type& out) {          \
    bool ok = true;                                                  \
    FSW_PARAM_READ_LIST(BASE_LIST)                                   \
    FSW_PARAM_READ_LIST(LIST)                                        \
    return ok;                                                       \
  }

// ---- tables in sections (see the header comment) ----
#define FSW_PARAM_CALL(macro, args) macro args
#define FSW_PARAM_STR2(...) #__VA_ARGS__
#define FSW_PARAM_STR(...) FSW_PARAM_STR2(__VA_ARGS__)
#define FSW_PARAM_KEY_top(name) name
#define FSW_PARAM_KEY(sec, name) FSW_PARAM_KEY_##sec(name)

#define FSW_PSF_F(sec, name, ...) FSW_PF_F(name, __VA_ARGS__)
#define FSW_PSF_I(sec, name, ...) FSW_PF_I(name, __VA_ARGS__)
#define FSW_PSF_B(sec, name, ...) FSW_PF_B(name, __VA_ARGS__)
#define FSW_PSF_S(sec, name, ...) FSW_PF_S(name, __VA_ARGS__)
#define FSW_PSF_A(sec, name, ...) FSW_PF_A(name, __VA_ARGS__)
#define FSW_PSF_E(sec, name, type, def, def_name, flags, desc)                                           \
  static_assert(::fsw::param_string_fits(def_name, 1, 15), #name ": default name outside 1..15 characters"); \
  type name = type::def;
#define FSW_SECTION_FIELDS(LIST) LIST(FSW_PSF_F, FSW_PSF_I, FSW_PSF_B, FSW_PSF_S, FSW_PSF_A, FSW_PSF_E)

#define FSW_PSD_F(sec, name, ...) FSW_PARAM_CALL(FSW_PD_F, (FSW_PARAM_KEY(sec, name), __VA_ARGS__))
#define FSW_PSD_I(sec, name, ...) FSW_PARAM_CALL(FSW_PD_I, (FSW_PARAM_KEY(sec, name), __VA_ARGS__))
#define FSW_PSD_B(sec, name, ...) FSW_PARAM_CALL(FSW_PD_B, (FSW_PARAM_KEY(sec, name), __VA_ARGS__))
#define FSW_PSD_S(sec, name, ...) FSW_PARAM_CALL(FSW_PD_S, (FSW_PARAM_KEY(sec, name), __VA_ARGS__))
#define FSW_PSD_A(sec, name, ...) FSW_PARAM_CALL(FSW_PD_A, (FSW_PARAM_KEY(sec, name), __VA_ARGS__))
#define FSW_PSD_E(sec, name, type, def, def_name, flags, desc) \
  FSW_PARAM_CALL(FSW_PD_S, (FSW_PARAM_KEY(sec, name), 1, 15, def_name, flags, desc))
#define FSW_SECTION_DESCS(LIST) LIST(FSW_PSD_F, FSW_PSD_I, FSW_PSD_B, FSW_PSD_S, FSW_PSD_A, FSW_PSD_E)

#define FSW_PSR_ONE(sec, name, ...) \
  ok = ::fsw::param_read(t, FSW_PARAM_STR(FSW_PARAM_KEY(sec, name)), fsw_section_out.name) && ok;
#define FSW_PSR_A(sec, name, ...)                                                                      \
  ok = ::fsw::param_read_array(t, FSW_PARAM_STR(FSW_PARAM_KEY(sec, name)), fsw_section_out.name,        \
                               fsw_section_out.name##_count) &&                                        \
       ok;
#define FSW_PSR_E(sec, name, ...) \
  ok = read_name(t, FSW_PARAM_STR(FSW_PARAM_KEY(sec, name)), fsw_section_out.name) && ok;
#define FSW_SECTION_READ(LIST, obj)                                                        \
  {                                                                                        \
    auto& fsw_section_out = (obj);                                                         \
    LIST(FSW_PSR_ONE, FSW_PSR_ONE, FSW_PSR_ONE, FSW_PSR_ONE, FSW_PSR_A, FSW_PSR_E)         \
  }

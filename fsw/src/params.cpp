#include "fsw/params.hpp"

#include <cstring>

namespace fsw {

namespace {
// Index of key if it is in the image's schema with type t, else -1.
int typed_index(const TableImage& img, const char* key, ParamType t) {
  const int i = img.index_of(key);
  if (i < 0 || img.schema()->params[i].type != t) return -1;
  return i;
}

bool same_value(const ParamDesc& p, const ParamValue& a, const ParamValue& b) {
  switch (p.type) {
    case ParamType::kBool: return a.b == b.b;
    case ParamType::kInt: return a.i == b.i;
    case ParamType::kFloat: return a.f == b.f;
    case ParamType::kString: return std::strcmp(a.s, b.s) == 0;
    case ParamType::kFloatArray:
    case ParamType::kIntArray:
      if (a.len != b.len) return false;
      for (std::size_t k = 0; k < a.len && k < kTableMaxArray; ++k) {
        if (a.arr[k] != b.arr[k]) return false;
      }
      return true;
  }
  return false;
}
}  // namespace

bool param_read(const TableImage& t, const char* key, double& out) {
  const int i = typed_index(t, key, ParamType::kFloat);
  if (i < 0) return false;
  out = t.value(static_cast<std::size_t>(i)).f;
  return true;
}

bool param_read(const TableImage& t, const char* key, bool& out) {
  const int i = typed_index(t, key, ParamType::kBool);
  if (i < 0) return false;
  out = t.value(static_cast<std::size_t>(i)).b;
  return true;
}

bool param_read_int(const TableImage& t, const char* key, std::int64_t& out) {
  const int i = typed_index(t, key, ParamType::kInt);
  if (i < 0) return false;
  out = t.value(static_cast<std::size_t>(i)).i;
  return true;
}

bool param_read_string(const TableImage& t, const char* key, char* out, std::size_t cap) {
  const int i = typed_index(t, key, ParamType::kString);
  if (i < 0 || out == nullptr || cap == 0) return false;
  const int n = std::snprintf(out, cap, "%s", t.value(static_cast<std::size_t>(i)).s);
  return n >= 0 && static_cast<std::size_t>(n) < cap;
}

std::size_t param_read_array(const TableImage& t, const char* key, double* out, std::size_t cap, bool& ok) {
  ok = false;
  const int i = t.index_of(key);
  if (i < 0 || out == nullptr) return 0;
  const ParamType type = t.schema()->params[i].type;
  if (type != ParamType::kFloatArray && type != ParamType::kIntArray) return 0;
  const ParamValue& v = t.value(static_cast<std::size_t>(i));
  ok = v.len <= cap;
  const std::size_t n = v.len < cap ? v.len : cap;
  for (std::size_t k = 0; k < n; ++k) out[k] = v.arr[k];
  return n;
}

const char* startup_only_change(const TableImage& active, const TableImage& next) {
  const TableSchema* s = active.schema();
  if (s == nullptr || s != next.schema()) return "schema";
  for (std::size_t i = 0; i < s->param_count && i < kTableMaxParams; ++i) {
    const ParamDesc& p = s->params[i];
    if (p.startup_only && !same_value(p, active.value(i), next.value(i))) return p.key;
  }
  return nullptr;
}

}  // namespace fsw

#include "fsw/table.hpp"

#include <cmath>
#include <cstdarg>
#include <utility>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <toml++/toml.h>

#include "fsw/event.hpp"

namespace fsw {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kFloat: return "float";
    case ParamType::kString: return "string";
    case ParamType::kFloatArray: return "float[]";
    case ParamType::kIntArray: return "int[]";
  }
  return "?";
}

const char* to_string(TableActivation a) {
  switch (a) {
    case TableActivation::kAppDefined: return "the app's own code (not on the standard app base)";
    case TableActivation::kAnyCycle: return "at the start of any cycle";
    case TableActivation::kWhenDisarmed: return "only while disarmed (held until then)";
    case TableActivation::kOnGround: return "only on the ground (refused in flight)";
  }
  return "?";
}

const char* to_string(TableStatus s) {
  switch (s) {
    case TableStatus::kOk: return "ok";
    case TableStatus::kNoFile: return "no such file";
    case TableStatus::kEmpty: return "empty file";
    case TableStatus::kTooLarge: return "file too large";
    case TableStatus::kSyntax: return "TOML syntax error";
    case TableStatus::kWrongType: return "wrong type";
    case TableStatus::kOutOfRange: return "out of range";
    case TableStatus::kMissingKey: return "missing required key";
    case TableStatus::kUnknownKey: return "unknown key";
    case TableStatus::kRuleFailed: return "cross-field rule failed";
    case TableStatus::kBadSchema: return "bad schema";
    case TableStatus::kIoError: return "I/O error";
  }
  return "?";
}

std::uint32_t crc32(const void* data, std::size_t len, std::uint32_t seed) {
  // Bitwise IEEE 802.3 CRC-32 (reflected, poly 0xEDB88320). Tables are small; no lookup table.
  const std::uint8_t* p = static_cast<const std::uint8_t*>(data);
  std::uint32_t c = ~seed;
  for (std::size_t i = 0; i < len; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

// ---------------- TableImage ----------------
int TableImage::index_of(const char* key) const {
  if (schema_ == nullptr || key == nullptr) return -1;
  for (std::size_t i = 0; i < schema_->param_count; ++i) {
    if (std::strcmp(schema_->params[i].key, key) == 0) return static_cast<int>(i);
  }
  return -1;
}

double TableImage::get_float(const char* key, double fallback) const {
  const int i = index_of(key);
  if (i < 0) return fallback;
  const ParamType t = schema_->params[i].type;
  if (t == ParamType::kFloat) return values_[i].f;
  if (t == ParamType::kInt) return static_cast<double>(values_[i].i);
  return fallback;
}

std::int64_t TableImage::get_int(const char* key, std::int64_t fallback) const {
  const int i = index_of(key);
  if (i < 0 || schema_->params[i].type != ParamType::kInt) return fallback;
  return values_[i].i;
}

bool TableImage::get_bool(const char* key, bool fallback) const {
  const int i = index_of(key);
  if (i < 0 || schema_->params[i].type != ParamType::kBool) return fallback;
  return values_[i].b;
}

const char* TableImage::get_string(const char* key) const {
  const int i = index_of(key);
  if (i < 0 || schema_->params[i].type != ParamType::kString) return "";
  return values_[i].s;
}

std::size_t TableImage::get_array(const char* key, double* out, std::size_t cap) const {
  const int i = index_of(key);
  if (i < 0 || out == nullptr) return 0;
  const ParamType t = schema_->params[i].type;
  if (t != ParamType::kFloatArray && t != ParamType::kIntArray) return 0;
  const std::size_t n = values_[i].len < cap ? values_[i].len : cap;
  for (std::size_t k = 0; k < n; ++k) out[k] = values_[i].arr[k];
  return n;
}

// ---------------- Table ----------------
namespace {
// The open registration scope of this thread (executive start-up only).
thread_local TableRegistry* t_scope_reg = nullptr;
thread_local const char* t_scope_app = nullptr;
}  // namespace

Table::Table(const TableSchema& schema) : schema_(schema) {
  bufs_[0].schema_ = &schema_;
  bufs_[1].schema_ = &schema_;
  if (t_scope_reg != nullptr && t_scope_reg->add(t_scope_app, this)) registry_ = t_scope_reg;
}

Table::~Table() {
  if (registry_ != nullptr) registry_->remove(this);
}

TableStatus Table::stage(const char* path, EventService* events, const char* app) {
  const TableStatus st = load(path, events, app);
  if (st == TableStatus::kOk) {
    pending_ = false;
    staged_ = true;
  }
  return st;
}

bool Table::request_activate() {
  if (!staged_) return false;
  staged_ = false;
  pending_ = true;
  return true;
}

TableStatus Table::reject(TableStatus st, const char* src, const char* key, const char* rule, EventService* ev,
                          const char* app) {
  std::snprintf(last_error_, sizeof last_error_, "%s: key '%s': %s (%s)", src ? src : "?", key ? key : "-",
                to_string(st), rule ? rule : "");
  ++rejects_;
  pending_ = false;
  staged_ = false;  // the inactive buffer now holds the rejected text: nothing to release
  last_result_ = st;
  if (ev) {
    // Event text is capped at 122 chars: the file's base name, then key, check and rule, so
    // the rule detail is what gets truncated if anything.
    const char* base = src ? std::strrchr(src, '/') : nullptr;
    base = base ? base + 1 : (src ? src : "?");
    ev->send(app, kTableRejectEventId, EventType::kError, "table %s rejected: '%s' %s: %s", base, key ? key : "-",
             to_string(st), rule ? rule : "");
  }
  return st;
}

namespace {

// The value an optional key takes when the file does not give it.
void set_default(const ParamDesc& p, ParamValue& v) {
  v = ParamValue{};
  v.b = p.default_value != 0;
  v.i = static_cast<std::int64_t>(p.default_value);
  v.f = p.default_value;
  std::snprintf(v.s, sizeof v.s, "%s", p.default_str ? p.default_str : "");
  const std::size_t n = p.default_array != nullptr ? p.default_array_len : 0;
  for (std::size_t k = 0; k < n && k < kTableMaxArray; ++k) v.arr[k] = p.default_array[k];
  v.len = static_cast<std::uint16_t>(n < kTableMaxArray ? n : kTableMaxArray);
}

bool is_number(const toml::node& n) { return n.is_integer() || n.is_floating_point(); }
double as_number(const toml::node& n) {
  if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
  return n.as_floating_point()->get();
}
bool ranged(const ParamDesc& p) { return p.max > p.min; }

// Depth-first walk: every leaf key of the document must be a schema key.
bool find_unknown(const toml::table& t, const TableSchema& s, char* path, std::size_t path_len, std::size_t cap,
                  int depth, char* bad, std::size_t bad_cap) {
  if (depth > 8) {
    std::snprintf(bad, bad_cap, "%s", path);
    return true;
  }
  for (const auto& kv : t) {
    const std::string_view k = kv.first.str();
    std::size_t n = path_len;
    if (n > 0 && n + 1 < cap) path[n++] = '.';
    const std::size_t room = cap - n - 1;
    const std::size_t klen = k.size() < room ? k.size() : room;
    std::memcpy(path + n, k.data(), klen);
    path[n + klen] = '\0';
    if (kv.second.is_table()) {
      if (find_unknown(*kv.second.as_table(), s, path, n + klen, cap, depth + 1, bad, bad_cap)) return true;
    } else {
      bool known = false;
      for (std::size_t i = 0; i < s.param_count && !known; ++i) known = std::strcmp(s.params[i].key, path) == 0;
      if (!known) {
        std::snprintf(bad, bad_cap, "%s", path);
        return true;
      }
    }
    path[path_len] = '\0';
  }
  return false;
}

}  // namespace

TableStatus Table::load(const char* path, EventService* events, const char* app) {
  std::FILE* f = path ? std::fopen(path, "rb") : nullptr;
  if (f == nullptr) return reject(TableStatus::kNoFile, path, "-", "file must exist and be readable", events, app);
  // Read at most limit+1 bytes: a file over the limit is rejected without reading it all.
  static thread_local char buf[kTableMaxFileBytes + 2];
  const std::size_t n = std::fread(buf, 1, kTableMaxFileBytes + 1, f);
  const bool err = std::ferror(f) != 0;
  std::fclose(f);
  if (err) return reject(TableStatus::kIoError, path, "-", "read failed", events, app);
  if (n > kTableMaxFileBytes) return reject(TableStatus::kTooLarge, path, "-", "file must be <= 65536 bytes", events, app);
  buf[n] = '\0';
  if (std::strlen(buf) != n) return reject(TableStatus::kSyntax, path, "-", "NUL byte in file", events, app);
  return load_string(buf, path, events, app);
}

TableStatus Table::load_string(const char* text, const char* src, EventService* events, const char* app) {
  if (schema_.param_count > kTableMaxParams) return reject(TableStatus::kBadSchema, src, "-", "too many params", events, app);
  if (text == nullptr) return reject(TableStatus::kEmpty, src, "-", "table must not be empty", events, app);
  const std::size_t len = std::strlen(text);
  if (len > kTableMaxFileBytes) return reject(TableStatus::kTooLarge, src, "-", "file must be <= 65536 bytes", events, app);
  bool blank = true;
  for (std::size_t i = 0; i < len && blank; ++i) blank = (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r');
  if (blank) return reject(TableStatus::kEmpty, src, "-", "table must not be empty", events, app);

  toml::table doc;
  try {
    doc = toml::parse(std::string_view(text, len), std::string_view(src ? src : "table"));
  } catch (const toml::parse_error& e) {
    char rule[96];
    std::snprintf(rule, sizeof rule, "line %u: %.70s", static_cast<unsigned>(e.source().begin.line),
                  std::string(e.description()).c_str());
    return reject(TableStatus::kSyntax, src, "-", rule, events, app);
  } catch (...) {
    return reject(TableStatus::kSyntax, src, "-", "parser failure", events, app);
  }
  if (doc.empty()) return reject(TableStatus::kEmpty, src, "-", "table must not be empty", events, app);

  char path[128] = {0};
  char bad[128] = {0};
  if (find_unknown(doc, schema_, path, 0, sizeof path, 0, bad, sizeof bad)) {
    return reject(TableStatus::kUnknownKey, src, bad, "key not in schema", events, app);
  }

  TableImage& img = bufs_[1 - active_idx_];
  char rule[96];
  for (std::size_t i = 0; i < schema_.param_count; ++i) {
    const ParamDesc& p = schema_.params[i];
    ParamValue& v = img.values_[i];
    v = ParamValue{};
    toml::node_view<const toml::node> nv;
    try {
      nv = std::as_const(doc).at_path(std::string_view(p.key));
    } catch (...) {
      return reject(TableStatus::kSyntax, src, p.key, "bad key path", events, app);
    }
    const toml::node* node = nv.node();
    if (node == nullptr) {
      if (p.required) return reject(TableStatus::kMissingKey, src, p.key, "required", events, app);
      set_default(p, v);
      continue;
    }
    v.present = true;
    switch (p.type) {
      case ParamType::kBool:
        if (!node->is_boolean()) return reject(TableStatus::kWrongType, src, p.key, "must be a boolean", events, app);
        v.b = node->as_boolean()->get();
        break;
      case ParamType::kInt: {
        if (!node->is_integer()) return reject(TableStatus::kWrongType, src, p.key, "must be an integer", events, app);
        v.i = node->as_integer()->get();
        v.f = static_cast<double>(v.i);
        if (ranged(p) && (v.f < p.min || v.f > p.max)) {
          std::snprintf(rule, sizeof rule, "%lld not in [%g, %g] %s", static_cast<long long>(v.i), p.min, p.max, p.unit);
          return reject(TableStatus::kOutOfRange, src, p.key, rule, events, app);
        }
        break;
      }
      case ParamType::kFloat: {
        if (!is_number(*node)) return reject(TableStatus::kWrongType, src, p.key, "must be a number", events, app);
        v.f = as_number(*node);
        if (!std::isfinite(v.f)) return reject(TableStatus::kOutOfRange, src, p.key, "must be finite", events, app);
        if (ranged(p) && (v.f < p.min || v.f > p.max)) {
          std::snprintf(rule, sizeof rule, "%g not in [%g, %g] %s", v.f, p.min, p.max, p.unit);
          return reject(TableStatus::kOutOfRange, src, p.key, rule, events, app);
        }
        break;
      }
      case ParamType::kString: {
        if (!node->is_string()) return reject(TableStatus::kWrongType, src, p.key, "must be a string", events, app);
        const std::string& s = node->as_string()->get();
        const double maxlen = p.max > 0 ? p.max : static_cast<double>(kTableMaxString - 1);
        if (static_cast<double>(s.size()) < p.min || static_cast<double>(s.size()) > maxlen ||
            s.size() >= kTableMaxString) {
          std::snprintf(rule, sizeof rule, "length %zu not in [%g, %g]", s.size(), p.min, maxlen);
          return reject(TableStatus::kOutOfRange, src, p.key, rule, events, app);
        }
        std::memcpy(v.s, s.data(), s.size());
        v.s[s.size()] = '\0';
        break;
      }
      case ParamType::kFloatArray:
      case ParamType::kIntArray: {
        const bool ints = p.type == ParamType::kIntArray;
        if (!node->is_array()) return reject(TableStatus::kWrongType, src, p.key, "must be an array", events, app);
        const toml::array& a = *node->as_array();
        if (a.size() < p.min_len || a.size() > p.max_len || a.size() > kTableMaxArray) {
          std::snprintf(rule, sizeof rule, "%zu elements, need %u..%u", a.size(), p.min_len, p.max_len);
          return reject(TableStatus::kOutOfRange, src, p.key, rule, events, app);
        }
        for (std::size_t k = 0; k < a.size(); ++k) {
          const toml::node& e = a[k];
          if (ints ? !e.is_integer() : !is_number(e)) {
            return reject(TableStatus::kWrongType, src, p.key, ints ? "elements must be integers" : "elements must be numbers",
                          events, app);
          }
          const double x = as_number(e);
          if (!std::isfinite(x) || (ranged(p) && (x < p.min || x > p.max))) {
            std::snprintf(rule, sizeof rule, "element %zu = %g not in [%g, %g] %s", k, x, p.min, p.max, p.unit);
            return reject(TableStatus::kOutOfRange, src, p.key, rule, events, app);
          }
          v.arr[k] = x;
        }
        v.len = static_cast<std::uint16_t>(a.size());
        break;
      }
    }
  }
  for (std::size_t r = 0; r < schema_.rule_count; ++r) {
    const CrossRule& cr = schema_.rules[r];
    if (cr.check == nullptr) continue;
    char msg[96] = {0};
    if (!cr.check(img, msg, sizeof msg)) {
      char why[120];
      std::snprintf(why, sizeof why, "%s", msg[0] ? msg : cr.description);
      return reject(TableStatus::kRuleFailed, src, cr.name, why, events, app);
    }
  }
  pending_ = true;
  staged_ = false;
  last_result_ = TableStatus::kOk;
  ++loads_;
  last_error_[0] = '\0';
  return TableStatus::kOk;
}

TableStatus Table::load_defaults() {
  TableImage& img = bufs_[1 - active_idx_];
  for (std::size_t i = 0; i < schema_.param_count && i < kTableMaxParams; ++i) {
    set_default(schema_.params[i], img.values_[i]);
  }
  pending_ = true;
  staged_ = false;
  return TableStatus::kOk;
}

bool Table::activate() {
  if (!pending_) return false;
  active_idx_ = 1 - active_idx_;
  pending_ = false;
  has_active_ = true;
  ++activations_;
  static thread_local char text[kTableMaxFileBytes];
  const std::size_t n = dump_to(text, sizeof text);
  crc_ = crc32(text, n);
  return true;
}

namespace {
std::size_t put(char* buf, std::size_t cap, std::size_t at, const char* fmt, ...) __attribute__((format(printf, 4, 5)));
std::size_t put(char* buf, std::size_t cap, std::size_t at, const char* fmt, ...) {
  if (at >= cap) return cap;
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf + at, cap - at, fmt, ap);
  va_end(ap);
  if (n < 0) return cap;
  return at + static_cast<std::size_t>(n);
}
// Floats always carry a '.' or exponent so they re-parse as floats.
std::size_t put_float(char* buf, std::size_t cap, std::size_t at, double x) {
  char tmp[40];
  std::snprintf(tmp, sizeof tmp, "%.17g", x);
  const bool has_dot = std::strpbrk(tmp, ".eE") != nullptr;
  return put(buf, cap, at, "%s%s", tmp, has_dot ? "" : ".0");
}
}  // namespace

std::size_t Table::dump_to(char* buf, std::size_t cap) const {
  if (!has_active_ || buf == nullptr || cap == 0) return 0;
  const TableImage& img = active();
  std::size_t at = put(buf, cap, 0, "# %s table (dump of the active table)\n", schema_.name);
  for (std::size_t i = 0; i < schema_.param_count && at < cap; ++i) {
    const ParamDesc& p = schema_.params[i];
    const ParamValue& v = img.values_[i];
    at = put(buf, cap, at, "%s = ", p.key);
    switch (p.type) {
      case ParamType::kBool: at = put(buf, cap, at, "%s", v.b ? "true" : "false"); break;
      case ParamType::kInt: at = put(buf, cap, at, "%lld", static_cast<long long>(v.i)); break;
      case ParamType::kFloat: at = put_float(buf, cap, at, v.f); break;
      case ParamType::kString: {
        at = put(buf, cap, at, "\"");
        for (const char* c = v.s; *c && at < cap; ++c) {
          if (*c == '"' || *c == '\\') at = put(buf, cap, at, "\\");
          at = put(buf, cap, at, "%c", *c);
        }
        at = put(buf, cap, at, "\"");
        break;
      }
      case ParamType::kFloatArray:
      case ParamType::kIntArray: {
        at = put(buf, cap, at, "[");
        for (std::size_t k = 0; k < v.len; ++k) {
          if (k) at = put(buf, cap, at, ", ");
          if (p.type == ParamType::kIntArray) {
            at = put(buf, cap, at, "%lld", static_cast<long long>(v.arr[k]));
          } else {
            at = put_float(buf, cap, at, v.arr[k]);
          }
        }
        at = put(buf, cap, at, "]");
        break;
      }
    }
    at = (p.unit && p.unit[0]) ? put(buf, cap, at, "  # %s\n", p.unit) : put(buf, cap, at, "\n");
  }
  if (at >= cap) return 0;
  return at;
}

bool Table::dump(const char* path) const {
  static thread_local char text[kTableMaxFileBytes];
  const std::size_t n = dump_to(text, sizeof text);
  if (n == 0 || path == nullptr) return false;
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(text, 1, n, f) == n;
  return (std::fclose(f) == 0) && ok;
}

bool TableCatalog::add(const TableSchema* s) {
  if (s == nullptr) return false;
  for (std::size_t i = 0; i < count_; ++i) {
    if (schemas_[i] == s) return true;
  }
  if (count_ >= kCapacity) return false;
  schemas_[count_++] = s;
  return true;
}

namespace {
// The default elements as a TOML array, "[a, b, c]".
void format_array_default(const ParamDesc& p, char* out, std::size_t cap) {
  std::size_t at = put(out, cap, 0, "[");
  const std::size_t n = p.default_array != nullptr ? p.default_array_len : 0;
  for (std::size_t k = 0; k < n && at < cap; ++k) at = put(out, cap, at, k ? ", %g" : "%g", p.default_array[k]);
  (void)put(out, cap, at, "]");
}
}  // namespace

bool write_tables_markdown(const TableCatalog& cat, const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  std::fprintf(f,
               "# Tables reference\n\n"
               "Generated by `build/bin/fsw_dict --tables docs/tables.md` from the schemas the apps register\n"
               "(do not edit by hand). Every table is TOML, at most 64 KiB, validated against its schema\n"
               "before activation: wrong type, out-of-range value, missing required key, unknown key,\n"
               "syntax error, empty or oversized file, or a failed cross-field rule rejects the whole\n"
               "table with an ERROR event (event id 30) naming the key and the rule; the active table\n"
               "stays. Ranges are inclusive; `-` means unbounded. Dotted keys are TOML sub-tables.\n"
               "The schedule and start-up tables are described in docs/architecture.md.\n\n"
               "## Table maintenance by ground command\n\n"
               "Every table an app constructs registers with the executive under its table name and its\n"
               "app name. The executive's commands (docs/icd.md, `gnd table ...`, docs/ground.md):\n\n"
               "| command | fc | arguments | effect |\n"
               "| --- | --- | --- | --- |\n"
               "| `EXEC.TABLE_LOAD` | 4 | `table`, `file` | parse + validate `file` into the table's inactive buffer "
               "and hold it (staged); `NAME.toml` reads the tables directory, `staging/NAME.toml` the staging "
               "directory (`fsw --table-staging-dir`); any other path (`..`, `/`, sub-directories, not `.toml`) "
               "is refused. A rejected file raises event 30 (file, key, rule); the active table stays |\n"
               "| `EXEC.TABLE_ACTIVATE` | 5 | `table` | release the staged table; the owning app swaps it in at its "
               "next cycle (its own safe point) and exec confirms with event 52 and the new CRC. Nothing staged: "
               "error (event 51). Not taken within 5 exec cycles: event 57 (the app activates only at init) |\n"
               "| `EXEC.TABLE_DUMP` | 6 | `table`, `file` (optional) | write the active table as TOML to "
               "`<dump dir>/file` (default `<table>.toml`, `fsw --table-dump-dir`); event 53 reports the CRC. "
               "The dumped file loads back to the same CRC |\n\n"
               "`table` is a table name or an owning app name (its first table). `TABLES.HK` carries, for every "
               "table (up to 24, entry order in its `names` field) every exec cycle, the active CRC, load/reject/activation counts, the last load "
               "result (TableStatus: 0 ok, 1 no file, 2 empty, 3 too large, 4 syntax, 5 wrong type, 6 out of range, "
               "7 missing key, 8 unknown key, 9 rule, 11 I/O), and the staged and pending flags. Every rejection bumps "
               "EXEC.HK `cmd_error_count`.\n");
  // Stable order: by name.
  const TableSchema* order[TableCatalog::kCapacity];
  const std::size_t n = cat.size();
  for (std::size_t i = 0; i < n; ++i) order[i] = cat.at(i);
  for (std::size_t i = 1; i < n; ++i) {
    for (std::size_t j = i; j > 0 && std::strcmp(order[j - 1]->name, order[j]->name) > 0; --j) {
      const TableSchema* t = order[j];
      order[j] = order[j - 1];
      order[j - 1] = t;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const TableSchema& s = *order[i];
    std::fprintf(f, "\n## %s (`tables/%s`)\n\n%s\n\n", s.name, s.file, s.description);
    std::fprintf(f, "Ground table activation: %s", to_string(s.activation));
    std::fprintf(f, s.activation == TableActivation::kAppDefined
                        ? "; see the app's documentation for what it refuses.\n\n"
                        : "; a table that changes a start-up-only key is refused whole.\n\n");
    std::fprintf(f, "| key | type | unit | range | required | default | start-up only | description |\n"
                    "| --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (std::size_t k = 0; k < s.param_count; ++k) {
      const ParamDesc& p = s.params[k];
      char range[64] = "-";
      if (p.type == ParamType::kString) {
        if (p.max > 0) std::snprintf(range, sizeof range, "length %g .. %g", p.min, p.max);
      } else if (p.max > p.min) {
        std::snprintf(range, sizeof range, "%g .. %g", p.min, p.max);
      }
      char type[32];
      if (p.type == ParamType::kFloatArray || p.type == ParamType::kIntArray) {
        std::snprintf(type, sizeof type, "%s (%u..%u)", to_string(p.type), p.min_len, p.max_len);
      } else {
        std::snprintf(type, sizeof type, "%s", to_string(p.type));
      }
      char def[72] = "-";
      if (!p.required) {
        if (p.type == ParamType::kString) {
          std::snprintf(def, sizeof def, "\"%s\"", p.default_str ? p.default_str : "");
        } else if (p.type == ParamType::kBool) {
          std::snprintf(def, sizeof def, "%s", p.default_value != 0 ? "true" : "false");
        } else if (p.type == ParamType::kFloatArray || p.type == ParamType::kIntArray) {
          format_array_default(p, def, sizeof def);
        } else {
          std::snprintf(def, sizeof def, "%g", p.default_value);
        }
      }
      std::fprintf(f, "| `%s` | %s | %s | %s | %s | %s | %s | %s |\n", p.key, type, (p.unit && p.unit[0]) ? p.unit : "-",
                   range, p.required ? "yes" : "no", def, p.startup_only ? "yes" : "-", p.description);
    }
    if (s.rule_count > 0) {
      std::fprintf(f, "\nCross-field rules:\n\n");
      for (std::size_t r = 0; r < s.rule_count; ++r) std::fprintf(f, "- `%s`: %s\n", s.rules[r].name, s.rules[r].description);
    }
  }
  return std::fclose(f) == 0;
}

// ---------------- TableRegistry ----------------
bool TableRegistry::add(const char* app, Table* t) {
  if (t == nullptr || count_ >= kCapacity) return false;
  for (std::size_t i = 0; i < count_; ++i) {
    if (tables_[i] == t) return false;
  }
  tables_[count_] = t;
  std::snprintf(apps_[count_], kTableNameMax, "%s", app ? app : "");
  ++count_;
  return true;
}

void TableRegistry::remove(const Table* t) {
  for (std::size_t i = 0; i < count_; ++i) {
    if (tables_[i] != t) continue;
    for (std::size_t j = i + 1; j < count_; ++j) {
      tables_[j - 1] = tables_[j];
      std::memcpy(apps_[j - 1], apps_[j], kTableNameMax);
    }
    --count_;
    tables_[count_] = nullptr;
    return;
  }
}

void TableRegistry::remove_app(const char* app) {
  if (app == nullptr) return;
  std::size_t i = 0;
  while (i < count_) {  // bounded: count_ shrinks on every removal
    if (std::strcmp(apps_[i], app) == 0) {
      tables_[i]->registry_ = nullptr;
      remove(tables_[i]);
    } else {
      ++i;
    }
  }
}

int TableRegistry::find(const char* name) const {
  if (name == nullptr || name[0] == '\0') return -1;
  for (std::size_t i = 0; i < count_; ++i) {
    if (std::strcmp(tables_[i]->schema().name, name) == 0) return static_cast<int>(i);
  }
  for (std::size_t i = 0; i < count_; ++i) {
    if (std::strcmp(apps_[i], name) == 0) return static_cast<int>(i);
  }
  return -1;
}

TableRegistrationScope::TableRegistrationScope(TableRegistry& reg, const char* app)
    : prev_reg_(t_scope_reg), prev_app_(t_scope_app) {
  t_scope_reg = &reg;
  t_scope_app = app;
}

TableRegistrationScope::~TableRegistrationScope() {
  t_scope_reg = prev_reg_;
  t_scope_app = prev_app_;
}

// ---------------- table-command paths ----------------
namespace {
// "NAME.toml" with NAME of [A-Za-z0-9_.-], first char not '.', no "..".
bool plain_toml_name(const char* s, std::size_t max_len) {
  const std::size_t n = ::strnlen(s, max_len + 1);
  if (n < 6 || n > max_len || s[0] == '.') return false;
  if (std::strcmp(s + n - 5, ".toml") != 0 || std::strstr(s, "..") != nullptr) return false;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = s[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}
bool join(const char* dir, const char* name, char* out, std::size_t cap) {
  if (dir == nullptr || dir[0] == '\0') return false;
  const int n = std::snprintf(out, cap, "%s/%s", dir, name);
  return n > 0 && static_cast<std::size_t>(n) < cap;
}
constexpr std::size_t kMaxTableFileName = 63;
}  // namespace

bool resolve_table_load_path(const char* arg, const char* tables_dir, const char* staging_dir, char* out,
                             std::size_t cap) {
  if (arg == nullptr || out == nullptr) return false;
  static constexpr char kStaging[] = "staging/";
  if (std::strncmp(arg, kStaging, sizeof kStaging - 1) == 0) {
    const char* name = arg + sizeof kStaging - 1;
    return plain_toml_name(name, kMaxTableFileName) && join(staging_dir, name, out, cap);
  }
  return plain_toml_name(arg, kMaxTableFileName) && join(tables_dir, arg, out, cap);
}

bool resolve_table_dump_path(const char* arg, const char* dump_dir, char* out, std::size_t cap) {
  if (arg == nullptr || out == nullptr) return false;
  return plain_toml_name(arg, kMaxTableFileName) && join(dump_dir, arg, out, cap);
}

}  // namespace fsw

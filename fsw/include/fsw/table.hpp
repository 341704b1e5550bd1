// Parameter tables: TOML files checked against a schema, double-buffered.
//
//   Table t(kMySchema);
//   t.load("tables/my.toml", &events, "MYAPP");   // parse + validate into the inactive buffer
//   ...at the app's safe point:  if (t.activate()) copy_params(t.active());
//
// A table that fails (syntax, wrong type, out of range, missing required key, unknown key,
// cross-field rule, empty or oversized file) is rejected with an ERROR event naming the file,
// the key and the rule; the active table is unchanged.
//
// Keys may be dotted ("gains.kp") for TOML sub-tables. Array parameters hold numbers only.
// Parsing (toml++) allocates: loading is a start-up or ground-commanded maintenance action,
// never the fixed-rate path. activate() and the getters do not allocate.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fsw {

class EventService;

enum class ParamType : std::uint8_t { kBool, kInt, kFloat, kString, kFloatArray, kIntArray };
const char* to_string(ParamType t);

// The largest table (autonomy: landing + ingress, 71 keys) fits with room to grow; 96 keeps one
// TableImage under 36 KB (ParamValue ~370 bytes).
constexpr std::size_t kTableMaxParams = 96;
constexpr std::size_t kTableMaxArray = 32;
constexpr std::size_t kTableMaxString = 64;
constexpr std::size_t kTableMaxFileBytes = 64 * 1024;
constexpr std::uint16_t kTableRejectEventId = 30;  // event id of every table rejection

struct ParamDesc {
  const char* key = "";
  ParamType type = ParamType::kFloat;
  const char* unit = "";
  double min = 0;            // numbers and array elements; strings: min length
  double max = 0;            // strings: max length
  bool required = true;      // optional keys take default_value / default_str
  const char* description = "";
  double default_value = 0;
  const char* default_str = "";
  std::uint16_t min_len = 1;  // arrays: allowed element counts
  std::uint16_t max_len = 1;
  // A start-up-only parameter sizes memory, a pipe or a device at init: a ground table that
  // changes it is refused by fsw::StandardApp (restart to change it).
  bool startup_only = false;
  // Optional arrays: the default elements (default_array_len of them; nullptr: none).
  const double* default_array = nullptr;
  std::uint16_t default_array_len = 0;
};

struct ParamValue {
  bool present = false;
  bool b = false;
  std::int64_t i = 0;
  double f = 0;
  char s[kTableMaxString] = {0};
  std::uint16_t len = 0;       // arrays
  double arr[kTableMaxArray] = {0};
};

class TableImage;

// A cross-field rule: returns false and writes why into msg (<= 80 chars) if violated.
struct CrossRule {
  const char* name = "";
  const char* description = "";
  bool (*check)(const TableImage& t, char* msg, std::size_t msg_cap) = nullptr;
};

// When a validated ground table may replace the active one. fsw::StandardApp applies the
// policy its schema states; kAppDefined marks an app that still writes its own safe point.
enum class TableActivation : std::uint8_t {
  kAppDefined = 0,  // the app's own code decides (apps not on fsw::StandardApp)
  kAnyCycle,        // at the start of the app's next cycle
  kWhenDisarmed,    // held while the app reports armed(), taken at the first disarmed cycle
  kOnGround,        // refused while the app reports !on_ground(); taken at a cycle on the ground
};
const char* to_string(TableActivation a);

struct TableSchema {
  const char* name = "";         // e.g. "heartbeat"
  const char* file = "";         // default file under tables/, e.g. "heartbeat.toml"
  const char* description = "";
  const ParamDesc* params = nullptr;
  std::size_t param_count = 0;
  const CrossRule* rules = nullptr;
  std::size_t rule_count = 0;
  TableActivation activation = TableActivation::kAppDefined;
};

// The values of one table, indexed like schema.params.
class TableImage {
 public:
  const TableSchema* schema() const { return schema_; }
  int index_of(const char* key) const;  // -1 if not in the schema
  // Getters by key: return the fallback if the key is unknown (a programming error, which
  // the unit tests of each app catch) or the wrong type.
  double get_float(const char* key, double fallback = 0) const;  // kFloat or kInt
  std::int64_t get_int(const char* key, std::int64_t fallback = 0) const;
  bool get_bool(const char* key, bool fallback = false) const;
  const char* get_string(const char* key) const;  // "" if unknown
  // Array: copies up to cap elements, returns the count copied (0 if unknown).
  std::size_t get_array(const char* key, double* out, std::size_t cap) const;
  const ParamValue& value(std::size_t idx) const { return values_[idx]; }

 private:
  friend class Table;
  const TableSchema* schema_ = nullptr;
  ParamValue values_[kTableMaxParams];
};

enum class TableStatus : std::uint8_t {
  kOk = 0, kNoFile, kEmpty, kTooLarge, kSyntax, kWrongType, kOutOfRange, kMissingKey,
  kUnknownKey, kRuleFailed, kBadSchema, kIoError,
};
const char* to_string(TableStatus s);

class TableRegistry;

class Table {
 public:
  // If a TableRegistrationScope is open on this thread (the executive opens one while it
  // creates and inits an app), the table registers itself under that app's name, so the
  // executive's table service can find every app's tables by name without per-app code.
  explicit Table(const TableSchema& schema);
  ~Table();
  Table(const Table&) = delete;
  Table& operator=(const Table&) = delete;

  // Parse + validate into the inactive buffer. On failure the inactive buffer is discarded,
  // an ERROR event is sent (if events != nullptr) and last_error() says file, key and rule.
  TableStatus load(const char* path, EventService* events = nullptr, const char* app = "TBL");
  TableStatus load_string(const char* toml_text, const char* source_name,
                          EventService* events = nullptr, const char* app = "TBL");
  // Fill the inactive buffer from schema defaults (for optional-only tables / tests).
  TableStatus load_defaults();

  // Ground-commanded load: parse + validate into the inactive buffer like load(), but hold it
  // (staged) until request_activate(); the owning app's activate() ignores a staged table.
  TableStatus stage(const char* path, EventService* events = nullptr, const char* app = "TBL");
  bool staged() const { return staged_; }
  // Release the staged table to the owning app's next activate(). False if nothing staged.
  bool request_activate();

  bool pending() const { return pending_; }
  // The validated image waiting for activate(), so an app can run its own consistency checks
  // before swapping; discard_pending() drops it and keeps the active table.
  const TableImage& pending_image() const { return bufs_[1 - active_idx_]; }
  void discard_pending() { pending_ = false; }
  // Owning app's safe point: swap the validated inactive buffer in. True if swapped.
  bool activate();
  std::uint32_t activation_count() const { return activations_; }
  TableStatus last_result() const { return last_result_; }  // of the last load/stage
  bool has_active() const { return has_active_; }
  const TableImage& active() const { return bufs_[active_idx_]; }
  std::uint32_t crc() const { return crc_; }  // CRC-32 (IEEE) of the active table's dump
  std::uint32_t load_count() const { return loads_; }
  std::uint32_t reject_count() const { return rejects_; }
  const char* last_error() const { return last_error_; }
  // The parts of the last rejection, for callers that report it in their own words (the
  // scenario loader prefixes the key with its section): the key ("-" if none) and the rule.
  const char* last_error_key() const { return last_error_key_; }
  const char* last_error_rule() const { return last_error_rule_; }

  // Write the active table as TOML. Returns false on I/O error or no active table.
  bool dump(const char* path) const;
  // Canonical TOML text of the active table into buf; returns length (0 if none/too small).
  std::size_t dump_to(char* buf, std::size_t cap) const;

  const TableSchema& schema() const { return schema_; }

 private:
  friend class TableRegistry;
  TableStatus reject(TableStatus st, const char* src, const char* key, const char* rule,
                     EventService* ev, const char* app);
  const TableSchema& schema_;
  TableImage bufs_[2];
  int active_idx_ = 0;
  bool has_active_ = false;
  bool pending_ = false;
  bool staged_ = false;
  TableStatus last_result_ = TableStatus::kOk;
  std::uint32_t activations_ = 0;
  TableRegistry* registry_ = nullptr;  // where this table registered itself (if anywhere)
  std::uint32_t crc_ = 0;
  std::uint32_t loads_ = 0;
  std::uint32_t rejects_ = 0;
  char last_error_[200] = {0};
  char last_error_key_[64] = {0};
  char last_error_rule_[128] = {0};
};

std::uint32_t crc32(const void* data, std::size_t len, std::uint32_t seed = 0);

// Catalog of every table schema in the configuration, for docs/tables.md.
class TableCatalog {
 public:
  static constexpr std::size_t kCapacity = 64;
  bool add(const TableSchema* s);  // false if full; duplicates (same pointer) ignored
  std::size_t size() const { return count_; }
  const TableSchema* at(std::size_t i) const { return schemas_[i]; }

 private:
  const TableSchema* schemas_[kCapacity] = {nullptr};
  std::size_t count_ = 0;
};
bool write_tables_markdown(const TableCatalog& cat, const char* path);

// The live Table objects of the running configuration with their owning app, filled by
// Table's constructor inside a TableRegistrationScope. Fixed capacity, no allocation.
constexpr std::size_t kTableNameMax = 24;  // table / app name argument in table commands
class TableRegistry {
 public:
  static constexpr std::size_t kCapacity = 32;
  bool add(const char* app, Table* t);  // false if full or already present
  void remove(const Table* t);
  void remove_app(const char* app);     // e.g. the app's init failed: it never activates
  std::size_t size() const { return count_; }
  Table* table_at(std::size_t i) const { return tables_[i]; }
  const char* app_at(std::size_t i) const { return apps_[i]; }
  // Index of the table whose schema name is name, else of the first table owned by the app
  // called name; -1 if none.
  int find(const char* name) const;

 private:
  Table* tables_[kCapacity] = {nullptr};
  char apps_[kCapacity][kTableNameMax] = {{0}};
  std::size_t count_ = 0;
};

// RAII: while alive, Tables constructed on this thread register into reg under app.
class TableRegistrationScope {
 public:
  TableRegistrationScope(TableRegistry& reg, const char* app);
  ~TableRegistrationScope();
  TableRegistrationScope(const TableRegistrationScope&) = delete;
  TableRegistrationScope& operator=(const TableRegistrationScope&) = delete;

 private:
  TableRegistry* prev_reg_;
  const char* prev_app_;
};

// Table-command file arguments. A load file is "NAME.toml" (in tables_dir) or
// "staging/NAME.toml" (in staging_dir); a dump file is "NAME.toml" in dump_dir. NAME is
// [A-Za-z0-9_.-], not starting with '.', so no path traversal or absolute path can pass.
// Return false (out untouched or partial) if the argument is not allowed or does not fit.
bool resolve_table_load_path(const char* arg, const char* tables_dir, const char* staging_dir, char* out,
                             std::size_t cap);
bool resolve_table_dump_path(const char* arg, const char* dump_dir, char* out, std::size_t cap);

}  // namespace fsw

#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "fsw/event.hpp"
#include "fsw/table.hpp"

namespace {

const fsw::ParamDesc kParams[] = {
    {"rate_hz", fsw::ParamType::kFloat, "Hz", 1.0, 500.0, true, "loop rate"},
    {"count", fsw::ParamType::kInt, "", 0, 10, true, "a count"},
    {"enabled", fsw::ParamType::kBool, "", 0, 0, true, "switch"},
    {"name", fsw::ParamType::kString, "", 1, 8, true, "short name"},
    {"gains.kp", fsw::ParamType::kFloat, "1/s", 0.0, 5.0, true, "proportional gain"},
    {"gains.ki", fsw::ParamType::kFloat, "1/s2", 0.0, 5.0, false, "integral gain", 0.25},
    {"offsets_m", fsw::ParamType::kFloatArray, "m", -1.0, 1.0, true, "three offsets", 0, "", 3, 3},
    {"min_rate_hz", fsw::ParamType::kFloat, "Hz", 0.0, 500.0, false, "lower rate", 1.0},
};

bool min_below_rate(const fsw::TableImage& t, char* msg, std::size_t cap) {
  if (t.get_float("min_rate_hz") <= t.get_float("rate_hz")) return true;
  std::snprintf(msg, cap, "min_rate_hz %g > rate_hz %g", t.get_float("min_rate_hz"), t.get_float("rate_hz"));
  return false;
}
const fsw::CrossRule kRules[] = {{"min_rate_below_rate", "min_rate_hz <= rate_hz", min_below_rate}};
const fsw::TableSchema kSchema = {"demo", "demo.toml", "demo table", kParams, 8, kRules, 1};

const char* kGood =
    "rate_hz = 100.0\ncount = 3\nenabled = true\nname = \"abc\"\noffsets_m = [0.1, -0.2, 0.3]\n"
    "[gains]\nkp = 1.5\n";

}  // namespace

TEST_GROUP(Table) {
  fsw::Table* t;
  fsw::EventService* ev;
  fsw::EventCapture* cap;
  void setup() override {
    t = new fsw::Table(kSchema);
    fsw::EventConfig cfg;
    cfg.console = false;
    ev = new fsw::EventService(nullptr, nullptr, cfg);
    cap = new fsw::EventCapture();
    ev->add_sink(cap);
    CHECK(fsw::TableStatus::kOk == t->load_string(kGood, "good.toml", ev, "DEMO"));
    CHECK_TRUE(t->activate());
  }
  void teardown() override {
    delete cap;
    delete ev;
    delete t;
  }
  // A rejected table must leave the active one exactly as it was and say why.
  void expect_reject(const char* text, fsw::TableStatus st, const char* key) {
    const std::uint32_t crc = t->crc();
    CHECK(st == t->load_string(text, "bad.toml", ev, "DEMO"));
    CHECK_FALSE(t->pending());
    CHECK_FALSE(t->activate());
    CHECK_EQUAL(crc, t->crc());
    DOUBLES_EQUAL(100.0, t->active().get_float("rate_hz"), 0);
    const fsw::EventRecord* r = cap->last();
    CHECK(r != nullptr);
    CHECK(fsw::EventType::kError == r->type);
    STRCMP_EQUAL("DEMO", r->app);
    STRCMP_CONTAINS(key, r->text);
    STRCMP_CONTAINS("bad.toml", r->text);
    STRCMP_CONTAINS(key, t->last_error());
    STRCMP_CONTAINS(fsw::to_string(st), t->last_error());
  }
};

TEST(Table, GoodTableValuesAndDefaults) {
  const fsw::TableImage& a = t->active();
  DOUBLES_EQUAL(100.0, a.get_float("rate_hz"), 0);
  CHECK_EQUAL(3, a.get_int("count"));
  CHECK_TRUE(a.get_bool("enabled"));
  STRCMP_EQUAL("abc", a.get_string("name"));
  DOUBLES_EQUAL(1.5, a.get_float("gains.kp"), 0);
  DOUBLES_EQUAL(0.25, a.get_float("gains.ki"), 0);  // optional, default
  double off[3];
  CHECK_EQUAL(3u, a.get_array("offsets_m", off, 3));
  DOUBLES_EQUAL(-0.2, off[1], 0);
  CHECK_TRUE(t->crc() != 0);
}

TEST(Table, WrongType) { expect_reject("rate_hz = \"fast\"\ncount = 3\nenabled = true\nname = \"a\"\noffsets_m=[0,0,0]\ngains.kp=1\n", fsw::TableStatus::kWrongType, "rate_hz"); }

TEST(Table, OutOfRange) {
  expect_reject("rate_hz = 1000.0\ncount = 3\nenabled = true\nname = \"a\"\noffsets_m=[0,0,0]\ngains.kp=1\n",
                fsw::TableStatus::kOutOfRange, "rate_hz");
}

TEST(Table, ArrayElementOutOfRangeAndWrongLength) {
  expect_reject("rate_hz = 10\ncount = 3\nenabled = true\nname = \"a\"\noffsets_m=[0,2,0]\ngains.kp=1\n",
                fsw::TableStatus::kOutOfRange, "offsets_m");
  expect_reject("rate_hz = 10\ncount = 3\nenabled = true\nname = \"a\"\noffsets_m=[0,0]\ngains.kp=1\n",
                fsw::TableStatus::kOutOfRange, "offsets_m");
}

TEST(Table, IntegerRequiredForIntKey) {
  expect_reject("rate_hz = 10\ncount = 3.5\nenabled = true\nname = \"a\"\noffsets_m=[0,0,0]\ngains.kp=1\n",
                fsw::TableStatus::kWrongType, "count");
}

TEST(Table, MissingKey) {
  expect_reject("rate_hz = 10\nenabled = true\nname = \"a\"\noffsets_m=[0,0,0]\ngains.kp=1\n",
                fsw::TableStatus::kMissingKey, "count");
}

TEST(Table, UnknownKey) {
  expect_reject("rate_hz = 10\ncount = 1\nenabled = true\nname = \"a\"\noffsets_m=[0,0,0]\ngains.kp=1\ngains.kd=2\n",
                fsw::TableStatus::kUnknownKey, "gains.kd");
}

TEST(Table, SyntaxError) { expect_reject("rate_hz = = 10\n", fsw::TableStatus::kSyntax, "line 1"); }

TEST(Table, EmptyFile) {
  expect_reject("", fsw::TableStatus::kEmpty, "-");
  expect_reject("  \n\n", fsw::TableStatus::kEmpty, "-");
  expect_reject("# only a comment\n", fsw::TableStatus::kEmpty, "-");
}

TEST(Table, HugeFile) {
  std::string huge(fsw::kTableMaxFileBytes + 10, '#');
  expect_reject(huge.c_str(), fsw::TableStatus::kTooLarge, "-");
  const char* path = "/tmp/fsw_test_huge.toml";
  std::FILE* f = std::fopen(path, "w");
  CHECK(f != nullptr);
  std::string body(200000, ' ');
  std::fwrite(body.data(), 1, body.size(), f);
  std::fclose(f);
  CHECK(fsw::TableStatus::kTooLarge == t->load(path, ev, "DEMO"));
  STRCMP_CONTAINS(path, t->last_error());
  std::remove(path);
}

TEST(Table, MissingFile) {
  CHECK(fsw::TableStatus::kNoFile == t->load("/nonexistent/demo.toml", ev, "DEMO"));
  STRCMP_CONTAINS("demo.toml", cap->last()->text);
  STRCMP_CONTAINS("/nonexistent/demo.toml", t->last_error());
}

TEST(Table, NonFiniteRejected) {
  expect_reject("rate_hz = nan\ncount = 3\nenabled = true\nname = \"a\"\noffsets_m=[0,0,0]\ngains.kp=1\n",
                fsw::TableStatus::kOutOfRange, "rate_hz");
}

TEST(Table, StringLength) {
  expect_reject("rate_hz = 10\ncount = 3\nenabled = true\nname = \"toolongname\"\noffsets_m=[0,0,0]\ngains.kp=1\n",
                fsw::TableStatus::kOutOfRange, "name");
}

TEST(Table, CrossFieldRule) {
  expect_reject("rate_hz = 10\ncount = 3\nenabled = true\nname = \"a\"\noffsets_m=[0,0,0]\ngains.kp=1\nmin_rate_hz=20\n",
                fsw::TableStatus::kRuleFailed, "min_rate_below_rate");
}

TEST(Table, NewTableActivatesOnlyAtSafePoint) {
  CHECK(fsw::TableStatus::kOk ==
        t->load_string("rate_hz = 50\ncount = 1\nenabled = false\nname = \"b\"\noffsets_m=[0,0,0]\ngains.kp=1\n", "new.toml",
                       ev, "DEMO"));
  CHECK_TRUE(t->pending());
  DOUBLES_EQUAL(100.0, t->active().get_float("rate_hz"), 0);  // not yet
  const std::uint32_t old_crc = t->crc();
  CHECK_TRUE(t->activate());
  DOUBLES_EQUAL(50.0, t->active().get_float("rate_hz"), 0);
  CHECK_TRUE(old_crc != t->crc());
  CHECK_FALSE(t->activate());
}

TEST(Table, DumpReloadsToTheSameTableAndCrc) {
  const char* path = "/tmp/fsw_test_dump.toml";
  CHECK_TRUE(t->dump(path));
  fsw::Table t2(kSchema);
  CHECK(fsw::TableStatus::kOk == t2.load(path, ev, "DEMO"));
  CHECK_TRUE(t2.activate());
  CHECK_EQUAL(t->crc(), t2.crc());
  DOUBLES_EQUAL(1.5, t2.active().get_float("gains.kp"), 0);
  STRCMP_EQUAL("abc", t2.active().get_string("name"));
  std::remove(path);
}

TEST(Table, Crc32KnownVector) {
  // IEEE CRC-32 of "123456789" is 0xCBF43926.
  CHECK_EQUAL(0xCBF43926u, fsw::crc32("123456789", 9));
}

TEST(Table, CatalogAndMarkdown) {
  fsw::TableCatalog cat;
  CHECK_TRUE(cat.add(&kSchema));
  CHECK_TRUE(cat.add(&kSchema));
  CHECK_EQUAL(1u, cat.size());
  const char* path = "/tmp/fsw_test_tables.md";
  CHECK_TRUE(fsw::write_tables_markdown(cat, path));
  std::FILE* f = std::fopen(path, "r");
  char buf[8192] = {0};
  std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  STRCMP_CONTAINS("## demo (`tables/demo.toml`)", buf);
  STRCMP_CONTAINS("| `rate_hz` | float | Hz | 1 .. 500 | yes |", buf);
  STRCMP_CONTAINS("min_rate_below_rate", buf);
  std::remove(path);
}

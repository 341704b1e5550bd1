// table_text::set_key writes a key where a reader of the file would look for it, and the
// edited text loads into a sectioned schema (fsw/params.hpp, "A table in sections") with the
// value set.
#include <CppUTest/TestHarness.h>

#include <iterator>
#include <string>

#include "fsw/params.hpp"
#include "fsw/table.hpp"
#include "table_text.hpp"

namespace {

#define FSW_PARAM_KEY_pad(name) pad.name
#define TT_ROOT_PARAMS(F, I, B, S, A, E) \
  F(top, rate_hz, "Hz", 1, 100, 10, fsw::kTunable, "rate")
#define TT_PAD_PARAMS(F, I, B, S, A, E)                                 \
  F(pad, height_m, "m", 0.1, 2, 0.5, fsw::kTunable, "pad height")        \
  I(pad, legs, int, "", 3, 8, 4, fsw::kTunable, "legs")                   \
  A(pad, corners_m, double, "m", -5, 5, 0, 4, (0.0, 1.0), fsw::kTunable, "corners")

struct Root {
  FSW_SECTION_FIELDS(TT_ROOT_PARAMS)
};
struct Pad {
  FSW_SECTION_FIELDS(TT_PAD_PARAMS)
};
const fsw::ParamDesc kRows[] = {FSW_SECTION_DESCS(TT_ROOT_PARAMS) FSW_SECTION_DESCS(TT_PAD_PARAMS)};
const fsw::TableSchema kSchema = {"tt", "tt.toml", "table_text test", kRows, std::size(kRows), nullptr, 0,
                                  fsw::TableActivation::kAnyCycle};

bool load(const std::string& text, Root& root, Pad& pad) {
  fsw::Table table(kSchema);
  if (table.load_string(text.c_str(), "tt.toml(test)") != fsw::TableStatus::kOk || !table.activate()) return false;
  const fsw::TableImage& t = table.active();
  bool ok = true;
  FSW_SECTION_READ(TT_ROOT_PARAMS, root)
  FSW_SECTION_READ(TT_PAD_PARAMS, pad)
  return ok;
}

const char* kSectioned =
    "# a table\n"
    "rate_hz = 20.0  # Hz\n"
    "\n"
    "[pad]  # the pad\n"
    "height_m = 0.8\n";

}  // namespace

TEST_GROUP(TableText) {};

TEST(TableText, SectionedRowsGiveDottedKeysTheirDefaultsAndTheFileValues) {
  CHECK_EQUAL(4u, std::size(kRows));
  STRCMP_EQUAL("pad.height_m", kRows[1].key);
  Root root;
  Pad pad;
  DOUBLES_EQUAL(0.5, pad.height_m, 0);  // the declared default
  CHECK(load(kSectioned, root, pad));
  DOUBLES_EQUAL(20.0, root.rate_hz, 0);
  DOUBLES_EQUAL(0.8, pad.height_m, 0);
  CHECK_EQUAL(4, pad.legs);
}

TEST(TableText, ASectionKeyIsReplacedInsideItsSection) {
  std::string t = kSectioned;
  table_text::set_key(t, "pad.height_m", "1.2");
  CHECK(t.find("height_m = 1.2") != std::string::npos);
  CHECK(t.find("height_m = 0.8") == std::string::npos);
  Root root;
  Pad pad;
  CHECK(load(t, root, pad));
  DOUBLES_EQUAL(1.2, pad.height_m, 0);
}

TEST(TableText, AMissingSectionKeyIsAddedToItsSectionAndARootKeyBeforeTheFirstSection) {
  std::string t = kSectioned;
  table_text::set_key(t, "pad.legs", "6");
  table_text::set_key(t, "pad.corners_m", "[1.0, 2.0, 3.0]");
  table_text::set_key(t, "rate_hz", "50.0");
  CHECK(t.find("rate_hz = 50.0") < t.find("[pad]"));
  CHECK(t.find("legs = 6") > t.find("[pad]"));
  Root root;
  Pad pad;
  CHECK(load(t, root, pad));
  DOUBLES_EQUAL(50.0, root.rate_hz, 0);
  CHECK_EQUAL(6, pad.legs);
  CHECK_EQUAL(3, pad.corners_m_count);
  DOUBLES_EQUAL(3.0, pad.corners_m[2], 0);
}

TEST(TableText, AFileWithoutTheSectionGetsItOrADottedRootKey) {
  std::string with_other_section = "rate_hz = 20.0\n[other]\nx = 1\n";
  table_text::set_key(with_other_section, "pad.height_m", "0.3");
  CHECK(with_other_section.find("[pad]\nheight_m = 0.3") != std::string::npos);

  std::string flat = "rate_hz = 20.0\n";
  table_text::set_key(flat, "pad.height_m", "0.3");
  table_text::set_key(flat, "pad.height_m", "0.4");  // the dotted line is replaced, not repeated
  STRCMP_EQUAL("rate_hz = 20.0\npad.height_m = 0.4\n", flat.c_str());
  Root root;
  Pad pad;
  CHECK(load(flat, root, pad));
  DOUBLES_EQUAL(0.4, pad.height_m, 0);
}

TEST(TableText, AKeyThatOnlyStartsLikeAnotherIsNotTouched) {
  std::string t = "rate_hz_max = 5\nrate_hz = 20.0\n";
  table_text::set_key(t, "rate_hz", "30.0");
  STRCMP_EQUAL("rate_hz_max = 5\nrate_hz = 30.0\n", t.c_str());
}

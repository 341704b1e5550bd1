#include <CppUTest/TestHarness.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "field_rows.hpp"
#include "fsw/msg.hpp"

namespace {
struct TestCmd {
  fsw::CmdHeader hdr;
  std::uint8_t arg[4];
};
struct TestTlm {
  fsw::TlmHeader hdr;
  std::uint32_t counter;
  float value_m;
};
std::string slurp(const char* path) {
  std::string s;
  std::FILE* f = std::fopen(path, "rb");
  if (!f) return s;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  std::fclose(f);
  return s;
}
}  // namespace

TEST_GROUP(Msg){};

TEST(Msg, MessageIdsFollowCfsConvention) {
  CHECK_EQUAL(0x1810, fsw::make_cmd_mid(0x010));
  CHECK_EQUAL(0x0810, fsw::make_tlm_mid(0x010));
  CHECK_TRUE(fsw::mid_is_cmd(0x1810));
  CHECK_FALSE(fsw::mid_is_cmd(0x0810));
  CHECK_EQUAL(0x010, fsw::mid_apid(0x1810));
}

TEST(Msg, TelemetryPrimaryHeaderIsBigEndianCcsds) {
  TestTlm t;
  CHECK_TRUE(fsw::init_packet(&t, fsw::make_tlm_mid(0x021), sizeof t));
  const auto* b = reinterpret_cast<const std::uint8_t*>(&t);
  // Stream id 0x0821: version 0, type 0 (tlm), sec-hdr flag set, APID 0x021.
  CHECK_EQUAL(0x08, b[0]);
  CHECK_EQUAL(0x21, b[1]);
  // Sequence flags 0b11 (unsegmented), count 0.
  CHECK_EQUAL(0xC0, b[2]);
  CHECK_EQUAL(0x00, b[3]);
  // Length = total - 7 = 24 - 7 = 17.
  CHECK_EQUAL(sizeof(TestTlm), 24u);
  CHECK_EQUAL(0x00, b[4]);
  CHECK_EQUAL(17, b[5]);
  CHECK_EQUAL(sizeof t, fsw::get_total_length(&t));
  CHECK_EQUAL(0x0821, fsw::get_msg_id(&t));
}

TEST(Msg, CommandHeaderHasTypeBitFunctionCodeAndChecksum) {
  TestCmd c;
  fsw::init_cmd(c, fsw::make_cmd_mid(0x010), 5);
  const auto* b = reinterpret_cast<const std::uint8_t*>(&c);
  CHECK_EQUAL(0x18, b[0]);
  CHECK_EQUAL(0x10, b[1]);
  CHECK_EQUAL(5, fsw::get_function_code(&c));
  CHECK_EQUAL(5, b[6]);
  // Valid packet XORs to 0xFF ^ ... == 0.
  std::uint8_t x = 0xFF;
  for (std::size_t i = 0; i < sizeof c; ++i) x ^= b[i];
  CHECK_EQUAL(0, x);
  CHECK_TRUE(fsw::checksum_valid(&c, sizeof c));
}

TEST(Msg, CorruptedCommandFailsChecksum) {
  TestCmd c;
  fsw::init_cmd(c, fsw::make_cmd_mid(0x010), 2);
  c.arg[2] ^= 0x40;
  CHECK_FALSE(fsw::checksum_valid(&c, sizeof c));
  fsw::set_checksum(&c, sizeof c);
  CHECK_TRUE(fsw::checksum_valid(&c, sizeof c));
}

TEST(Msg, InitRejectsPacketsShorterThanTheirHeader) {
  std::uint8_t buf[32];
  CHECK_FALSE(fsw::init_packet(buf, fsw::make_tlm_mid(1), 15));
  CHECK_FALSE(fsw::init_packet(buf, fsw::make_cmd_mid(1), 7));
  CHECK_TRUE(fsw::init_packet(buf, fsw::make_cmd_mid(1), 8));
  CHECK_FALSE(fsw::init_packet(nullptr, fsw::make_cmd_mid(1), 8));
}

TEST(Msg, TimestampRoundTripsWithinSubsecondResolution) {
  TestTlm t;
  fsw::init_tlm(t, fsw::make_tlm_mid(3));
  const std::uint64_t times[] = {0, 1, 999999, 1000000, 1234567890, 4000000000ull * 1000000ull / 1000};
  for (std::uint64_t us : times) {
    fsw::set_timestamp_us(&t, us);
    const std::uint64_t back = fsw::get_timestamp_us(&t);
    const std::uint64_t diff = back > us ? back - us : us - back;
    CHECK_TRUE(diff <= 8);  // 1/65536 s = 15.26 us, truncation + rounding: under half a tick
  }
  fsw::set_timestamp_us(&t, 3500000);
  const auto* b = reinterpret_cast<const std::uint8_t*>(&t);
  CHECK_EQUAL(3, b[9]);       // seconds, big-endian
  CHECK_EQUAL(0x80, b[10]);   // 0.5 s = 0x8000 subseconds
  CHECK_EQUAL(0x00, b[11]);
}

TEST(Msg, SequenceCountIs14Bits) {
  TestTlm t;
  fsw::init_tlm(t, fsw::make_tlm_mid(3));
  fsw::set_sequence(&t, 0x3FFF);
  CHECK_EQUAL(0x3FFF, fsw::get_sequence(&t));
  fsw::set_sequence(&t, 0x4001);
  CHECK_EQUAL(1, fsw::get_sequence(&t));
}

TEST_GROUP(Dict) {
  fsw::MessageDictionary* dict;
  void setup() override { dict = new fsw::MessageDictionary(); }
  void teardown() override { delete dict; }
};

namespace {
const fsw::FieldDesc kTlmFields[] = {
    FSW_FIELD(TestTlm, counter, kU32, "", "a counter"),
    FSW_FIELD(TestTlm, value_m, kF32, "m", "a distance"),
};
fsw::MessageDesc tlm_desc() {
  fsw::MessageDesc d;
  d.name = "TEST.HK";
  d.mid = fsw::make_tlm_mid(0x7A);
  d.size = sizeof(TestTlm);
  d.description = "test telemetry";
  d.fields = kTlmFields;
  d.field_count = 2;
  return d;
}
}  // namespace

TEST(Dict, FieldMacroRecordsOffsetTypeAndUnit) {
  CHECK_EQUAL(16, kTlmFields[0].offset);
  CHECK_EQUAL(20, kTlmFields[1].offset);
  CHECK_EQUAL(1, kTlmFields[1].count);
  STRCMP_EQUAL("m", kTlmFields[1].unit);
}

TEST(Dict, AddFindAndRejectDuplicates) {
  CHECK(fsw::DictStatus::kOk == dict->add(tlm_desc()));
  CHECK(fsw::DictStatus::kOk == dict->add(tlm_desc()));  // identical re-add is harmless
  CHECK_EQUAL(1u, dict->size());
  fsw::MessageDesc other = tlm_desc();
  other.name = "TEST.OTHER";  // same mid, different name
  CHECK(fsw::DictStatus::kDuplicate == dict->add(other));
  const fsw::MessageDesc* f = dict->find(fsw::make_tlm_mid(0x7A));
  CHECK(f != nullptr);
  STRCMP_EQUAL("TEST.HK", f->name);
  CHECK(dict->find_by_name("TEST.HK") == f);
  CHECK(dict->find(fsw::make_tlm_mid(0x7B)) == nullptr);
}

TEST(Dict, CommandsAreKeyedByMidAndFunctionCode) {
  fsw::MessageDesc c;
  c.name = "TEST.NOOP";
  c.mid = fsw::make_cmd_mid(0x7A);
  c.kind = fsw::MsgKind::kCommand;
  c.size = 8;
  CHECK(fsw::DictStatus::kOk == dict->add(c));
  c.name = "TEST.RESET";
  c.function_code = 1;
  CHECK(fsw::DictStatus::kOk == dict->add(c));
  STRCMP_EQUAL("TEST.RESET", dict->find(c.mid, 1)->name);
  STRCMP_EQUAL("TEST.NOOP", dict->find(c.mid, 0)->name);
}

TEST(Dict, RejectsFieldsOutsideThePacketAndKindMismatch) {
  static const fsw::FieldDesc bad[] = {{"x", fsw::FieldType::kF64, 20, 1, "", "", false, 0, 0}};
  fsw::MessageDesc d = tlm_desc();
  d.fields = bad;
  d.field_count = 1;
  CHECK(fsw::DictStatus::kBadDesc == dict->add(d));  // 20 + 8 > 24
  fsw::MessageDesc k = tlm_desc();
  k.kind = fsw::MsgKind::kCommand;  // tlm mid declared as command
  CHECK(fsw::DictStatus::kBadDesc == dict->add(k));
}

TEST(Dict, WritesJsonAndMarkdown) {
  CHECK(fsw::DictStatus::kOk == dict->add(tlm_desc()));
  const char* json = "/tmp/fsw_test_dict.json";
  const char* md = "/tmp/fsw_test_dict.md";
  CHECK_TRUE(fsw::write_dictionary_json(*dict, json));
  CHECK_TRUE(fsw::write_dictionary_markdown(*dict, md));
  const std::string j = slurp(json);
  CHECK(j.find("\"name\": \"TEST.HK\"") != std::string::npos);
  CHECK(j.find("\"mid_hex\": \"0x087A\"") != std::string::npos);
  CHECK(j.find("\"name\": \"value_m\", \"type\": \"float32\", \"offset\": 20") != std::string::npos);
  const std::string m = slurp(md);
  CHECK(m.find("### TEST.HK (0x087A)") != std::string::npos);
  CHECK(m.find("| 20 | value_m | float32 | 1 | m |") != std::string::npos);
  std::remove(json);
  std::remove(md);
}

TEST(Dict, AddMessageWithAStaticFieldArrayRegistersEveryField) {
  // Passing the array itself: the compiler counts it (a pointer overload once took this
  // call and registered no fields at all).
  CHECK(fsw::DictStatus::kOk == fsw::add_message(*dict, "TEST.HK", fsw::make_tlm_mid(0x7A), fsw::MsgKind::kTelemetry,
                                                 0, sizeof(TestTlm), "test telemetry", kTlmFields));
  const fsw::MessageDesc* d = dict->find_by_name("TEST.HK");
  CHECK(d != nullptr);
  CHECK_EQUAL(2u, d->field_count);
  CHECK(d->fields == kTlmFields);
  CHECK(fsw::DictStatus::kOk == fsw::add_message(*dict, "TEST.NOOP", fsw::make_cmd_mid(0x7A), fsw::MsgKind::kCommand,
                                                 0, fsw::kCmdHeaderSize, "no-op"));
  CHECK_EQUAL(0u, dict->find_by_name("TEST.NOOP")->field_count);
}

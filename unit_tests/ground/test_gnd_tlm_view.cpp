// gnd tlm's printing: integers exact (64-bit counters, CRCs in hex), the compact view and
// its packet / field filters.
#include <CppUTest/TestHarness.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "field_rows.hpp"
#include "gnd_codec.hpp"
#include "gnd_tlm_view.hpp"

namespace {

struct CountersTlm {
  fsw::TlmHeader hdr;
  std::uint64_t uptime_us;
  std::uint32_t table_crc;
  std::int32_t offset;
  float ratio;
  std::uint16_t slots[6];
  std::uint16_t spare;
};

const fsw::FieldDesc kCounterFields[] = {
    FSW_FIELD(CountersTlm, uptime_us, kU64, "us", "uptime"),
    FSW_FIELD(CountersTlm, table_crc, kU32, "", "active table CRC"),
    FSW_FIELD(CountersTlm, offset, kI32, "", "signed offset"),
    FSW_FIELD(CountersTlm, ratio, kF32, "", "a ratio"),
    FSW_FIELD(CountersTlm, slots, kU16, "", "slot counts"),
};

fsw::MessageDesc counters_desc() {
  fsw::MessageDesc d;
  d.name = "TEST.HK";
  d.mid = 0x08F0;
  d.kind = fsw::MsgKind::kTelemetry;
  d.size = sizeof(CountersTlm);
  d.fields = kCounterFields;
  d.field_count = 5;
  return d;
}

std::vector<std::uint8_t> counters_packet() {
  CountersTlm t{};
  fsw::init_tlm(t, 0x08F0);
  t.uptime_us = 18446744073709551557ULL;  // a 64-bit value a double cannot hold exactly
  t.table_crc = 2040882940u;              // printed as 2.04088294e+09 through %.9g
  t.offset = -7;
  t.ratio = 0.25f;
  t.slots[0] = 3;
  t.slots[1] = 9;
  std::vector<std::uint8_t> p(sizeof t);
  std::memcpy(p.data(), &t, sizeof t);
  return p;
}

}  // namespace

TEST_GROUP(GndTlmView) {};

TEST(GndTlmView, IntegersPrintExactlyAndCrcsInHex) {
  const auto p = counters_packet();
  const auto v = gnd::decode_fields(counters_desc(), p.data(), p.size());
  STRCMP_EQUAL("18446744073709551557", gnd::format_value(v[0]).c_str());
  STRCMP_EQUAL("0x79a566fc", gnd::format_value(v[1]).c_str());
  STRCMP_EQUAL("-7", gnd::format_value(v[2]).c_str());
  STRCMP_EQUAL("0.25", gnd::format_value(v[3]).c_str());
  STRCMP_EQUAL("3", gnd::format_value(v[4]).c_str());
}

TEST(GndTlmView, FormatsFollowTheFieldNameAndType) {
  CHECK(gnd::ValueFormat::kHex == gnd::value_format("common.table_crc", fsw::FieldType::kU32));
  CHECK(gnd::ValueFormat::kHex == gnd::value_format("active_crc[3]", fsw::FieldType::kU32));
  CHECK(gnd::ValueFormat::kHex == gnd::value_format("event_mask", fsw::FieldType::kU8));
  CHECK(gnd::ValueFormat::kInteger == gnd::value_format("cmd_count", fsw::FieldType::kU16));
  CHECK(gnd::ValueFormat::kFloat == gnd::value_format("crc_ratio", fsw::FieldType::kF64));
  CHECK(gnd::ValueFormat::kText == gnd::value_format("label", fsw::FieldType::kChar));
}

TEST(GndTlmView, CompactViewGroupsArraysAndFoldsUnusedSlots) {
  const auto p = counters_packet();
  const auto v = gnd::decode_fields(counters_desc(), p.data(), p.size());
  const std::string text = gnd::render_packet(counters_desc(), v, 5, 12.5, gnd::TlmFilter(), false, 200);
  STRCMP_CONTAINS("TEST.HK (0x08F0) x5  t=12.500 s", text.c_str());
  STRCMP_CONTAINS("uptime_us=18446744073709551557 table_crc=0x79a566fc offset=-7 ratio=0.25", text.c_str());
  STRCMP_CONTAINS("slots=[3,9,0 x4]", text.c_str());
  // Two lines: the header and one line of fields at 200 columns.
  LONGS_EQUAL(2, static_cast<long>(std::count(text.begin(), text.end(), '\n')));
  const std::string narrow = gnd::render_packet(counters_desc(), v, 5, 12.5, gnd::TlmFilter(), false, 40);
  CHECK_TRUE(std::count(narrow.begin(), narrow.end(), '\n') >= 4);
  const std::string full = gnd::render_packet(counters_desc(), v, 5, 12.5, gnd::TlmFilter(), true, 200);
  STRCMP_CONTAINS("uptime_us                    18446744073709551557 us", full.c_str());
}

TEST(GndTlmView, FiltersSelectPacketsAndFields) {
  const auto p = counters_packet();
  const auto v = gnd::decode_fields(counters_desc(), p.data(), p.size());
  gnd::TlmFilter by_packet;
  by_packet.add_packet_pattern("ci.*");
  CHECK_FALSE(by_packet.packet_shown(counters_desc()));
  by_packet.add_packet_pattern("TEST.?K");
  CHECK_TRUE(by_packet.packet_shown(counters_desc()));

  gnd::TlmFilter by_field;
  by_field.add_field_pattern("*_crc");
  CHECK_TRUE(by_field.packet_shown(counters_desc()));
  const std::string text = gnd::render_packet(counters_desc(), v, 1, 0, by_field, false, 200);
  STRCMP_CONTAINS("table_crc=0x79a566fc", text.c_str());
  CHECK_TRUE(text.find("uptime_us") == std::string::npos);

  gnd::TlmFilter other;
  other.add_field_pattern("rej_*");
  CHECK_FALSE(other.packet_shown(counters_desc()));
  gnd::TlmFilter leaf;  // "cmd_count" finds "common.cmd_count"
  leaf.add_field_pattern("cmd_count");
  CHECK_TRUE(leaf.field_shown("CI.HK", "common.cmd_count"));
  CHECK_FALSE(leaf.field_shown("CI.HK", "common.cmd_error_count"));
}

TEST(GndTlmView, GlobMatchesCaseInsensitively) {
  CHECK_TRUE(gnd::glob_match("AUTONOMY.*", "autonomy.status"));
  CHECK_TRUE(gnd::glob_match("*.h?", "CI.HK"));
  CHECK_TRUE(gnd::glob_match("*a*b*", "xxaxxbxx"));
  CHECK_FALSE(gnd::glob_match("*a*b", "xxaxxbxx"));
  CHECK_FALSE(gnd::glob_match("CI.HK", "CI.HKX"));
  CHECK_TRUE(gnd::glob_match("", ""));
}

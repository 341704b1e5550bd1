// Every message the flight executable registers is described by its packet declaration
// (msg/<app>_msgs.hpp and the framework's headers, FSW_*_PACKET), and the dictionary rows match the struct's members: the
// offsets, sizes and types docs/icd.md and the ground tool read are the compiler's.
#include <CppUTest/TestHarness.h>

#include <cstring>
#include <memory>
#include <string>

#include "app_registry.hpp"
#include "fsw/executive.hpp"
#include "msg/heartbeat_msgs.hpp"

namespace {

struct Described {
  std::unique_ptr<fsw::MessageDictionary> dict = std::make_unique<fsw::MessageDictionary>();
  fsw::TableCatalog cat;
  Described() {
    fsw::AppRegistry registry;
    register_all_apps(registry);
    fsw::describe_all(registry, *dict, cat);
  }
};

}  // namespace

TEST_GROUP(MessageLayout){};

TEST(MessageLayout, EveryMessageComesFromItsDeclarationAndMatchesItsStruct) {
  Described d;
  CHECK_EQUAL(0u, d.dict->rejected_count());
  std::size_t messages = 0;
  for (std::size_t i = 0; i < d.dict->size(); ++i) {
    const fsw::MessageDesc& m = d.dict->at(i);
    ++messages;
    const std::string who = m.name;
    CHECK_TEXT(m.members != nullptr, (who + ": registered without its packet declaration").c_str());
    const char* why = fsw::layout_error(m.fields, m.field_count, m.members, m.member_count, m.size);
    CHECK_TEXT(why == nullptr, (who + ": " + (why ? why : "")).c_str());
    // The struct's first member is its header, the size of a command or telemetry header.
    const std::size_t hdr = m.kind == fsw::MsgKind::kCommand ? fsw::kCmdHeaderSize : fsw::kTlmHeaderSize;
    CHECK_EQUAL(hdr, m.members[0].size);
  }
  // The framework's 12, platform/linux's drivers' 3 and the ten apps' 53: a registry that lost
  // an app would pass the loop above vacuously.
  CHECK_EQUAL(68u, messages);
}

TEST(MessageLayout, HeartbeatRowsAreTheStructsOffsetsAndSizes) {
  Described d;
  const fsw::MessageDesc* hk = d.dict->find_by_name("HEARTBEAT.HK");
  CHECK(hk != nullptr);
  CHECK_EQUAL(sizeof(heartbeat::HkPacket), hk->size);
  CHECK_EQUAL(10, hk->field_count);  // three common rows + seven of its own; spare is not a field
  STRCMP_EQUAL("common.cmd_count", hk->fields[0].name);
  CHECK_EQUAL(offsetof(heartbeat::HkPacket, common.cmd_count), hk->fields[0].offset);
  STRCMP_EQUAL("cycles", hk->fields[3].name);
  CHECK_EQUAL(offsetof(heartbeat::HkPacket, cycles), hk->fields[3].offset);
  CHECK(fsw::FieldType::kU32 == hk->fields[3].type);
  const fsw::MessageDesc* beat = d.dict->find_by_name("HEARTBEAT.BEAT");
  CHECK(beat != nullptr);
  const fsw::FieldDesc& label = beat->fields[2];
  STRCMP_EQUAL("label", label.name);
  CHECK(fsw::FieldType::kChar == label.type);
  CHECK_EQUAL(heartbeat::kLabelMax, label.count);
  CHECK_EQUAL(offsetof(heartbeat::BeatPacket, label), label.offset);
}

// The check itself: each kind of drift is caught, and the dictionary refuses the message.
TEST(MessageLayout, ADriftedRowIsCaughtAndRefused) {
  using Decl = fsw::PacketDecl<heartbeat::HkPacket>;
  fsw::FieldDesc rows[Decl::kFieldCount];
  for (std::size_t i = 0; i < Decl::kFieldCount; ++i) rows[i] = Decl::kFields[i];
  auto error = [&]() {
    return fsw::layout_error(rows, Decl::kFieldCount, Decl::kMembers, Decl::kMemberCount, sizeof(heartbeat::HkPacket));
  };
  CHECK(error() == nullptr);

  rows[4].offset = static_cast<std::uint16_t>(rows[4].offset + 2);  // a row that moved
  CHECK(error() != nullptr);
  rows[4] = Decl::kFields[4];
  rows[4].type = fsw::FieldType::kU16;  // a row whose type no longer matches the member
  CHECK(error() != nullptr);
  rows[4] = Decl::kFields[4];
  rows[9].count = 2;  // a row that runs into the next member
  CHECK(error() != nullptr);
  rows[9] = Decl::kFields[9];
  // A struct that grew a member the rows do not describe.
  CHECK(fsw::layout_error(rows, Decl::kFieldCount - 1, Decl::kMembers, Decl::kMemberCount,
                          sizeof(heartbeat::HkPacket)) != nullptr);

  rows[4].offset = static_cast<std::uint16_t>(rows[4].offset + 4);
  auto dict = std::make_unique<fsw::MessageDictionary>();
  fsw::MessageDesc m{"TEST.HK", heartbeat::kHkMid, fsw::MsgKind::kTelemetry, 0, sizeof(heartbeat::HkPacket), "test",
                     rows, Decl::kFieldCount, Decl::kMembers, Decl::kMemberCount};
  CHECK(fsw::DictStatus::kBadDesc == dict->add(m));
  CHECK_EQUAL(1u, dict->rejected_count());
  rows[4] = Decl::kFields[4];
  CHECK(fsw::DictStatus::kOk == dict->add(m));
}

// NOOP and RESET_COUNTERS for every command id (from the base for the apps): one row each,
// named after the app, 8 bytes, with their declaration.
TEST(MessageLayout, EveryAppCommandIdHasTheCommonCommands) {
  Described d;
  std::size_t command_ids = 0;
  for (std::size_t i = 0; i < d.dict->size(); ++i) {
    const fsw::MessageDesc& m = d.dict->at(i);
    if (m.kind != fsw::MsgKind::kCommand || m.function_code != fsw::kFcNoop) continue;
    ++command_ids;
    const std::string noop = m.name;
    const std::string app = noop.substr(0, noop.find('.'));
    STRCMP_EQUAL((app + ".NOOP").c_str(), m.name);
    CHECK_EQUAL(fsw::kCmdHeaderSize, m.size);
    CHECK(m.members != nullptr);
    const fsw::MessageDesc* reset = d.dict->find(m.mid, fsw::kFcResetCounters);
    CHECK_TEXT(reset != nullptr, (app + ": no RESET_COUNTERS").c_str());
    STRCMP_EQUAL((app + ".RESET_COUNTERS").c_str(), reset->name);
    CHECK_EQUAL(fsw::kCmdHeaderSize, reset->size);
  }
  CHECK_EQUAL(12u, command_ids);  // every app of the registry, the drivers and the executive take commands
}

// Command tags in event text (fsw/command_ref.hpp), the app base's tagging of the events it
// raises while dispatching a command, and the datagram address parser (fsw/devices.hpp).
#include <CppUTest/TestHarness.h>

#include <cstring>
#include <vector>

#include "app_bus_rig.hpp"
#include "fsw/app.hpp"
#include "fsw/command_ref.hpp"
#include "fsw/devices.hpp"

namespace {

constexpr fsw::MsgId kMid = 0x18F1;

// Accepts fc 2 (8 bytes) unless its sequence count is odd, raising its own ERROR event then.
class TagApp final : public fsw::App {
 public:
  TagApp() : fsw::App("tag") {}
  fsw::Status init(fsw::AppContext&) override {
    set_command_mid(kMid);
    return fsw::Status::kOk;
  }
  void cycle(std::uint64_t) override { event(30, fsw::EventType::kError, "an error outside any command"); }

 protected:
  std::size_t command_length(std::uint8_t fc) const override { return fc == 2 ? fsw::kCmdHeaderSize : 0; }
  bool handle_command(std::uint8_t, const void* p, std::size_t) override {
    if ((fsw::get_sequence(p) & 1u) == 0) {
      event(31, fsw::EventType::kInfo, "done");
      return true;
    }
    event(32, fsw::EventType::kError, "refused: odd sequence");
    return false;
  }
};

std::vector<std::uint8_t> command(std::uint8_t fc, std::uint16_t seq) {
  std::vector<std::uint8_t> p(fsw::kCmdHeaderSize, 0);
  fsw::init_packet(p.data(), kMid, p.size());
  fsw::set_function_code(p.data(), fc);
  fsw::set_sequence(p.data(), seq);
  fsw::set_checksum(p.data(), p.size());
  return p;
}

}  // namespace

TEST_GROUP(CommandRef) {};

TEST(CommandRef, FormatsAndParsesBack) {
  const fsw::CommandRef r{0x1880, 127, 0x3FFF};
  char text[fsw::kCommandRefTextMax + 1];
  const std::size_t n = fsw::format_command_ref(r, text, sizeof text);
  STRCMP_EQUAL("[0x1880 fc 127 seq 16383] ", text);
  CHECK_EQUAL(std::strlen(text), n);
  CHECK_TRUE(n <= fsw::kCommandRefTextMax);
  fsw::CommandRef back;
  CHECK_TRUE(fsw::parse_command_ref(text, back));
  CHECK_TRUE(back == r);
  CHECK_EQUAL(0u, fsw::format_command_ref(r, text, 10));  // too small: nothing, not half a tag
  STRCMP_EQUAL("", text);
}

TEST(CommandRef, TextWithoutAWellFormedTagIsNotAVerdict) {
  fsw::CommandRef r;
  CHECK_FALSE(fsw::parse_command_ref("uplink queue overflowed: kernel dropped 3 datagram(s)", r));
  CHECK_FALSE(fsw::parse_command_ref("", r));
  CHECK_FALSE(fsw::parse_command_ref(nullptr, r));
  CHECK_FALSE(fsw::parse_command_ref("[0x1880 fc 0 seq 16384] too big", r));
  CHECK_FALSE(fsw::parse_command_ref("[0x1880 fc 256 seq 1] fc too big", r));
  CHECK_FALSE(fsw::parse_command_ref("[0x1880 fc 0 seq 1 unterminated", r));
  CHECK_FALSE(fsw::parse_command_ref("x[0x1880 fc 0 seq 1] not at the start", r));
}

TEST_GROUP_BASE(AppCommandTags, test_support::AppBusRig) {
  void setup() override { open_bus(); }
  void teardown() override { close_bus(); }
};

TEST(AppCommandTags, RejectionsDuringDispatchNameTheCommandAndOtherEventsDoNot) {
  TagApp app;
  app.attach(ctx);
  CHECK(fsw::Status::kOk == app.init(ctx));
  // The app's own refusal, and the base's checks (unknown fc), carry the command's tag.
  std::vector<std::uint8_t> odd = command(2, 77);
  CHECK_FALSE(app.dispatch_command(odd.data(), odd.size()));
  std::vector<std::uint8_t> bad_fc = command(9, 78);
  CHECK_FALSE(app.dispatch_command(bad_fc.data(), bad_fc.size()));
  std::vector<std::uint8_t> even = command(2, 80);
  CHECK_TRUE(app.dispatch_command(even.data(), even.size()));
  app.cycle(0);
  CHECK_EQUAL(4u, cap.count());
  fsw::CommandRef r;
  CHECK_TRUE(fsw::parse_command_ref(cap.at(0).text, r));
  CHECK_TRUE(r == (fsw::CommandRef{kMid, 2, 77}));
  CHECK_TRUE(std::strstr(cap.at(0).text, "refused: odd sequence") != nullptr);
  CHECK_TRUE(fsw::parse_command_ref(cap.at(1).text, r));
  CHECK_TRUE(r == (fsw::CommandRef{kMid, 9, 78}));
  STRCMP_EQUAL("done", cap.at(2).text);  // INFO events keep their text
  STRCMP_EQUAL("an error outside any command", cap.at(3).text);
  CHECK_EQUAL(2, app.cmd_error_count());
  CHECK_EQUAL(1, app.cmd_count());
}

TEST_GROUP(DatagramAddress) {};

TEST(DatagramAddress, DottedQuadOnly) {
  fsw::dev::DatagramAddress a;
  CHECK_TRUE(fsw::dev::parse_ipv4("127.0.0.1", 1234, a));
  CHECK_EQUAL(0x7F000001u, a.ipv4);
  CHECK_EQUAL(1234, a.port);
  CHECK_TRUE(fsw::dev::parse_ipv4("255.255.255.255", 1, a));
  CHECK_EQUAL(0xFFFFFFFFu, a.ipv4);
  CHECK_TRUE(fsw::dev::parse_ipv4("0.0.0.0", 0, a));
  CHECK_EQUAL(0u, a.ipv4);
  const fsw::dev::DatagramAddress kept = a;
  for (const char* bad : {"", "1.2.3", "1.2.3.4.5", "256.0.0.1", "1.2.3.4 ", " 1.2.3.4", "1..2.3", "01.2.3.4",
                          "1.2.3.-4", "1.2.3.1000", "localhost", "1.2.3.4x"}) {
    CHECK_FALSE(fsw::dev::parse_ipv4(bad, 9, a));
    CHECK_TRUE(a == kept);
  }
  CHECK_FALSE(fsw::dev::parse_ipv4(nullptr, 9, a));
}

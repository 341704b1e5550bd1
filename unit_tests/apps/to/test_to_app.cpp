// to app over loopback UDP: default routes (HK and events), per-id rate limits, and a
// Wireshark/tshark decode of the datagrams it actually sent.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fsw/clock.hpp>
#include <fsw/event.hpp>
#include <fsw/sb.hpp>
#include <fsw/table.hpp>
#include <plat/udp_socket.hpp>

#include "fake_datagram_port.hpp"
#include "to_app.hpp"
#include "wait_until.hpp"

namespace {

constexpr fsw::MsgId kFakeHkMid = 0x08E0;
constexpr fsw::MsgId kFakeFastMid = 0x08E1;

struct FakeHk {
  fsw::TlmHeader hdr;
  std::uint32_t value;
  std::uint32_t spare;
};

struct Rig {
  fsw::LockstepClock clock{1000};
  std::unique_ptr<fsw::SoftwareBus> sb{new fsw::SoftwareBus()};
  std::unique_ptr<fsw::EventService> events;
  std::unique_ptr<fsw::MessageDictionary> dict{new fsw::MessageDictionary()};
  fsw::AppContext ctx;
  // The app's table registers here as under the executive (scope closed in the constructor).
  fsw::TableRegistry tables;
  std::unique_ptr<fsw::TableRegistrationScope> scope{new fsw::TableRegistrationScope(tables, "to")};
  to::ToApp app;
  fsw::EventCapture capture;
  plat::UdpSocket ground;
  plat::UdpDatagramPort link;  // the real downlink, as platform/linux wires it
  std::string table;

  explicit Rig(fsw::dev::DatagramPort* downlink = nullptr) {
    fsw::EventConfig ec;
    scope.reset();
    ec.console = false;
    events.reset(new fsw::EventService(sb.get(), &clock, ec));
    events->add_sink(&capture);
    ctx.sb = sb.get();
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.dict = dict.get();
    ctx.devices.telemetry_downlink = downlink != nullptr ? downlink : &link;
    fsw::EventService::describe(*dict);
    app.register_messages(*dict);
    fsw::MessageDesc d;
    d.name = "FAKE.HK";
    d.mid = kFakeHkMid;
    d.kind = fsw::MsgKind::kTelemetry;
    d.size = sizeof(FakeHk);
    dict->add(d);
    d.name = "FAKE.FAST";
    d.mid = kFakeFastMid;
    dict->add(d);
    CHECK_TRUE(ground.open(plat::Endpoint::loopback(0), false) == plat::NetStatus::kOk);
    table = "ground_address = \"127.0.0.1\"\nground_port = " + std::to_string(ground.local_port()) +
            "\nhk_max_rate_hz = 1.0\nroute_mids = [0x0801, 0x08E1]\nroute_max_rate_hz = [0.0, 10.0]\n";
    app.use_table_text(table.c_str());
    app.attach(ctx);
    CHECK_EQUAL(static_cast<int>(fsw::Status::kOk), static_cast<int>(app.init(ctx)));
  }
  void publish(fsw::MsgId mid, std::uint32_t value) {
    FakeHk p{};
    fsw::init_tlm(p, mid);
    fsw::set_timestamp_us(&p, clock.now_us());
    p.value = value;
    CHECK_TRUE(sb->publish(&p, sizeof p) == fsw::SbStatus::kOk);
  }
  void step_ms(std::uint64_t ms) {
    clock.advance_to(clock.now_us() + ms * 1000);
    app.cycle(clock.now_us());
  }
  std::vector<std::vector<std::uint8_t>> received() {
    std::vector<std::vector<std::uint8_t>> out;
    std::uint8_t buf[2048];
    std::size_t len = 0;
    // Everything TO sent, however late a loaded machine's loopback delivers it (bounded).
    (void)test_support::wait_until([&] {
      while (out.size() < 10000 && ground.recv_from(buf, sizeof buf, len, nullptr) == plat::NetStatus::kOk) {
        out.emplace_back(buf, buf + len);
      }
      return ground.counters().rx_datagrams >= app.datagrams_sent();
    });
    return out;
  }
};

std::size_t count_mid(const std::vector<std::vector<std::uint8_t>>& pkts, fsw::MsgId mid) {
  std::size_t n = 0;
  for (const auto& p : pkts) n += fsw::get_msg_id(p.data()) == mid ? 1 : 0;
  return n;
}

std::uint16_t ip_checksum(const std::uint8_t* p, std::size_t n) {
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i + 1 < n; i += 2) sum += static_cast<std::uint32_t>((p[i] << 8) | p[i + 1]);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  return static_cast<std::uint16_t>(~sum);
}

// pcap (LINKTYPE_RAW: IPv4 packets) of UDP datagrams 127.0.0.1:40000 -> 127.0.0.1:1235.
bool write_pcap(const std::string& path, const std::vector<std::vector<std::uint8_t>>& pkts) {
  std::ofstream f(path, std::ios::binary);
  const std::uint32_t gh[6] = {0xa1b2c3d4u, 0x00040002u, 0, 0, 65535, 101};
  f.write(reinterpret_cast<const char*>(gh), sizeof gh);
  std::uint32_t t = 1;
  for (const auto& p : pkts) {
    std::vector<std::uint8_t> ip(28 + p.size(), 0);
    const std::size_t total = ip.size();
    ip[0] = 0x45;
    ip[2] = static_cast<std::uint8_t>(total >> 8);
    ip[3] = static_cast<std::uint8_t>(total);
    ip[8] = 64;
    ip[9] = 17;  // UDP
    ip[12] = 127; ip[15] = 1;
    ip[16] = 127; ip[19] = 1;
    const std::uint16_t cs = ip_checksum(ip.data(), 20);
    ip[10] = static_cast<std::uint8_t>(cs >> 8);
    ip[11] = static_cast<std::uint8_t>(cs);
    const std::size_t ulen = 8 + p.size();
    ip[20] = 40000 >> 8; ip[21] = 40000 & 0xFF;
    ip[22] = 1235 >> 8; ip[23] = 1235 & 0xFF;
    ip[24] = static_cast<std::uint8_t>(ulen >> 8);
    ip[25] = static_cast<std::uint8_t>(ulen);
    std::memcpy(ip.data() + 28, p.data(), p.size());
    const std::uint32_t rh[4] = {t++, 0, static_cast<std::uint32_t>(total), static_cast<std::uint32_t>(total)};
    f.write(reinterpret_cast<const char*>(rh), sizeof rh);
    f.write(reinterpret_cast<const char*>(ip.data()), static_cast<std::streamsize>(total));
  }
  return static_cast<bool>(f);
}

std::string run_shell(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr && out.size() < 100000) out += buf;
  ::pclose(p);
  return out;
}

}  // namespace

TEST_GROUP(ToApp) {};

TEST(ToApp, HousekeepingRoutedByDefaultAtItsRateLimit) {
  Rig rig;
  // 10 HK packets in 0.5 s at a 1 Hz limit: one goes down; after 1 s the next one does.
  for (int i = 0; i < 10; ++i) {
    rig.publish(kFakeHkMid, static_cast<std::uint32_t>(i));
    rig.step_ms(50);
  }
  rig.step_ms(600);
  rig.publish(kFakeHkMid, 99);
  rig.step_ms(20);
  const auto pkts = rig.received();
  CHECK_EQUAL(2u, count_mid(pkts, kFakeHkMid));
  CHECK_TRUE(count_mid(pkts, to::kToHkMid) >= 1);  // TO's own HK: *.HK is routed by default
  CHECK_TRUE(rig.app.last_hk().route_count >= 4);
}

TEST(ToApp, TableRouteRateLimitAndEventsUnlimited) {
  Rig rig;
  // FAKE.FAST at 10 Hz max, published at 50 Hz for 1 s: 10 pass.
  for (int i = 0; i < 50; ++i) {
    rig.publish(kFakeFastMid, static_cast<std::uint32_t>(i));
    rig.step_ms(20);
  }
  for (int i = 0; i < 5; ++i) rig.events->send("TEST", static_cast<std::uint16_t>(100 + i), fsw::EventType::kInfo, "event %d", i);
  rig.step_ms(20);
  const auto pkts = rig.received();
  CHECK_EQUAL(10u, count_mid(pkts, kFakeFastMid));
  CHECK_TRUE(count_mid(pkts, fsw::kEventMid) >= 5);
}

TEST(ToApp, UnroutedPacketsStayOnBoard) {
  Rig rig;
  FakeHk p{};
  fsw::init_tlm(p, 0x08E5);
  rig.sb->publish(&p, sizeof p);  // nobody routes it: TO is not even subscribed
  rig.step_ms(20);
  CHECK_EQUAL(0u, count_mid(rig.received(), 0x08E5));
}

TEST(ToApp, TsharkDecodesOurTelemetryAsCcsds) {
  if (run_shell("command -v tshark").empty()) {
    UT_PRINT("tshark not installed: decode check skipped");
    return;
  }
  Rig rig;
  rig.publish(kFakeHkMid, 7);
  rig.events->send("TEST", 100, fsw::EventType::kInfo, "hello ground");
  rig.step_ms(20);
  const auto pkts = rig.received();
  CHECK_TRUE(pkts.size() >= 3);
  char tmpl[] = "/tmp/to_pcap_XXXXXX";
  CHECK_TRUE(::mkdtemp(tmpl) != nullptr);
  const std::string pcap = std::string(tmpl) + "/to.pcap";
  CHECK_TRUE(write_pcap(pcap, pkts));
  const std::string out = run_shell("tshark -r " + pcap +
                              " -d udp.port==1235,ccsds -T fields -e ccsds.apid -e ccsds.type -e ccsds.length 2>/dev/null");
  if (std::getenv("TO_KEEP_PCAP") == nullptr) {
    std::remove(pcap.c_str());
    ::rmdir(tmpl);
  } else {
    UT_PRINT(pcap.c_str());
  }
  // One line per datagram: APID, packet type 0 (telemetry), data length = bytes - 7.
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t nl = out.find('\n'); nl != std::string::npos; start = nl + 1, nl = out.find('\n', start)) {
    lines.push_back(out.substr(start, nl - start));
  }
  CHECK_EQUAL(pkts.size(), lines.size());
  for (std::size_t i = 0; i < pkts.size(); ++i) {
    const std::string expect = std::to_string(fsw::mid_apid(fsw::get_msg_id(pkts[i].data()))) + "\t0\t" +
                               std::to_string(pkts[i].size() - 7);
    STRCMP_EQUAL(expect.c_str(), lines[i].c_str());
  }
}

namespace {
std::string write_temp_table(const std::string& text) {
  char path[] = "/tmp/to_table_XXXXXX.toml";
  const int fd = ::mkstemps(path, 5);
  if (fd < 0) return "";
  std::FILE* f = ::fdopen(fd, "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}
}  // namespace

// A ground-activated table (EXEC.TABLE_LOAD + TABLE_ACTIVATE do stage + request_activate) is
// taken at the start of to's next cycle; one the running app cannot apply is refused whole.
TEST(ToApp, GroundTableIsTakenAtTheCycleStartAndOneItCannotApplyIsRefused) {
  Rig rig;
  CHECK_EQUAL(1u, rig.tables.size());
  fsw::Table* t = rig.tables.table_at(0);
  const std::uint32_t crc0 = t->crc();
  // FAKE.FAST unlimited instead of 10 Hz; FAKE.HK no longer routed by the table.
  const std::string port = std::to_string(rig.ground.local_port());
  const std::string good = write_temp_table("ground_address = \"127.0.0.1\"\nground_port = " + port +
                                            "\ndownlink_all_hk = false\nroute_mids = [0x08E1]\nroute_max_rate_hz = [0.0]\n");
  CHECK(t->stage(good.c_str()) == fsw::TableStatus::kOk);
  CHECK_TRUE(t->request_activate());
  rig.step_ms(20);
  CHECK(t->crc() != crc0);
  CHECK_TRUE(rig.capture.contains("table activated"));
  (void)rig.received();
  for (int i = 0; i < 5; ++i) rig.publish(kFakeFastMid, static_cast<std::uint32_t>(i));
  FakeHk hk{};
  fsw::init_tlm(hk, kFakeHkMid);
  // FAKE.HK's route is gone and TO unsubscribed it: nobody listens any more.
  CHECK(fsw::SbStatus::kNoRoute == rig.sb->publish(&hk, sizeof hk));
  rig.step_ms(20);
  const auto pkts = rig.received();
  CHECK_EQUAL(5u, count_mid(pkts, kFakeFastMid));  // no rate limit any more
  CHECK_EQUAL(0u, count_mid(pkts, kFakeHkMid));

  // pipe_depth is sized at start-up: a table changing it is refused and the active one stays.
  const std::uint32_t crc1 = t->crc();
  const std::string bad = write_temp_table("ground_address = \"127.0.0.1\"\nground_port = " + port +
                                           "\npipe_depth = 16\n");
  CHECK(t->stage(bad.c_str()) == fsw::TableStatus::kOk);  // valid as a table...
  CHECK_TRUE(t->request_activate());
  rig.step_ms(20);
  CHECK_EQUAL(crc1, t->crc());  // ...but not applicable while running
  CHECK_TRUE(rig.capture.contains("ground table refused: pipe_depth"));
  CHECK_FALSE(t->pending());
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

// to reaches the network only through its downlink device: every admitted packet is one
// datagram to the table's ground address, and a send the device refuses is counted.
TEST(ToApp, PacketsGoThroughTheDownlinkDeviceToTheGroundAddress) {
  test_support::FakeDatagramPort fake;
  Rig rig(&fake);
  CHECK_TRUE(fake.is_open());
  CHECK_EQUAL(0, fake.requested().port);  // any free source port
  rig.step_ms(20);
  fake.sent_datagrams.clear();
  rig.publish(kFakeFastMid, 7);
  rig.step_ms(200);
  std::size_t fast = 0;
  for (const auto& d : fake.sent_datagrams) {
    CHECK_EQUAL(0x7F000001u, d.to.ipv4);
    CHECK_EQUAL(rig.ground.local_port(), d.to.port);
    if (fsw::get_msg_id(d.bytes.data()) == kFakeFastMid) ++fast;
  }
  CHECK_EQUAL(1u, fast);
  const std::uint32_t errors_before = rig.app.last_hk().send_errors;
  fake.refuse_send = true;
  rig.publish(kFakeFastMid, 8);
  rig.step_ms(200);
  rig.step_ms(1000);  // housekeeping
  CHECK_TRUE(rig.app.last_hk().send_errors > errors_before);
}

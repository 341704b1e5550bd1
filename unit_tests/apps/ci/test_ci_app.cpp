// ci app over real loopback UDP: signed commands reach the bus, malformed ones never do,
// housekeeping counts every reason, and a flood of 100,000 malformed datagrams does not
// stop valid commands.
#include <CppUTest/TestHarness.h>

#include <fstream>
#include <algorithm>
#include <atomic>
#include <memory>
#include <random>
#include <thread>

#include <fsw/clock.hpp>
#include <fsw/event.hpp>
#include <fsw/sb.hpp>
#include <fsw/table.hpp>
#include <plat/udp_socket.hpp>

#include "ci_app.hpp"
#include "fake_datagram_port.hpp"
#include "fsw/command_ref.hpp"
#include "test_helpers.hpp"
#include "wait_until.hpp"

namespace {

constexpr fsw::MsgId kTestMid = 0x18F0;  // a stand-in app command: fc 2 with 4 argument bytes
constexpr std::size_t kTestCmdBytes = 12;

struct Rig {
  std::string dir = ci_test::make_temp_dir();
  fsw::LockstepClock clock{1000};
  std::unique_ptr<fsw::SoftwareBus> sb{new fsw::SoftwareBus()};
  std::unique_ptr<fsw::EventService> events;
  std::unique_ptr<fsw::MessageDictionary> dict{new fsw::MessageDictionary()};
  fsw::EventCapture capture;
  fsw::AppContext ctx;
  // The app's table registers here as under the executive (scope closed in the constructor).
  fsw::TableRegistry tables;
  plat::UdpDatagramPort link;  // the real loopback uplink, as platform/linux wires it
  std::unique_ptr<fsw::TableRegistrationScope> scope{new fsw::TableRegistrationScope(tables, "ci")};
  ci::CiApp app;
  std::string table;
  fsw::PipeId target = fsw::kInvalidPipe;
  plat::UdpSocket tx;
  ci::KeyRing keys;

  explicit Rig(bool allow_unauth = false) {
    scope.reset();
    fsw::EventConfig ec;
    ec.console = false;
    events.reset(new fsw::EventService(sb.get(), &clock, ec));
    events->add_sink(&capture);
    ctx.sb = sb.get();
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.dict = dict.get();
    ctx.devices.command_uplink = &link;
    app.register_messages(*dict);
    fsw::MessageDesc d;
    d.name = "TEST.DO";
    d.mid = kTestMid;
    d.kind = fsw::MsgKind::kCommand;
    d.function_code = 2;
    d.size = kTestCmdBytes;
    dict->add(d);
    table = sim_table("max_packets_per_cycle = 512\nallow_unauthenticated = " +
                      std::string(allow_unauth ? "true" : "false") + "\n");
    app.use_table_text(table.c_str());
    app.attach(ctx);
  }
  ~Rig() { ci_test::remove_tree(dir); }

  // A sim-mode ci table on an ephemeral loopback port with this rig's key and counter files,
  // plus the test's own keys.
  std::string sim_table(const std::string& extra_keys) const {
    return "mode = \"sim\"\nbind_address = \"127.0.0.1\"\nport = 0\ncreate_dev_key = true\n" + extra_keys +
           "key_file = \"" + dir + "/dev.key\"\ncounter_file = \"" + dir + "/ctr\"\n";
  }

  void start() {
    CHECK_EQUAL(static_cast<int>(fsw::Status::kOk), static_cast<int>(app.init(ctx)));
    CHECK_TRUE(app.bound_port() != 0);
    CHECK_TRUE(sb->create_pipe("TARGET", 64, target) == fsw::SbStatus::kOk);
    CHECK_TRUE(sb->subscribe(target, kTestMid, 64) == fsw::SbStatus::kOk);
    CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kOk),
                static_cast<int>(ci::load_key_file(dir + "/dev.key", keys, nullptr)));
    CHECK_TRUE(tx.open(plat::Endpoint::loopback(0), false) == plat::NetStatus::kOk);
  }
  std::uint32_t sent = 0;  // datagrams send() put on the wire
  void send(const std::vector<std::uint8_t>& p) {
    CHECK_TRUE(tx.send_to(plat::Endpoint::loopback(app.bound_port()), p.data(), p.size()) == plat::NetStatus::kOk);
    ++sent;
  }
  std::uint32_t seen() const { return app.ingest_counters().accepted + app.ingest_counters().rejected; }
  void step(int cycles = 1) {
    for (int i = 0; i < cycles; ++i) {
      clock.advance_to(clock.now_us() + 20000);
      app.cycle(clock.now_us());
      // A datagram sent but not yet seen is still on its way through the kernel (loopback
      // delivery is deferred to ksoftirqd on a loaded machine): run the same cycle again
      // until it is in, bounded, rather than assume it arrived with the first one.
      (void)test_support::wait_until([&] {
        if (seen() >= sent) return true;
        app.cycle(clock.now_us());
        return seen() >= sent;
      });
    }
  }
  std::size_t drain_target(std::vector<std::uint8_t>* last = nullptr) {
    std::size_t n = 0;
    std::uint8_t buf[fsw::kMaxPacketSize];
    std::size_t len = 0;
    while (n < 100000 && sb->receive(target, buf, sizeof buf, len, 0) == fsw::SbStatus::kOk) {
      ++n;
      if (last != nullptr) last->assign(buf, buf + len);
    }
    return n;
  }
  std::vector<std::uint8_t> good(std::uint64_t counter) {
    return ci_test::signed_cmd(ci_test::plain_cmd(kTestMid, 2, 4, 0x11), *keys.at(0), counter);
  }
};

}  // namespace

TEST_GROUP(CiApp) {};

TEST(CiApp, SignedCommandReachesTheBusWithoutTrailer) {
  Rig rig;
  rig.start();
  rig.send(rig.good(1));
  rig.step();
  std::vector<std::uint8_t> got;
  CHECK_EQUAL(1u, rig.drain_target(&got));
  CHECK_EQUAL(kTestCmdBytes, got.size());
  CHECK_EQUAL(2, got[6]);
  CHECK_EQUAL(0x11, got[11]);
  CHECK_EQUAL(1u, rig.app.ingest_counters().accepted);
}

TEST(CiApp, OwnNoopThroughTheUplinkCountsAndHousekeepingShowsReasons) {
  Rig rig;
  rig.start();
  rig.send(ci_test::signed_cmd(ci_test::plain_cmd(ci::kCiCmdMid, ci::kFcNoop, 0), *rig.keys.at(0), 5));
  rig.send(ci_test::plain_cmd(kTestMid, 2, 4));                        // unsigned: flight rule
  rig.send(ci_test::signed_cmd(ci_test::plain_cmd(kTestMid, 2, 4), ci_test::test_key(1, 9), 6));  // wrong key bytes
  rig.send(rig.good(5));                                               // replay of counter 5
  rig.step();  // ingest: noop published to CI's own pipe
  rig.step();  // CI processes its noop; HK is due again only after hk_period_us
  CHECK_EQUAL(1u, rig.app.cmd_count());
  CHECK_EQUAL(0u, rig.drain_target());
  rig.clock.advance_to(rig.clock.now_us() + 2000000);
  rig.step();
  const ci::CiHkPkt& hk = rig.app.last_hk();
  CHECK_EQUAL(4u, hk.packets_received);
  CHECK_EQUAL(1u, hk.commands_accepted);
  CHECK_EQUAL(3u, hk.commands_rejected);
  CHECK_EQUAL(1u, hk.rej_not_authenticated);
  CHECK_EQUAL(1u, hk.rej_bad_mac);
  CHECK_EQUAL(1u, hk.rej_replay);
  CHECK_EQUAL(5u, hk.last_auth_counter);
  CHECK_EQUAL(1, hk.auth_required);
  CHECK_EQUAL(1u, hk.common.cmd_count);
  CHECK_TRUE(rig.capture.contains("command not authenticated"));
  CHECK_TRUE(rig.capture.contains("authentication code wrong"));
  CHECK_TRUE(rig.capture.contains("replayed"));
}

TEST(CiApp, ReplayAfterAppRestartIsRejected) {
  std::vector<std::uint8_t> cmd;
  std::string dir;
  {
    Rig rig;
    rig.start();
    cmd = rig.good(777);
    rig.send(cmd);
    rig.step();
    CHECK_EQUAL(1u, rig.drain_target());
    rig.app.shutdown();
    // Keep the key and counter for the "restarted" instance.
    dir = ci_test::make_temp_dir();
    CHECK_EQUAL(0, std::system(("cp " + rig.dir + "/dev.key " + rig.dir + "/ctr " + dir + "/").c_str()));
  }
  Rig again;
  CHECK_EQUAL(0, std::system(("cp -p " + dir + "/dev.key " + dir + "/ctr " + again.dir + "/").c_str()));
  again.start();
  again.send(cmd);
  again.step();
  CHECK_EQUAL(0u, again.drain_target());
  CHECK_EQUAL(1u, again.app.ingest_counters().by_reason[static_cast<std::size_t>(ci::Reject::kReplay)]);
  again.send(again.good(778));
  again.step();
  CHECK_EQUAL(1u, again.drain_target());
  ci_test::remove_tree(dir);
}

TEST(CiApp, BenchTableAcceptsPlainCfsCommand) {
  Rig rig(true);
  rig.start();
  rig.send(ci_test::plain_cmd(kTestMid, 2, 4));
  rig.step();
  CHECK_EQUAL(1u, rig.drain_target());
  CHECK_TRUE(rig.capture.contains("BENCH"));
}

TEST(CiApp, FlightTableWithBenchSwitchIsRefused) {
  Rig rig;
  rig.table = "mode = \"flight\"\nallow_unauthenticated = true\nport = 0\n";
  rig.app.use_table_text(rig.table.c_str());
  CHECK_EQUAL(static_cast<int>(fsw::Status::kError), static_cast<int>(rig.app.init(rig.ctx)));
  const fsw::EventRecord* ev = rig.capture.last();
  CHECK_TRUE(ev != nullptr);
  STRCMP_CONTAINS("allow_unauthenticated", ev->text);
}

TEST(CiApp, FlightTableRefusesDevKeyCreation) {
  Rig rig;
  rig.table = "mode = \"flight\"\ncreate_dev_key = true\nport = 0\n";
  rig.app.use_table_text(rig.table.c_str());
  CHECK_EQUAL(static_cast<int>(fsw::Status::kError), static_cast<int>(rig.app.init(rig.ctx)));
}

TEST(CiApp, RejectionEventsAreRateLimited) {
  Rig rig;
  rig.start();
  rig.capture.clear();
  for (int i = 0; i < 50; ++i) rig.send(ci_test::plain_cmd(kTestMid, 2, 4));
  rig.step();
  CHECK_EQUAL(50u, rig.app.ingest_counters().by_reason[static_cast<std::size_t>(ci::Reject::kNotAuthenticated)]);
  const std::size_t evs = rig.capture.count_id(ci::kEvtRejectBase + static_cast<std::uint16_t>(ci::Reject::kNotAuthenticated));
  CHECK_TRUE(evs >= 1);
  CHECK_TRUE(evs <= 8);  // the event service's burst per window
}

TEST(CiApp, FloodOfMalformedPacketsDoesNotStopValidCommands) {
  Rig rig;
  rig.start();
  std::mt19937 rng(1234);
  const std::uint16_t port = rig.app.bound_port();
  constexpr int kMalformed = 100000;
  constexpr int kEvery = 1000;  // one valid command per 1000 malformed
  std::vector<std::vector<std::uint8_t>> valid;
  for (int i = 0; i < kMalformed / kEvery; ++i) valid.push_back(rig.good(100 + static_cast<std::uint64_t>(i)));
  auto bad_template = rig.good(1);  // replayed/tampered variants of a real command
  std::atomic<bool> done{false};
  std::atomic<int> send_failures{0};
  std::atomic<int> consumed{0};
  std::atomic<bool> abort{false};
  std::thread flooder([&]() {
    plat::UdpSocket s;
    if (s.open(plat::Endpoint::loopback(0), false) != plat::NetStatus::kOk) return;
    std::vector<std::uint8_t> junk(64);
    for (int i = 0; i < kMalformed; ++i) {
      const std::size_t n = 1 + rng() % 60;
      for (std::size_t k = 0; k < n; ++k) junk[k] = static_cast<std::uint8_t>(rng());
      if (i % 3 == 1) {  // a plausible command with a wrong MAC: exercises the expensive path
        junk.assign(bad_template.begin(), bad_template.end());
        junk[9] ^= 0x5A;  // an argument byte: the MAC no longer matches
        ci::write_checksum(junk.data(), junk.size());
        s.send_to(plat::Endpoint::loopback(port), junk.data(), junk.size());
        junk.resize(64);
      } else if (s.send_to(plat::Endpoint::loopback(port), junk.data(), n) != plat::NetStatus::kOk) {
        ++send_failures;
      }
      if (i % kEvery == kEvery / 2) {
        const auto& v = valid[static_cast<std::size_t>(i / kEvery)];
        s.send_to(plat::Endpoint::loopback(port), v.data(), v.size());
      }
      // Do not outrun the kernel's receive queue (UDP drops silently when it is full): the
      // test is about ci, not about link loss. At most ~3000 datagrams in flight.
      while (!abort && i - consumed.load() > 3000) std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
    done = true;
  });
  std::size_t delivered = 0;
  const std::uint32_t total = static_cast<std::uint32_t>(kMalformed + kMalformed / kEvery);
  // Bounded by progress, not by a total time: on a loaded machine the sender is slow but
  // keeps going; only 30 s without a single new datagram (a stuck sender or a lost tail)
  // ends the loop early, and the checks below then say what is missing.
  auto last_progress = std::chrono::steady_clock::now();
  std::uint32_t last_seen = 0;
  while (std::chrono::steady_clock::now() - last_progress < std::chrono::seconds(30)) {
    rig.step();
    delivered += rig.drain_target();
    const std::uint32_t seen = rig.seen();
    consumed = static_cast<int>(seen);
    if (done && seen >= total) break;
    if (seen != last_seen) {
      last_seen = seen;
      last_progress = std::chrono::steady_clock::now();
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(200));  // let the sender run
    }
  }
  abort = true;
  flooder.join();
  rig.step(3);
  delivered += rig.drain_target();
  const ci::IngestCounters& c = rig.app.ingest_counters();
  // Every valid command came through, in order, and nothing malformed reached the bus.
  CHECK_EQUAL(static_cast<std::size_t>(kMalformed / kEvery), delivered);
  CHECK_EQUAL(static_cast<std::uint32_t>(kMalformed / kEvery), c.accepted);
  CHECK_EQUAL(0, send_failures.load());
  CHECK_EQUAL(static_cast<std::uint32_t>(kMalformed), c.rejected);
  CHECK_TRUE(c.by_reason[static_cast<std::size_t>(ci::Reject::kBadMac)] > 30000);
}

// The control rate holds under a flood because ci's work per cycle is bounded: it drains at
// most max_packets_per_cycle datagrams and leaves the rest queued in the kernel for the next
// cycles (counted in cycle_budget_hits). A valid command behind the flood still arrives.
TEST(CiApp, CycleDrainsAtMostItsBudgetAndLeavesTheRestQueued) {
  Rig rig;
  rig.table = rig.sim_table("max_packets_per_cycle = 64\n");
  rig.app.use_table_text(rig.table.c_str());
  rig.start();
  plat::UdpSocket flood;
  CHECK_TRUE(flood.open(plat::Endpoint::loopback(0), false) == plat::NetStatus::kOk);
  const std::vector<std::uint8_t> junk(20, 0xEE);
  constexpr std::uint32_t kJunk = 300;
  for (std::uint32_t i = 0; i < kJunk; ++i) {
    CHECK_TRUE(flood.send_to(plat::Endpoint::loopback(rig.app.bound_port()), junk.data(), junk.size()) ==
               plat::NetStatus::kOk);
  }
  const auto valid = rig.good(42);
  CHECK_TRUE(flood.send_to(plat::Endpoint::loopback(rig.app.bound_port()), valid.data(), valid.size()) ==
             plat::NetStatus::kOk);
  std::uint32_t cycles = 0, full_cycles = 0, max_per_cycle = 0, before = 0;
  std::size_t delivered = 0;
  // Cycle (not rig.step: no waiting inside a cycle) until all 301 are in, bounded in wall time.
  const bool all_in = test_support::wait_until([&] {
    rig.clock.advance_to(rig.clock.now_us() + 20000);
    rig.app.cycle(rig.clock.now_us());
    ++cycles;
    const std::uint32_t n = rig.seen() - before;
    before = rig.seen();
    if (n > max_per_cycle) max_per_cycle = n;
    if (n == 64) ++full_cycles;
    delivered += rig.drain_target();
    return rig.seen() >= kJunk + 1;
  });
  CHECK_TRUE(all_in);
  CHECK_TRUE(max_per_cycle <= 64);   // never more than the budget in one cycle
  CHECK_TRUE(cycles >= 5);           // 301 datagrams need at least ceil(301 / 64) cycles
  CHECK_EQUAL(1u, delivered);        // the command behind the flood got through
  CHECK_EQUAL(kJunk, rig.app.ingest_counters().rejected);
  rig.clock.advance_to(rig.clock.now_us() + 2000000);
  rig.app.cycle(rig.clock.now_us());
  CHECK_EQUAL(full_cycles, rig.app.last_hk().cycle_budget_hits);
  CHECK_TRUE(full_cycles >= 1);
  CHECK_EQUAL(0u, rig.app.last_hk().kernel_drops);
}

// More than the socket queue holds between two cycles: the kernel drops the excess, and ci
// counts those drops in housekeeping and says so in one event, instead of losing them silently.
TEST(CiApp, KernelQueueOverflowIsCountedAndReported) {
  Rig rig;
  rig.table = rig.sim_table("socket_rcvbuf_bytes = 65536\n");
  rig.app.use_table_text(rig.table.c_str());
  rig.start();
  plat::UdpSocket flood;
  CHECK_TRUE(flood.open(plat::Endpoint::loopback(0), false) == plat::NetStatus::kOk);
  const std::vector<std::uint8_t> junk(20, 0xEE);
  rig.capture.clear();
  constexpr std::uint32_t kSent = 3000;  // a 64 KiB queue (128 KiB in the kernel) holds a few hundred
  std::uint32_t sent_ok = 0;
  for (std::uint32_t i = 0; i < kSent; ++i) {
    if (flood.send_to(plat::Endpoint::loopback(rig.app.bound_port()), junk.data(), junk.size()) ==
        plat::NetStatus::kOk) {
      ++sent_ok;
    }
  }
  // Drain what the queue held; the drop count is read from the socket at housekeeping, with
  // no further datagram needed.
  std::uint32_t idle = 0;
  (void)test_support::wait_until([&] {
    const std::uint32_t b = rig.seen();
    rig.step();
    idle = rig.seen() == b ? idle + 1 : 0;
    return idle >= 20;
  });
  rig.clock.advance_to(rig.clock.now_us() + 2000000);
  rig.step();
  const ci::CiHkPkt& hk = rig.app.last_hk();
  CHECK_TRUE(hk.kernel_drops > 0);
  CHECK_EQUAL(sent_ok, hk.packets_received + hk.kernel_drops);  // every datagram read or counted
  CHECK_TRUE(rig.capture.contains("kernel dropped"));
}

// A ground-activated table is taken at the start of ci's next cycle when it only changes the
// limits; one that would change the socket, keys or authentication rules is refused whole.
TEST(CiApp, GroundTableChangesTheLimitsAndIsRefusedForStartupSettings) {
  Rig rig;
  rig.start();
  CHECK_EQUAL(1u, rig.tables.size());
  fsw::Table* t = rig.tables.table_at(0);
  const std::uint32_t crc0 = t->crc();
  const std::string common = rig.sim_table("allow_unauthenticated = false\n");
  const std::string good = rig.dir + "/good.toml";
  {
    std::ofstream f(good);
    f << common << "max_packets_per_cycle = 32\n";
  }
  CHECK(t->stage(good.c_str()) == fsw::TableStatus::kOk);
  CHECK_TRUE(t->request_activate());
  rig.step();
  CHECK(t->crc() != crc0);
  CHECK_TRUE(rig.capture.contains("32 datagrams per cycle"));
  // The new bound holds: 100 queued datagrams take at least 4 cycles of at most 32.
  plat::UdpSocket flood;
  CHECK_TRUE(flood.open(plat::Endpoint::loopback(0), false) == plat::NetStatus::kOk);
  const std::vector<std::uint8_t> junk(20, 0xEE);
  for (int i = 0; i < 100; ++i) (void)flood.send_to(plat::Endpoint::loopback(rig.app.bound_port()), junk.data(), junk.size());
  std::uint32_t max_per_cycle = 0, before = rig.seen();
  CHECK_TRUE(test_support::wait_until([&] {
    rig.clock.advance_to(rig.clock.now_us() + 20000);
    rig.app.cycle(rig.clock.now_us());
    max_per_cycle = std::max(max_per_cycle, rig.seen() - before);
    before = rig.seen();
    return rig.seen() >= 100;
  }));
  CHECK_TRUE(max_per_cycle <= 32);

  // The bench switch cannot be turned on by an uplinked table: refused, the active one stays.
  const std::uint32_t crc1 = t->crc();
  const std::string bad = rig.dir + "/bad.toml";
  {
    std::ofstream f(bad);
    std::string text = common;
    text.replace(text.find("allow_unauthenticated = false"), 29, "allow_unauthenticated = true");
    f << text << "max_packets_per_cycle = 32\n";
  }
  CHECK(t->stage(bad.c_str()) == fsw::TableStatus::kOk);
  CHECK_TRUE(t->request_activate());
  rig.capture.clear();
  rig.step();
  CHECK_EQUAL(crc1, t->crc());
  CHECK_FALSE(t->pending());
  CHECK_TRUE(rig.capture.contains("ground table refused: allow_unauthenticated is fixed at start-up"));
  rig.send(ci_test::plain_cmd(kTestMid, 2, 4));  // still refused: the flight rule holds
  rig.step();
  CHECK_EQUAL(0u, rig.drain_target());
}

// The drop counter is read from the link every housekeeping period: a burst the queue could
// not hold is reported in the period it happened, with no datagram needed to carry the count,
// and the next valid command is not blamed for it.
TEST(CiApp, QueueDropsAreReportedAtTheNextHousekeepingWithoutADatagram) {
  Rig rig;
  test_support::FakeDatagramPort fake;
  rig.ctx.devices.command_uplink = &fake;
  rig.start();
  CHECK_FALSE(fake.shared());  // the command port is exclusive
  rig.clock.advance_to(rig.clock.now_us() + 2000000);
  rig.app.cycle(rig.clock.now_us());
  CHECK_EQUAL(0u, rig.app.last_hk().kernel_drops);
  fake.set_queue_drops(7);
  rig.capture.clear();
  rig.clock.advance_to(rig.clock.now_us() + 2000000);
  rig.app.cycle(rig.clock.now_us());
  CHECK_EQUAL(7u, rig.app.last_hk().kernel_drops);
  CHECK_EQUAL(0u, rig.app.last_hk().packets_received);
  CHECK_TRUE(rig.capture.contains("kernel dropped 7 datagram(s)"));
  // A valid command after the burst: accepted, and no second drop report.
  fake.deliver(rig.good(5));
  rig.capture.clear();
  rig.clock.advance_to(rig.clock.now_us() + 2000000);
  rig.app.cycle(rig.clock.now_us());
  CHECK_EQUAL(1u, rig.app.ingest_counters().accepted);
  CHECK_EQUAL(1u, rig.drain_target());
  CHECK_EQUAL(7u, rig.app.last_hk().kernel_drops);
  CHECK_FALSE(rig.capture.contains("kernel dropped"));
  CHECK_TRUE(fake.drop_reads >= 3);  // read at every housekeeping, not only with datagrams
}

// ci's rejection event names the command as the ground sent it, so gnd can match it.
TEST(CiApp, RejectionEventNamesTheCommandItRejected) {
  Rig rig;
  test_support::FakeDatagramPort fake;
  rig.ctx.devices.command_uplink = &fake;
  rig.start();
  std::vector<std::uint8_t> plain = ci_test::plain_cmd(kTestMid, 2, 4, 0x11);
  fsw::set_sequence(plain.data(), 4321);
  fsw::set_checksum(plain.data(), plain.size());
  std::vector<std::uint8_t> bad = ci_test::signed_cmd(plain, *rig.keys.at(0), 9);
  bad[bad.size() - 1] ^= 0x01;  // wrong MAC
  fake.deliver(bad);
  rig.capture.clear();
  rig.clock.advance_to(rig.clock.now_us() + 20000);
  rig.app.cycle(rig.clock.now_us());
  CHECK_EQUAL(1u, rig.app.ingest_counters().rejected);
  const fsw::EventRecord* ev = rig.capture.last();
  CHECK(ev != nullptr);
  fsw::CommandRef ref;
  CHECK_TRUE(fsw::parse_command_ref(ev->text, ref));
  CHECK_TRUE(ref == (fsw::CommandRef{kTestMid, 2, 4321}));
  CHECK_TRUE(std::strstr(ev->text, "uplink rejected") != nullptr);
}

// Without a command uplink device ci still starts (housekeeping, its own commands over the
// bus) and says why no ground command can arrive.
TEST(CiApp, NoUplinkDeviceIsReported) {
  Rig rig;
  rig.ctx.devices.command_uplink = nullptr;
  CHECK_EQUAL(static_cast<int>(fsw::Status::kOk), static_cast<int>(rig.app.init(rig.ctx)));
  CHECK_TRUE(rig.capture.contains("no command uplink device"));
  rig.clock.advance_to(rig.clock.now_us() + 2000000);
  rig.app.cycle(rig.clock.now_us());
  CHECK_EQUAL(0, rig.app.last_hk().socket_open);
}

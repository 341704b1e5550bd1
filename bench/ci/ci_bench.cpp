// Command ingest costs: per-datagram validation by kind, and one 50 Hz ci cycle that drains
// a full flood budget (max_packets_per_cycle datagrams with wrong MACs, the most expensive
// malformed kind) from a real loopback socket. The cycle time against ci's schedule budget
// (tables/schedule.toml) is what says whether the control rate holds under a flood.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include <fsw/clock.hpp>
#include <fsw/event.hpp>
#include <fsw/sb.hpp>
#include <plat/udp_socket.hpp>

#include "ci_app.hpp"
#include "ci_validator.hpp"

namespace {

std::vector<std::uint8_t> plain(std::uint16_t mid, std::uint8_t fc, std::size_t args) {
  std::vector<std::uint8_t> p(8 + args, 0x5A);
  p[0] = static_cast<std::uint8_t>(mid >> 8);
  p[1] = static_cast<std::uint8_t>(mid);
  p[2] = 0xC0;
  p[3] = 0;
  p[4] = 0;
  p[5] = static_cast<std::uint8_t>(p.size() - 7);
  p[6] = fc;
  ci::write_checksum(p.data(), p.size());
  return p;
}

struct Fixture {
  ci::CommandCatalog catalog;
  ci::KeyRing keys;
  ci::Key key;
  Fixture() {
    ci::crypto_init();
    for (std::uint16_t app = 0; app < 16; ++app) {
      for (std::uint8_t fc = 0; fc < 8; ++fc) catalog.add(static_cast<std::uint16_t>(0x1800 + app * 16), fc, 16);
    }
    key.id = 1;
    for (std::size_t i = 0; i < key.bytes.size(); ++i) key.bytes[i] = static_cast<std::uint8_t>(i * 3);
    keys.add(key);
  }
  std::vector<std::uint8_t> sign(const std::vector<std::uint8_t>& p, std::uint64_t counter) const {
    std::vector<std::uint8_t> out(p.size() + ci::kTrailerBytes);
    out.resize(ci::sign_command(p.data(), p.size(), key, counter, out.data(), out.size()));
    return out;
  }
};

void BM_ValidateRandomJunk(benchmark::State& state) {
  Fixture fx;
  ci::CommandValidator v(fx.catalog, fx.keys, nullptr);
  v.init(ci::ValidatorConfig{}, nullptr);
  std::mt19937 rng(7);
  std::vector<std::vector<std::uint8_t>> junk(256);
  for (auto& j : junk) {
    j.resize(1 + rng() % 80);
    for (auto& b : j) b = static_cast<std::uint8_t>(rng());
  }
  std::uint8_t out[1024];
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& j = junk[i++ % junk.size()];
    benchmark::DoNotOptimize(v.validate(j.data(), j.size(), out, sizeof out));
  }
}
BENCHMARK(BM_ValidateRandomJunk);

void BM_ValidateBadMac(benchmark::State& state) {
  Fixture fx;
  ci::CommandValidator v(fx.catalog, fx.keys, nullptr);
  v.init(ci::ValidatorConfig{}, nullptr);
  auto p = fx.sign(plain(0x1810, 2, 8), 5);
  p[9] ^= 1;
  ci::write_checksum(p.data(), p.size());
  std::uint8_t out[1024];
  for (auto _ : state) benchmark::DoNotOptimize(v.validate(p.data(), p.size(), out, sizeof out));
}
BENCHMARK(BM_ValidateBadMac);

void BM_ValidateSignedAccepted(benchmark::State& state) {
  Fixture fx;
  ci::CommandValidator v(fx.catalog, fx.keys, nullptr);
  v.init(ci::ValidatorConfig{}, nullptr);
  std::vector<std::vector<std::uint8_t>> cmds;
  for (std::uint64_t c = 1; c <= 100000; ++c) cmds.push_back(fx.sign(plain(0x1810, 2, 8), c));
  std::uint8_t out[1024];
  std::size_t i = 0;
  for (auto _ : state) {
    if (i == cmds.size()) state.SkipWithError("ran out of fresh counters");
    const auto& c = cmds[i++ % cmds.size()];
    benchmark::DoNotOptimize(v.validate(c.data(), c.size(), out, sizeof out));
  }
}
BENCHMARK(BM_ValidateSignedAccepted)->Iterations(50000);

// A ci app on a real loopback socket, as the scheduler runs it (lockstep clock, 50 Hz).
struct CiRig {
  char dir[32] = "/tmp/ci_bench_XXXXXX";
  bool ok = false;
  fsw::LockstepClock clock{1000};
  std::unique_ptr<fsw::SoftwareBus> sb{new fsw::SoftwareBus()};
  std::unique_ptr<fsw::EventService> events;
  std::unique_ptr<fsw::MessageDictionary> dict{new fsw::MessageDictionary()};
  fsw::AppContext ctx;
  plat::UdpDatagramPort link;
  ci::CiApp app;
  std::string table;
  plat::UdpSocket tx;
  plat::Endpoint to{};
  std::vector<std::uint8_t> bad;

  explicit CiRig(int per_cycle) {
    if (::mkdtemp(dir) == nullptr) return;
    fsw::EventConfig ec;
    ec.console = false;
    events.reset(new fsw::EventService(sb.get(), &clock, ec));
    ctx.sb = sb.get();
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.dict = dict.get();
    ctx.devices.command_uplink = &link;
    app.register_messages(*dict);
    table = "mode = \"sim\"\nbind_address = \"127.0.0.1\"\nport = 0\ncreate_dev_key = true\n"
            "max_packets_per_cycle = " + std::to_string(per_cycle) + "\nkey_file = \"" + std::string(dir) +
            "/k\"\ncounter_file = \"" + std::string(dir) + "/c\"\n";
    app.use_table_text(table.c_str());
    app.attach(ctx);
    if (app.init(ctx) != fsw::Status::kOk) return;
    // The most expensive malformed kind: a well-formed signed command whose MAC is wrong, so
    // every datagram costs a full HMAC-SHA256 verification.
    Fixture fx;
    bad = fx.sign(plain(ci::kCiCmdMid, 0, 0), 9);
    bad[bad.size() - 1] ^= 1;
    ci::write_checksum(bad.data(), bad.size());
    if (tx.open(plat::Endpoint::loopback(0), false) != plat::NetStatus::kOk) return;
    to = plat::Endpoint::loopback(app.bound_port());
    app.cycle(clock.now_us());  // the first cycle builds the command catalog
    ok = true;
  }
  ~CiRig() {
    app.shutdown();
    const std::string rm = std::string("rm -rf ") + dir;
    if (std::system(rm.c_str()) != 0) std::fprintf(stderr, "ci_bench: could not remove %s\n", dir);
  }
  void queue_flood(int n) {
    for (int i = 0; i < n; ++i) (void)tx.send_to(to, bad.data(), bad.size());
  }
  void cycle() {
    clock.advance_to(clock.now_us() + 20000);
    app.cycle(clock.now_us());
  }
  // Mean wall time of one cycle with an empty socket queue, microseconds.
  double idle_cycle_us(int cycles) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < cycles; ++i) cycle();
    const auto dt = std::chrono::steady_clock::now() - t0;
    return std::chrono::duration<double, std::micro>(dt).count() / cycles;
  }
};

// One ci cycle with an empty queue: the baseline every flood figure is divided by.
void CI_IngestIdle(benchmark::State& state) {
  CiRig rig(128);
  if (!rig.ok) {
    state.SkipWithError("ci rig did not start");
    return;
  }
  for (auto _ : state) rig.cycle();
}
BENCHMARK(CI_IngestIdle)->Unit(benchmark::kMicrosecond);

// One ci cycle while a flood keeps the socket queue full: it drains exactly
// max_packets_per_cycle bad-MAC datagrams and leaves the rest to the kernel, so its cost is
// bounded whatever the flood rate. Counters: the idle cycle measured in the same process
// (flood_over_idle is the load-independent figure), and the share of ci's schedule budget
// (tables/schedule.toml: 800 us) and of the 5 ms minor frame the worst case takes.
void CI_IngestFlood(benchmark::State& state) {
  const int per_cycle = static_cast<int>(state.range(0));
  CiRig rig(per_cycle);
  if (!rig.ok) {
    state.SkipWithError("ci rig did not start");
    return;
  }
  const double idle_before_us = rig.idle_cycle_us(2000);
  double flood_total_us = 0;
  for (auto _ : state) {
    rig.queue_flood(per_cycle + 16);  // more than one cycle's budget is waiting
    const auto t0 = std::chrono::steady_clock::now();
    rig.cycle();
    const double dt_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(dt_us * 1e-6);  // manual time: only the cycle, not the sender
    flood_total_us += dt_us;
    for (int i = 0; i < 4; ++i) rig.cycle();  // drain the excess so queues stay bounded
  }
  const double idle_us = 0.5 * (idle_before_us + rig.idle_cycle_us(2000));
  const double flood_us = state.iterations() > 0 ? flood_total_us / static_cast<double>(state.iterations()) : 0.0;
  state.counters["per_cycle"] = per_cycle;
  state.counters["flood_cycle_us"] = flood_us;
  state.counters["idle_cycle_us"] = idle_us;
  state.counters["flood_over_idle"] = idle_us > 0 ? flood_us / idle_us : 0.0;
  state.counters["budget_share"] = flood_us / 800.0;        // ci's budget_us in tables/schedule.toml
  state.counters["minor_frame_share"] = flood_us / 5000.0;  // one 200 Hz minor frame
  state.counters["budget_hits"] = rig.app.last_hk().cycle_budget_hits;
  state.counters["rejected"] = rig.app.ingest_counters().rejected;
}
BENCHMARK(CI_IngestFlood)->Arg(128)->Arg(512)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

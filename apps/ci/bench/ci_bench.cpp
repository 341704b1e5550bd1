// Command ingest costs: per-datagram validation by kind, and one 50 Hz ci cycle that drains
// a full flood budget (max_packets_per_cycle datagrams with wrong MACs, the most expensive
// malformed kind) from a real loopback socket. The cycle time against ci's schedule budget
// (tables/schedule.toml) is what says whether the control rate holds under a flood.
#include <benchmark/benchmark.h>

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

// One ci cycle draining max_packets_per_cycle bad-MAC datagrams from loopback.
void BM_CiCycleUnderFlood(benchmark::State& state) {
  const int per_cycle = static_cast<int>(state.range(0));
  char dir[] = "/tmp/ci_bench_XXXXXX";
  if (::mkdtemp(dir) == nullptr) {
    state.SkipWithError("mkdtemp");
    return;
  }
  fsw::LockstepClock clock(1000);
  std::unique_ptr<fsw::SoftwareBus> sb(new fsw::SoftwareBus());
  fsw::EventConfig ec;
  ec.console = false;
  fsw::EventService events(sb.get(), &clock, ec);
  std::unique_ptr<fsw::MessageDictionary> dict(new fsw::MessageDictionary());
  fsw::AppContext ctx;
  ctx.sb = sb.get();
  ctx.events = &events;
  ctx.clock = &clock;
  ctx.dict = dict.get();
  ci::CiApp app;
  app.register_messages(*dict);
  const std::string table = "mode = \"sim\"\nbind_address = \"127.0.0.1\"\nport = 0\ncreate_dev_key = true\n"
                            "max_packets_per_cycle = " + std::to_string(per_cycle) + "\nkey_file = \"" +
                            std::string(dir) + "/k\"\ncounter_file = \"" + std::string(dir) + "/c\"\n";
  app.use_table_text(table.c_str());
  app.attach(ctx);
  if (app.init(ctx) != fsw::Status::kOk) {
    state.SkipWithError("ci init failed");
    return;
  }
  Fixture fx;
  auto bad = fx.sign(plain(ci::kCiCmdMid, 0, 0), 9);
  bad[8] ^= 1;  // key id byte: now an unknown... keep a MAC failure instead:
  bad[8] ^= 1;
  bad[bad.size() - 1] ^= 1;
  ci::write_checksum(bad.data(), bad.size());
  plat::UdpSocket tx;
  tx.open(plat::Endpoint::loopback(0), false);
  const plat::Endpoint to = plat::Endpoint::loopback(app.bound_port());
  app.cycle(clock.now_us());  // first cycle builds the catalog
  for (auto _ : state) {
    state.PauseTiming();
    for (int i = 0; i < per_cycle; ++i) tx.send_to(to, bad.data(), bad.size());
    clock.advance_to(clock.now_us() + 20000);
    state.ResumeTiming();
    app.cycle(clock.now_us());
  }
  state.counters["rejected"] = app.ingest_counters().rejected;
  app.shutdown();
  const std::string rm = std::string("rm -rf ") + dir;
  if (std::system(rm.c_str()) != 0) state.SkipWithError("cleanup");
}
BENCHMARK(BM_CiCycleUnderFlood)->Arg(64)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

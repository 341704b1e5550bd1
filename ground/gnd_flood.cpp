// gnd flood: a robustness test tool for the uplink (docs/ground.md, "Flood test"). Sends
// malformed datagrams at a steady rate: two thirds random bytes of random length, one third
// well-formed CI.NOOP commands with an authentication trailer whose MAC is wrong (the most
// expensive kind for ci: a full HMAC verification each). Nothing it sends can be accepted.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <random>
#include <vector>

#include <plat/udp_socket.hpp>

#include "ci_auth.hpp"
#include "msg/ci_msgs.hpp"
#include "ci_validator.hpp"
#include "gnd_tool.hpp"

namespace gnd {

namespace {

// A CI.NOOP signed with a key that has ci's key id (1) but random bytes: well formed, with a
// fresh counter, so ci gets as far as the HMAC check before it rejects it.
std::size_t bad_mac_noop(std::mt19937& rng, const ci::Key& wrong_key, std::uint64_t counter, std::uint8_t* out,
                         std::size_t cap) {
  ci::CiNoArgCmd c{};
  fsw::init_cmd(c, ci::kCiCmdMid, ci::kFcNoop);
  (void)rng;
  return ci::sign_command(reinterpret_cast<const std::uint8_t*>(&c), sizeof c, wrong_key, counter, out, cap);
}

void sleep_until_ns(std::uint64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1000000000u), static_cast<long>(t_ns % 1000000000u)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

std::uint64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000u + static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace

int cmd_flood(const LinkOptions& opt, std::uint32_t count, double rate_hz, std::uint32_t seed) {
  plat::UdpSocket tx;
  plat::Endpoint to;
  if (!plat::Endpoint::parse(opt.host.c_str(), opt.cmd_port, to)) {
    std::fprintf(stderr, "gnd flood: bad address %s\n", opt.host.c_str());
    return 2;
  }
  if (tx.open(plat::Endpoint::any(0), false) != plat::NetStatus::kOk) {
    std::fprintf(stderr, "gnd flood: cannot open a UDP socket\n");
    return 1;
  }
  std::mt19937 rng(seed);
  ci::Key wrong_key;
  wrong_key.id = 1;
  for (auto& b : wrong_key.bytes) b = static_cast<std::uint8_t>(rng());
  if (!ci::crypto_init()) {
    std::fprintf(stderr, "gnd flood: libsodium did not initialise\n");
    return 1;
  }
  std::uint8_t buf[256];
  // Sent in bursts of up to 64 per tick so a high rate does not need a sub-10-us sleep.
  const std::uint32_t burst = rate_hz <= 0 ? 64u : static_cast<std::uint32_t>(std::max(1.0, std::min(64.0, rate_hz / 1000.0)));
  const std::uint64_t tick_ns = rate_hz <= 0 ? 0u : static_cast<std::uint64_t>(1e9 * burst / rate_hz);
  std::uint32_t sent = 0, errors = 0, bad_mac = 0;
  const std::uint64_t t0 = mono_ns();
  std::uint64_t next = t0;
  while (sent + errors < count) {
    for (std::uint32_t b = 0; b < burst && sent + errors < count; ++b) {
      std::size_t n;
      if ((sent + errors) % 3 == 1) {
        n = bad_mac_noop(rng, wrong_key, 1000000000ull + sent, buf, sizeof buf);
        ++bad_mac;
      } else {
        n = 1 + rng() % 60;
        for (std::size_t k = 0; k < n; ++k) buf[k] = static_cast<std::uint8_t>(rng());
      }
      if (tx.send_to(to, buf, n) == plat::NetStatus::kOk) {
        ++sent;
      } else {
        ++errors;
      }
    }
    if (tick_ns != 0) {
      next += tick_ns;
      sleep_until_ns(next);
    }
  }
  const double dt_s = static_cast<double>(mono_ns() - t0) * 1e-9;
  std::printf("gnd flood: %u malformed datagrams (%u with a wrong MAC) to %s:%u in %.2f s (%.0f/s), %u send errors\n",
              sent, bad_mac, opt.host.c_str(), opt.cmd_port, dt_s, dt_s > 0 ? sent / dt_s : 0.0, errors);
  return errors == 0 ? 0 : 1;
}

}  // namespace gnd

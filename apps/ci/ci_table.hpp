// ci parameters (tables/ci.toml): declared once, here.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/params.hpp"

namespace ci {

// name, [type,] unit, min, max, default, flags, description. The socket, the keys, the
// counter file and the authentication rules are set up once at start-up (kStartupOnly: a
// ground table that changes them is refused whole); the limits and the housekeeping period
// are taken at ci's next cycle. Strings are fixed storage, so a ground table is read on the
// scheduled path without allocating.
#define CI_PARAMS(F, I, B, S, A)                                                                                  \
  S(mode, 3, 6, "sim", fsw::kRequired | fsw::kStartupOnly, "sim, bench or flight (flight refuses the bench switches)") \
  S(bind_address, 7, 15, "0.0.0.0", fsw::kStartupOnly, "address the command socket binds")                        \
  I(port, std::uint16_t, "", 0, 65535, 1234, fsw::kStartupOnly,                                                   \
    "UDP command port (CI_LAB uses 1234; 0 = any free port, tests only)")                                         \
  I(max_packets_per_cycle, std::uint32_t, "", 1, 4096, 128, fsw::kTunable,                                        \
    "datagrams read per 50 Hz cycle; bounds the cycle's time under a flood")                                      \
  I(max_packet_bytes, std::uint32_t, "bytes", 8, 1024, 1024, fsw::kStartupOnly, "largest datagram accepted")      \
  I(socket_rcvbuf_bytes, std::uint32_t, "bytes", 65536, 16777216, 4194304, fsw::kTunable,                         \
    "kernel receive buffer: absorbs bursts between cycles")                                                       \
  B(allow_unauthenticated, false, fsw::kStartupOnly, "bench only: accept commands without an authentication trailer") \
  B(create_dev_key, false, fsw::kStartupOnly, "sim/bench only: create a development key on first use if none exists") \
  S(key_file, 0, 63, "", fsw::kStartupOnly, "key file; empty = ~/.local/share/quadfsw/dev.key")                    \
  S(counter_file, 0, 63, "", fsw::kStartupOnly, "last accepted counter; empty = ~/.local/share/quadfsw/ci_last_counter") \
  B(counter_fsync, false, fsw::kStartupOnly,                                                                      \
    "fsync the anti-replay counter on every accepted command (power-loss safe, ms on SD cards)")                  \
  I(hk_period_us, std::uint64_t, "us", 100000, 10000000, 1000000, fsw::kTunable, "housekeeping period")

struct CiParams {
  FSW_PARAM_FIELDS(CI_PARAMS)
};

extern const fsw::TableSchema kCiTableSchema;
bool read_params(const fsw::TableImage& t, CiParams& out);

}  // namespace ci

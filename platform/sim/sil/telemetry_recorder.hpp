// Records the SIL run's telemetry stream: every packet of the chosen message ids, in bus
// order, hashed with SHA-256 (libsodium) as it goes, optionally written to a .tlm recording
// (lib/tlm_record, the format `gnd replay`, `gnd plot` and the console read) stamped with the
// simulated time.
//
// Only deterministic telemetry is recorded: scheduler/executive housekeeping carries wall
// clock execution times and is left out, so the same scenario and seed give the same hash.
#pragma once

#include <sodium.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "fsw/msg.hpp"
#include "fsw/sb.hpp"
#include "tlm_record.hpp"

namespace sil {

class TelemetryRecorder {
 public:
  static constexpr std::size_t kMaxMids = 32;

  TelemetryRecorder();
  ~TelemetryRecorder();
  TelemetryRecorder(const TelemetryRecorder&) = delete;
  TelemetryRecorder& operator=(const TelemetryRecorder&) = delete;

  // Creates the pipe and subscribes (start-up). False if the bus refused.
  bool attach(fsw::SoftwareBus& sb, const fsw::MsgId* mids, std::size_t n, std::uint16_t depth);
  // Also writes every packet to a recording at path (start-up). False if it cannot be written.
  bool open_file(const char* path);
  // Receives everything queued; calls on_packet for each (may be null); a recording stamps
  // each packet with now_us, the simulated time. Returns packets read.
  using PacketFn = void (*)(void* user, const std::uint8_t* pkt, std::size_t len);
  std::size_t drain(PacketFn on_packet, void* user, std::uint64_t now_us);
  // Final hash as 64 lowercase hex characters + NUL.
  void finish(char hex_out[65]);

  std::uint64_t packets() const { return packets_; }
  std::uint64_t bytes() const { return bytes_; }
  std::uint32_t pipe_drops(const fsw::SoftwareBus& sb) const;

 private:
  fsw::SoftwareBus* sb_ = nullptr;
  fsw::PipeId pipe_ = fsw::kInvalidPipe;
  crypto_hash_sha256_state st_;
  tlm_record::Writer file_;
  bool recording_ = false;
  std::uint64_t packets_ = 0;
  std::uint64_t bytes_ = 0;
  bool finished_ = false;
  bool sodium_ok_ = false;
  alignas(8) std::uint8_t buf_[fsw::kMaxPacketSize];
};

}  // namespace sil

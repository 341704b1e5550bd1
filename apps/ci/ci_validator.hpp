// Command ingest validation: every byte that arrives on the uplink goes through here before
// anything reaches the bus. Pure logic (no socket, no bus), unit-tested directly.
//
// Order (each step assumes the ones before it passed, and each rejection is counted by
// reason): size bounds, primary header, length field vs bytes received, known message id,
// checksum, authentication (key id, counter, MAC), function code and argument length.
#pragma once

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <string>

#include <fsw/msg.hpp>

#include "ci_auth.hpp"

namespace ci {

using fsw::MsgId;

enum class Reject : std::uint8_t {
  kNone = 0,
  kTooShort,        // fewer bytes than a command header
  kTooLong,         // more than the table's max_packet_bytes
  kBadHeader,       // version != 0, not a command, or no secondary header
  kLengthMismatch,  // CCSDS length field disagrees with the datagram size
  kUnknownMsgId,
  kBadChecksum,
  kNotAuthenticated,  // no trailer, and the table does not allow that (flight)
  kUnknownKey,
  kBadMac,
  kReplay,          // counter not above the last accepted one
  kBadFunctionCode,
  kBadArgLength,
  kCount
};
constexpr std::size_t kRejectReasons = static_cast<std::size_t>(Reject::kCount);
const char* to_string(Reject r);       // short snake_case name, used in housekeeping names
const char* describe(Reject r);        // operator text for events

struct CommandSpec {
  MsgId mid = 0;
  std::uint8_t function_code = 0;
  std::uint16_t size = 0;  // total packet bytes, headers included, trailer excluded
};

// What commands exist: filled once at start-up from the framework's MessageDictionary.
class CommandCatalog {
 public:
  static constexpr std::size_t kCapacity = 512;
  bool add(MsgId mid, std::uint8_t fc, std::uint16_t size);  // false if full/duplicate/bad
  bool known_mid(MsgId mid) const { return mid < known_.size() && known_[mid]; }
  const CommandSpec* find(MsgId mid, std::uint8_t fc) const;
  std::size_t size() const { return count_; }

  // Adds every command of a dictionary (fsw::MessageDictionary). Returns the number of commands that could not be added.
  template <typename Dict>
  std::size_t add_all(const Dict& dict);

 private:
  std::array<CommandSpec, kCapacity> specs_{};
  std::size_t count_ = 0;
  std::bitset<0x2000> known_;
};

struct ValidatorConfig {
  std::size_t max_packet_bytes = 1024;
  bool allow_unauthenticated = false;  // bench only; the flight table check refuses it
  bool counter_fsync = false;          // fsync the last accepted counter (power-loss safe)
};

struct Verdict {
  Reject reason = Reject::kNone;
  MsgId mid = 0;
  std::uint8_t function_code = 0;
  bool authenticated = false;
  std::uint64_t counter = 0;
  std::size_t command_bytes = 0;  // bytes written to the output (a plain cFS command)
  bool ok() const { return reason == Reject::kNone; }
};

struct IngestCounters {
  std::uint32_t accepted = 0;
  std::uint32_t rejected = 0;
  std::array<std::uint32_t, kRejectReasons> by_reason{};
  std::uint32_t counter_persist_errors = 0;
};

class CommandValidator {
 public:
  // The validator does not own catalog, keys or counter file; they outlive it.
  // counter_file may be null (no persistence: tests and bench-unauthenticated use).
  CommandValidator(const CommandCatalog& catalog, const KeyRing& keys, const CounterFile* counter_file);

  // Reads the persisted last accepted counter. False (with error text) if unreadable: the
  // caller must then refuse authenticated commands rather than risk accepting a replay.
  bool init(const ValidatorConfig& config, std::string* error);
  void set_config(const ValidatorConfig& config) { config_ = config; }
  // Start-up only, before init(): where the last accepted counter is kept.
  void set_counter_file(const CounterFile* counter_file) { counter_file_ = counter_file; }
  // Optional: hand accepted counters to a background writer instead of writing inline.
  void set_persister(CounterPersister* persister) { persister_ = persister; }

  // Validates one datagram. On success writes the command without its trailer (auth flag
  // cleared, length and checksum rewritten) to out, which must hold max_packet_bytes.
  Verdict validate(const std::uint8_t* data, std::size_t len, std::uint8_t* out, std::size_t out_capacity);

  const IngestCounters& counters() const { return counters_; }
  void reset_counters();
  std::uint64_t last_counter() const { return last_counter_; }

 private:
  Reject check_framing(const std::uint8_t* data, std::size_t len) const;
  Reject check_auth(const std::uint8_t* data, std::size_t len, Verdict& v) const;
  Verdict reject(Verdict v, Reject r);
  void accept_counter(std::uint64_t counter);

  const CommandCatalog& catalog_;
  const KeyRing& keys_;
  const CounterFile* counter_file_;
  CounterPersister* persister_ = nullptr;
  ValidatorConfig config_{};
  std::uint64_t last_counter_ = 0;
  bool counter_loaded_ = false;
  IngestCounters counters_{};
};

// Ground side: builds an authenticated command from a plain one (header + args, any checksum).
// Appends the trailer, sets the auth flag, rewrites length and checksum. Returns the total
// length written to out, or 0 if out is too small.
std::size_t sign_command(const std::uint8_t* cmd, std::size_t cmd_len, const Key& key,
                         std::uint64_t counter, std::uint8_t* out, std::size_t out_capacity);

// cFS checksum helpers on raw bytes (same rule as fsw::set_checksum / checksum_valid).
std::uint8_t packet_xor(const std::uint8_t* p, std::size_t len);
void write_checksum(std::uint8_t* p, std::size_t len);

template <typename Dict>
std::size_t CommandCatalog::add_all(const Dict& dict) {
  std::size_t failed = 0;
  for (std::size_t i = 0; i < dict.size(); ++i) {
    const auto& d = dict.at(i);
    if (d.kind != fsw::MsgKind::kCommand) continue;
    if (!add(d.mid, d.function_code, d.size)) ++failed;
  }
  return failed;
}

}  // namespace ci

#include "ci_validator.hpp"

#include <cstring>

#include "fsw/byte_order.hpp"

namespace ci {

namespace {

constexpr std::size_t kHeaderBytes = 8;  // CCSDS primary (6) + command secondary (2)
constexpr std::uint8_t kFunctionCodeMask = 0x7F;

}  // namespace

const char* to_string(Reject r) {
  switch (r) {
    case Reject::kNone: return "none";
    case Reject::kTooShort: return "too_short";
    case Reject::kTooLong: return "too_long";
    case Reject::kBadHeader: return "bad_header";
    case Reject::kLengthMismatch: return "length_mismatch";
    case Reject::kUnknownMsgId: return "unknown_msg_id";
    case Reject::kBadChecksum: return "bad_checksum";
    case Reject::kNotAuthenticated: return "not_authenticated";
    case Reject::kUnknownKey: return "unknown_key";
    case Reject::kBadMac: return "bad_mac";
    case Reject::kReplay: return "replay";
    case Reject::kBadFunctionCode: return "bad_function_code";
    case Reject::kBadArgLength: return "bad_arg_length";
    case Reject::kCount: break;
  }
  return "unknown";
}

const char* describe(Reject r) {
  switch (r) {
    case Reject::kNone: return "accepted";
    case Reject::kTooShort: return "packet shorter than a command header";
    case Reject::kTooLong: return "packet longer than the ingest limit";
    case Reject::kBadHeader: return "not a CCSDS command header";
    case Reject::kLengthMismatch: return "CCSDS length field disagrees with bytes received";
    case Reject::kUnknownMsgId: return "no such command message id";
    case Reject::kBadChecksum: return "command checksum wrong";
    case Reject::kNotAuthenticated: return "command not authenticated";
    case Reject::kUnknownKey: return "authentication key id unknown";
    case Reject::kBadMac: return "authentication code wrong";
    case Reject::kReplay: return "command counter replayed or old";
    case Reject::kBadFunctionCode: return "no such function code for this message id";
    case Reject::kBadArgLength: return "argument length wrong for this command";
    case Reject::kCount: break;
  }
  return "unknown";
}

bool CommandCatalog::add(MsgId mid, std::uint8_t fc, std::uint16_t size) {
  if (count_ >= specs_.size() || mid >= known_.size() || size < kHeaderBytes ||
      fc > kFunctionCodeMask || find(mid, fc) != nullptr) {
    return false;
  }
  specs_[count_++] = CommandSpec{mid, fc, size};
  known_.set(mid);
  return true;
}

const CommandSpec* CommandCatalog::find(MsgId mid, std::uint8_t fc) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (specs_[i].mid == mid && specs_[i].function_code == fc) return &specs_[i];
  }
  return nullptr;
}

std::uint8_t packet_xor(const std::uint8_t* p, std::size_t len) {
  std::uint8_t x = 0xFF;
  for (std::size_t i = 0; i < len; ++i) x ^= p[i];
  return x;
}

void write_checksum(std::uint8_t* p, std::size_t len) {
  p[7] = 0;
  p[7] = packet_xor(p, len);
}

CommandValidator::CommandValidator(const CommandCatalog& catalog, const KeyRing& keys,
                                   const CounterFile* counter_file)
    : catalog_(catalog), keys_(keys), counter_file_(counter_file) {}

bool CommandValidator::init(const ValidatorConfig& config, std::string* error) {
  config_ = config;
  counter_loaded_ = true;
  if (counter_file_ == nullptr) return true;
  if (!counter_file_->load(last_counter_)) {
    counter_loaded_ = false;
    if (error != nullptr) *error = "cannot read command counter file " + counter_file_->path();
    return false;
  }
  return true;
}

void CommandValidator::reset_counters() {
  // The anti-replay counter is state, not statistics: it is never reset by ground command.
  counters_ = IngestCounters{};
}

Verdict CommandValidator::reject(Verdict v, Reject r) {
  v.reason = r;
  ++counters_.rejected;
  ++counters_.by_reason[static_cast<std::size_t>(r)];
  return v;
}

Reject CommandValidator::check_framing(const std::uint8_t* data, std::size_t len) const {
  if (len < kHeaderBytes) return Reject::kTooShort;
  if (len > config_.max_packet_bytes) return Reject::kTooLong;
  const std::uint8_t version = data[0] >> 5;
  const bool is_command = (data[0] & 0x10) != 0;
  const bool has_sec_hdr = (data[0] & 0x08) != 0;
  if (version != 0 || !is_command || !has_sec_hdr) return Reject::kBadHeader;
  if (fsw::get_total_length(data) != len) return Reject::kLengthMismatch;
  const MsgId mid = fsw::get_msg_id(data);
  if (!catalog_.known_mid(mid)) return Reject::kUnknownMsgId;
  if (packet_xor(data, len) != 0) return Reject::kBadChecksum;
  return Reject::kNone;
}

Reject CommandValidator::check_auth(const std::uint8_t* data, std::size_t len, Verdict& v) const {
  const bool has_trailer = (data[6] & kAuthFlagBit) != 0;
  if (!has_trailer) {
    return config_.allow_unauthenticated ? Reject::kNone : Reject::kNotAuthenticated;
  }
  if (len < kHeaderBytes + kTrailerBytes) return Reject::kNotAuthenticated;
  const std::uint8_t* trailer = data + len - kTrailerBytes;
  const std::uint16_t key_id = fsw::load_be16(trailer);
  const std::uint64_t counter = fsw::load_be64(trailer + 2);
  const Key* key = keys_.find(key_id);
  if (key == nullptr) return Reject::kUnknownKey;
  std::uint8_t mac[kMacBytes];
  compute_mac(*key, data, data + kHeaderBytes, len - kHeaderBytes - kTrailerBytes, key_id,
              counter, mac);
  if (!mac_equal(mac, trailer + 10)) return Reject::kBadMac;
  // Only after the MAC is good: an attacker must not learn or move our counter.
  if (!counter_loaded_ || counter <= last_counter_) return Reject::kReplay;
  v.authenticated = true;
  v.counter = counter;
  return Reject::kNone;
}

void CommandValidator::accept_counter(std::uint64_t counter) {
  last_counter_ = counter;
  if (persister_ != nullptr) {
    persister_->request(counter);
    return;
  }
  if (counter_file_ != nullptr && !counter_file_->store(counter, config_.counter_fsync)) {
    ++counters_.counter_persist_errors;
  }
}

Verdict CommandValidator::validate(const std::uint8_t* data, std::size_t len, std::uint8_t* out,
                                   std::size_t out_capacity) {
  Verdict v;
  if (data == nullptr) return reject(v, Reject::kTooShort);
  const Reject framing = check_framing(data, len);
  if (len >= kHeaderBytes) {
    v.mid = fsw::get_msg_id(data);
    v.function_code = data[6] & kFunctionCodeMask;
  }
  if (framing != Reject::kNone) return reject(v, framing);
  const Reject auth = check_auth(data, len, v);
  if (auth != Reject::kNone) return reject(v, auth);

  const CommandSpec* spec = catalog_.find(v.mid, v.function_code);
  if (spec == nullptr) return reject(v, Reject::kBadFunctionCode);
  const std::size_t plain_len = v.authenticated ? len - kTrailerBytes : len;
  if (plain_len != spec->size || plain_len > out_capacity) return reject(v, Reject::kBadArgLength);

  std::memcpy(out, data, plain_len);
  out[6] = static_cast<std::uint8_t>(out[6] & kFunctionCodeMask);
  if (!fsw::set_total_length(out, plain_len)) return reject(v, Reject::kBadArgLength);
  write_checksum(out, plain_len);
  if (v.authenticated) accept_counter(v.counter);
  v.command_bytes = plain_len;
  ++counters_.accepted;
  return v;
}

std::size_t sign_command(const std::uint8_t* cmd, std::size_t cmd_len, const Key& key,
                         std::uint64_t counter, std::uint8_t* out, std::size_t out_capacity) {
  const std::size_t total = cmd_len + kTrailerBytes;
  if (cmd == nullptr || cmd_len < kHeaderBytes || total > out_capacity || total > 65542) return 0;
  std::memcpy(out, cmd, cmd_len);
  out[6] = static_cast<std::uint8_t>(out[6] | kAuthFlagBit);
  if (!fsw::set_total_length(out, total)) return 0;
  std::uint8_t* trailer = out + cmd_len;
  fsw::store_be16(trailer, key.id);
  fsw::store_be64(trailer + 2, counter);
  compute_mac(key, out, out + kHeaderBytes, cmd_len - kHeaderBytes, key.id, counter, trailer + 10);
  write_checksum(out, total);
  return total;
}

}  // namespace ci

// Command authentication: keys, the HMAC trailer and the persisted anti-replay counter.
//
// Every authenticated command carries, after its arguments and inside the CCSDS length, a
// 42-byte trailer:  key_id (u16, big-endian) | counter (u64, big-endian) | HMAC-SHA256 (32).
// The MAC covers the 8 header bytes (checksum byte taken as zero, because the checksum is
// computed last over the whole packet), the arguments, the key id and the counter.
// The flight side stores the last accepted counter; the ground side stores its next counter.
// Both sides and the ground tool use this one file, so the format exists once.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace ci {

constexpr std::size_t kKeyBytes = 32;
constexpr std::size_t kMacBytes = 32;
constexpr std::size_t kTrailerBytes = 2 + 8 + kMacBytes;
// Bit 7 of the command secondary header's first byte is reserved in cFS; we use it to say
// "an authentication trailer follows", so plain cFS ground-tool packets carry it clear.
constexpr std::uint8_t kAuthFlagBit = 0x80;
constexpr std::size_t kMaxKeys = 8;

struct Key {
  std::uint16_t id = 0;
  std::array<std::uint8_t, kKeyBytes> bytes{};
};

// Fixed-capacity set of keys, filled at start-up from the key file.
class KeyRing {
 public:
  bool add(const Key& key);  // false if full or the id is already present
  const Key* find(std::uint16_t id) const;
  std::size_t size() const { return count_; }
  const Key* at(std::size_t i) const { return i < count_ ? &keys_[i] : nullptr; }
  void clear() { count_ = 0; }

 private:
  std::array<Key, kMaxKeys> keys_{};
  std::size_t count_ = 0;
};

enum class KeyFileStatus : std::uint8_t {
  kOk = 0,
  kMissing,         // no file at the path
  kBadPermissions,  // readable or writable by group/other: refused, like ssh does
  kMalformed,       // a line that is not "<key_id> <64 hex digits>"
  kIoError,
  kExists,          // create refused to overwrite an existing key
};
const char* to_string(KeyFileStatus s);

// Key file: text, one key per line "<key_id decimal> <64 hex digits>", '#' starts a comment.
// Must be mode 0600 (or stricter). See docs/ground.md for where it lives and how to create it.
KeyFileStatus load_key_file(const std::string& path, KeyRing& ring, std::string* error);
// Creates a new random key (libsodium randombytes) with mode 0600, creating parent folders
// with mode 0700. Refuses to overwrite an existing file.
KeyFileStatus create_key_file(const std::string& path, std::uint16_t key_id, std::string* error);
// Loads the key file, creating a development key first if none exists (sim and bench only).
KeyFileStatus load_or_create_dev_key(const std::string& path, KeyRing& ring, std::string* error);

// $QUADFSW_KEY_FILE, else $XDG_DATA_HOME/quadfsw/dev.key, else ~/.local/share/quadfsw/dev.key
std::string default_key_path();
// Same folder as the key: the flight side's last accepted counter and the ground's next one.
std::string default_flight_counter_path();
std::string default_ground_counter_path();
// Expands a leading "~/" with $HOME; other paths are returned unchanged.
std::string expand_home(const std::string& path);

// Must be called once before any MAC; false if libsodium failed to initialise.
bool crypto_init();

// MAC over header (checksum byte zeroed), arguments, key id and counter.
void compute_mac(const Key& key, const std::uint8_t header8[8], const std::uint8_t* args,
                 std::size_t args_len, std::uint16_t key_id, std::uint64_t counter,
                 std::uint8_t out_mac[kMacBytes]);
// Constant-time comparison of two MACs.
bool mac_equal(const std::uint8_t a[kMacBytes], const std::uint8_t b[kMacBytes]);

// A persisted 64-bit counter in a small text file, replaced atomically (write + rename) so
// a crash leaves either the old or the new value, never a torn one. With durable = true
// the data is also fsync'ed before the rename (survives power loss; costs milliseconds on
// an SD card, so the flight side makes it a table choice).
class CounterFile {
 public:
  explicit CounterFile(std::string path) : path_(std::move(path)) {}
  // Reads the stored value; a missing file reads as 0 (returns true). False if unreadable.
  bool load(std::uint64_t& value) const;
  bool store(std::uint64_t value, bool durable = true) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Writes the last accepted counter from a background thread: a file write costs 0.2-10 ms
// on a busy disk, far more than ci's slot budget. request() only stores the value and
// wakes the thread (no I/O, no heap). Window of exposure: a crash in the few milliseconds
// between acceptance and the write can let that one command be replayed after restart.
class CounterPersister {
 public:
  CounterPersister() = default;
  ~CounterPersister() { stop(); }
  CounterPersister(const CounterPersister&) = delete;
  CounterPersister& operator=(const CounterPersister&) = delete;

  // Start-up: spawns the writer thread. False if it could not be started.
  bool start(const CounterFile* file, bool durable);
  void request(std::uint64_t value);
  // Writes any pending value and joins the thread (shutdown).
  void stop();
  std::uint32_t failures() const { return failures_.load(); }
  std::uint32_t writes() const { return writes_.load(); }

 private:
  void run();
  const CounterFile* file_ = nullptr;
  bool durable_ = false;
  std::mutex mu_;
  std::condition_variable cv_;
  std::uint64_t pending_ = 0;
  bool has_pending_ = false;
  bool stopping_ = false;
  std::thread thread_;
  std::atomic<std::uint32_t> failures_{0};
  std::atomic<std::uint32_t> writes_{0};
};

}  // namespace ci

#include "ci_auth.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "fsw/byte_order.hpp"

namespace ci {

namespace {

constexpr std::size_t kMaxKeyFileLines = 64;

void set_error(std::string* error, const std::string& text) {
  if (error != nullptr) *error = text;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool parse_key_line(const std::string& line, Key& key) {
  std::istringstream in(line);
  long id = -1;
  std::string hex;
  std::string extra;
  if (!(in >> id >> hex) || (in >> extra)) return false;
  if (id < 0 || id > 0xFFFF || hex.size() != 2 * kKeyBytes) return false;
  key.id = static_cast<std::uint16_t>(id);
  for (std::size_t i = 0; i < kKeyBytes; ++i) {
    const int hi = hex_value(hex[2 * i]);
    const int lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    key.bytes[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  return true;
}

// mkdir -p with mode 0700 for every folder it creates.
bool make_parent_dirs(const std::string& path) {
  for (std::size_t pos = path.find('/', 1); pos != std::string::npos;
       pos = path.find('/', pos + 1)) {
    const std::string dir = path.substr(0, pos);
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) return false;
  }
  return true;
}

std::string data_dir() {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  if (xdg != nullptr && xdg[0] == '/') return std::string(xdg) + "/quadfsw";
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr ? home : "/tmp") + "/.local/share/quadfsw";
}


}  // namespace

bool KeyRing::add(const Key& key) {
  if (count_ >= keys_.size() || find(key.id) != nullptr) return false;
  keys_[count_++] = key;
  return true;
}

const Key* KeyRing::find(std::uint16_t id) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (keys_[i].id == id) return &keys_[i];
  }
  return nullptr;
}

const char* to_string(KeyFileStatus s) {
  switch (s) {
    case KeyFileStatus::kOk: return "ok";
    case KeyFileStatus::kMissing: return "key file missing";
    case KeyFileStatus::kBadPermissions: return "key file readable by others (chmod 600 it)";
    case KeyFileStatus::kMalformed: return "key file malformed";
    case KeyFileStatus::kIoError: return "key file I/O error";
    case KeyFileStatus::kExists: return "key file already exists";
  }
  return "unknown";
}

KeyFileStatus load_key_file(const std::string& path, KeyRing& ring, std::string* error) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    set_error(error, "no key file at " + path + " (create one with 'gnd keygen')");
    return KeyFileStatus::kMissing;
  }
  if ((st.st_mode & 077) != 0) {
    set_error(error, "key file " + path + " is accessible by group/other; run chmod 600");
    return KeyFileStatus::kBadPermissions;
  }
  std::ifstream in(path);
  if (!in) {
    set_error(error, "cannot read key file " + path);
    return KeyFileStatus::kIoError;
  }
  std::string line;
  std::size_t line_no = 0;
  std::size_t loaded = 0;
  while (line_no < kMaxKeyFileLines && std::getline(in, line)) {
    ++line_no;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Key key;
    if (!parse_key_line(line, key)) {
      set_error(error, path + ":" + std::to_string(line_no) +
                           ": expected '<key_id> <64 hex digits>'");
      return KeyFileStatus::kMalformed;
    }
    if (!ring.add(key)) {
      set_error(error, path + ":" + std::to_string(line_no) + ": duplicate key id or too many keys");
      return KeyFileStatus::kMalformed;
    }
    ++loaded;
  }
  if (loaded == 0) {
    set_error(error, "key file " + path + " holds no key");
    return KeyFileStatus::kMalformed;
  }
  return KeyFileStatus::kOk;
}

KeyFileStatus create_key_file(const std::string& path, std::uint16_t key_id, std::string* error) {
  if (!crypto_init()) {
    set_error(error, "libsodium failed to initialise");
    return KeyFileStatus::kIoError;
  }
  if (!make_parent_dirs(path)) {
    set_error(error, "cannot create the folder for " + path);
    return KeyFileStatus::kIoError;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    if (errno == EEXIST) {
      set_error(error, "refusing to overwrite existing key file " + path);
      return KeyFileStatus::kExists;
    }
    set_error(error, "cannot create key file " + path + ": " + std::strerror(errno));
    return KeyFileStatus::kIoError;
  }
  std::uint8_t raw[kKeyBytes];
  randombytes_buf(raw, sizeof raw);
  std::string text = "# quadfsw command key: <key_id> <hex>. Keep secret, mode 0600.\n";
  text += std::to_string(key_id) + " ";
  static const char kHex[] = "0123456789abcdef";
  for (std::uint8_t b : raw) {
    text += kHex[b >> 4];
    text += kHex[b & 0xF];
  }
  text += "\n";
  sodium_memzero(raw, sizeof raw);
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                  ::fsync(fd) == 0;
  sodium_memzero(&text[0], text.size());
  if (::close(fd) != 0 || !ok) {
    set_error(error, "cannot write key file " + path);
    return KeyFileStatus::kIoError;
  }
  return KeyFileStatus::kOk;
}

KeyFileStatus load_or_create_dev_key(const std::string& path, KeyRing& ring, std::string* error) {
  KeyFileStatus s = load_key_file(path, ring, error);
  if (s != KeyFileStatus::kMissing) return s;
  s = create_key_file(path, 1, error);
  if (s != KeyFileStatus::kOk && s != KeyFileStatus::kExists) return s;
  return load_key_file(path, ring, error);
}

std::string expand_home(const std::string& path) {
  if (path.rfind("~/", 0) != 0) return path;
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr ? home : "/tmp") + path.substr(1);
}

std::string default_key_path() {
  const char* env = std::getenv("QUADFSW_KEY_FILE");
  if (env != nullptr && env[0] != '\0') return env;
  return data_dir() + "/dev.key";
}

std::string default_flight_counter_path() { return data_dir() + "/ci_last_counter"; }
std::string default_ground_counter_path() { return data_dir() + "/gnd_next_counter"; }

bool crypto_init() { return sodium_init() >= 0; }

void compute_mac(const Key& key, const std::uint8_t header8[8], const std::uint8_t* args,
                 std::size_t args_len, std::uint16_t key_id, std::uint64_t counter,
                 std::uint8_t out_mac[kMacBytes]) {
  std::uint8_t head[8];
  std::memcpy(head, header8, sizeof head);
  head[7] = 0;  // checksum byte: computed after the MAC, so it cannot be inside it
  std::uint8_t tail[10];
  fsw::store_be16(tail, key_id);
  fsw::store_be64(tail + 2, counter);
  crypto_auth_hmacsha256_state st;
  crypto_auth_hmacsha256_init(&st, key.bytes.data(), key.bytes.size());
  crypto_auth_hmacsha256_update(&st, head, sizeof head);
  if (args_len > 0) crypto_auth_hmacsha256_update(&st, args, args_len);
  crypto_auth_hmacsha256_update(&st, tail, sizeof tail);
  crypto_auth_hmacsha256_final(&st, out_mac);
}

bool mac_equal(const std::uint8_t a[kMacBytes], const std::uint8_t b[kMacBytes]) {
  return sodium_memcmp(a, b, kMacBytes) == 0;
}

bool CounterFile::load(std::uint64_t& value) const {
  value = 0;
  std::ifstream in(path_);
  if (!in) {
    struct stat st {};
    return ::stat(path_.c_str(), &st) != 0 && errno == ENOENT;
  }
  unsigned long long v = 0;
  if (!(in >> v)) return false;
  value = v;
  return true;
}

bool CounterFile::store(std::uint64_t value, bool durable) const {
  if (!make_parent_dirs(path_)) return false;
  const std::string tmp = path_ + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) return false;
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%llu\n", static_cast<unsigned long long>(value));
  const bool ok = n > 0 && ::write(fd, buf, static_cast<std::size_t>(n)) == n && (!durable || ::fsync(fd) == 0);
  if (::close(fd) != 0 || !ok) return false;
  return std::rename(tmp.c_str(), path_.c_str()) == 0;
}

bool CounterPersister::start(const CounterFile* file, bool durable) {
  stop();
  file_ = file;
  durable_ = durable;
  stopping_ = false;
  has_pending_ = false;
  try {
    thread_ = std::thread(&CounterPersister::run, this);
  } catch (...) {
    return false;
  }
  return true;
}

void CounterPersister::request(std::uint64_t value) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!has_pending_ || value > pending_) pending_ = value;
    has_pending_ = true;
  }
  cv_.notify_one();
}

void CounterPersister::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

void CounterPersister::run() {
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    cv_.wait(lock, [this] { return has_pending_ || stopping_; });
    if (has_pending_) {
      const std::uint64_t value = pending_;
      has_pending_ = false;
      lock.unlock();  // never hold the lock across file I/O: request() must stay cheap
      if (file_ == nullptr || !file_->store(value, durable_)) {
        ++failures_;
      } else {
        ++writes_;
      }
      lock.lock();
      continue;
    }
    if (stopping_) return;
  }
}

}  // namespace ci

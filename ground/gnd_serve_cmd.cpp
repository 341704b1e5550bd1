#include "gnd_serve_cmd.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <thread>

#include "ci_auth.hpp"
#include "gnd_console.hpp"

extern char** environ;

namespace gnd {

namespace {

std::string utc_now_text() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const long ms = static_cast<long>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03ldZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

// A free loopback UDP port for a child's listener (the kernel picks it; the child binds it
// a moment later).
std::uint16_t free_loopback_port() {
  plat::UdpSocket s;
  plat::Endpoint ep;
  if (!plat::Endpoint::parse("127.0.0.1", 0, ep) || s.open(ep, false) != plat::NetStatus::kOk) return 0;
  return s.local_port();
}

void make_parent_dirs(const std::string& path) {
  for (std::size_t slash = path.find('/', 1); slash != std::string::npos; slash = path.find('/', slash + 1)) {
    ::mkdir(path.substr(0, slash).c_str(), 0700);
  }
}

}  // namespace

const char* verdict_name(int exit_status) {
  switch (exit_status) {
    case 0: return "ACCEPTED";
    case 1: return "REJECTED";
    case 2: return "NOT SENT";
    case 3: return "NOT CONFIRMED";
    default: return "FAILED";
  }
}

std::string verdict_text(const std::string& output) {
  std::string last;
  std::size_t start = 0;
  while (start < output.size()) {
    std::size_t nl = output.find('\n', start);
    if (nl == std::string::npos) nl = output.size();
    const std::string line = output.substr(start, nl - start);
    start = nl + 1;
    if (line.empty()) continue;
    if (line.rfind("ACCEPTED", 0) == 0 || line.rfind("REJECTED", 0) == 0 || line.rfind("NOT CONFIRMED", 0) == 0 ||
        line.rfind("gnd cmd:", 0) == 0 || line.rfind("gnd table:", 0) == 0) {
      return line;
    }
    last = line;
  }
  return last;
}

CommandRunner::CommandRunner(const LinkOptions& link, std::string gnd_exe, std::string log_path,
                             std::function<void(const std::string&)> result)
    : link_(link), exe_(std::move(gnd_exe)), log_path_(std::move(log_path)), result_(std::move(result)) {
  (void)relay_tx_.open(plat::Endpoint::any(0), false);
}

CommandRunner::~CommandRunner() {
  // Children end on their own within their confirmation timeouts; wait for their threads.
  const auto limit = std::chrono::steady_clock::now() + std::chrono::duration<double>(2 * link_.timeout_s + 15);
  while (running_.load() > 0 && std::chrono::steady_clock::now() < limit) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

bool CommandRunner::append_log(const std::string& line) {
  make_parent_dirs(log_path_);
  std::ofstream out(log_path_, std::ios::app);
  out << line << "\n";
  return static_cast<bool>(out);
}

std::uint32_t CommandRunner::start(const CommandRequest& req, std::string& error) {
  std::size_t slot = kMaxInFlight;
  std::uint32_t id = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (std::size_t i = 0; i < kMaxInFlight; ++i) {
      if (!slots_[i].used) {
        slot = i;
        break;
      }
    }
    if (slot == kMaxInFlight) {
      error = "too many commands in flight (" + std::to_string(kMaxInFlight) + "); wait for a verdict";
      return 0;
    }
    const std::uint16_t port = free_loopback_port();
    if (port == 0) {
      error = "no free loopback port for the confirmation listener";
      return 0;
    }
    slots_[slot].used = true;
    slots_[slot].port = port;
    id = next_id_++;
  }
  if (!append_log(utc_now_text() + "  id=" + std::to_string(id) + "  who=" + json_string(req.who) + "  " +
                  req.summary + "  REQUESTED")) {
    std::lock_guard<std::mutex> lock(mu_);
    slots_[slot].used = false;
    error = "cannot write the command log " + log_path_ + "; nothing sent";
    return 0;
  }
  ++running_;
  std::thread(&CommandRunner::run, this, id, req, slot).detach();
  return id;
}

void CommandRunner::relay(const std::uint8_t* p, std::size_t len) {
  std::uint16_t ports[kMaxInFlight];
  std::size_t n = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    for (const Slot& s : slots_) {
      if (s.used) ports[n++] = s.port;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    plat::Endpoint to;
    if (plat::Endpoint::parse("127.0.0.1", ports[i], to)) (void)relay_tx_.send_to(to, p, len);
  }
}

void CommandRunner::finish(std::uint32_t id, const CommandRequest& req, const std::string& state,
                           const std::string& text, bool log_it) {
  const std::string at = utc_now_text();
  if (log_it) (void)append_log(at + "  id=" + std::to_string(id) + "  who=" + json_string(req.who) + "  " + req.summary + "  " +
                   state + "  " + text);
  const std::string msg = "{\"k\":\"c\",\"id\":" + std::to_string(id) + ",\"at\":" + json_string(at) +
                          ",\"who\":" + json_string(req.who) + ",\"what\":" + json_string(req.summary) +
                          ",\"state\":" + json_string(state) + ",\"text\":" + json_string(text) + "}";
  {
    std::lock_guard<std::mutex> lock(mu_);
    history_.push_back(msg);
    if (history_.size() > 100) history_.erase(history_.begin());
  }
  result_(msg);
}

void CommandRunner::run(std::uint32_t id, CommandRequest req, std::size_t slot) {
  std::uint16_t port = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    port = slots_[slot].port;
  }
  std::vector<std::string> args = {exe_, "--host", link_.host, "--cmd-port", std::to_string(link_.cmd_port),
                                   "--tlm-port", std::to_string(port), "--timeout", std::to_string(link_.timeout_s)};
  if (!link_.key_file.empty()) args.insert(args.end(), {"--key", link_.key_file});
  if (!link_.counter_file.empty()) args.insert(args.end(), {"--counter-file", link_.counter_file});
  args.insert(args.end(), req.argv.begin(), req.argv.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  // The child listens on loopback only (its relay port): no GND_LISTEN_ADDRESS.
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "GND_LISTEN_ADDRESS=", 19) != 0) envp.push_back(*e);
  }
  envp.push_back(nullptr);

  std::string output, state, text;
  int fds[2] = {-1, -1};
  pid_t pid = -1;
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    state = "FAILED";
    text = std::string("pipe: ") + std::strerror(errno);
  } else {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
    const int rc = posix_spawn(&pid, exe_.c_str(), &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    ::close(fds[1]);
    if (rc != 0) {
      state = "FAILED";
      text = std::string("cannot start ") + exe_ + ": " + std::strerror(rc);
      pid = -1;
    }
  }
  if (pid > 0) {
    finish(id, req, "SENDING", "waiting for the target's housekeeping, then send and confirm", false);
    // The child bounds itself (two timeouts); this bound only guards against a hung child.
    const auto limit = std::chrono::steady_clock::now() + std::chrono::duration<double>(2 * link_.timeout_s + 10);
    char buf[4096];
    bool open = true;
    while (open && std::chrono::steady_clock::now() < limit) {
      pollfd pfd{fds[0], POLLIN, 0};
      if (::poll(&pfd, 1, 200) <= 0) continue;
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n <= 0) {
        open = false;
      } else if (output.size() < 65536) {
        output.append(buf, static_cast<std::size_t>(n));
      }
    }
    if (open) ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 255;
    state = open ? "FAILED" : verdict_name(code);
    text = open ? "no verdict from gnd within its timeouts (killed)" : verdict_text(output);
  }
  if (fds[0] >= 0) ::close(fds[0]);
  {
    std::lock_guard<std::mutex> lock(mu_);
    slots_[slot].used = false;
  }
  finish(id, req, state, text, true);
  --running_;
}

std::string CommandRunner::history_json() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::string o = "[";
  for (std::size_t i = 0; i < history_.size(); ++i) o += (i ? "," : "") + history_[i];
  return o + "]";
}

}  // namespace gnd

// The console's commanding: every command or table operation from the page runs as a
// child `gnd cmd` / `gnd table` process -- the very sign / send / confirm path of the
// terminal tool -- with the telemetry the console receives relayed to the child's own
// loopback port. The command key is read by that child on this machine; nothing of it
// goes to the browser. Every request is appended to the command log with who and when.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <plat/udp_socket.hpp>

#include "gnd_tool.hpp"

namespace gnd {

struct CommandRequest {
  std::string who;                 // operator name typed on the page, plus the client address
  std::vector<std::string> argv;   // after the global options: {"cmd","CI.NOOP"} / {"table","load",...}
  std::string summary;             // "CI.NOOP" / "table load to staging/to.toml"
};

class CommandRunner {
 public:
  static constexpr std::size_t kMaxInFlight = 4;
  // result(json) is called for every state change ("sent", then the verdict).
  CommandRunner(const LinkOptions& link, std::string gnd_exe, std::string log_path,
                std::function<void(const std::string&)> result);
  ~CommandRunner();
  // Starts the request; returns its id (> 0), or 0 with error set (too many in flight,
  // cannot start the child).
  std::uint32_t start(const CommandRequest& req, std::string& error);
  // Called by the ingest thread for every datagram: copies it to each child's port.
  void relay(const std::uint8_t* p, std::size_t len);
  // Recent results as a JSON array (newest last).
  std::string history_json() const;
  const std::string& log_path() const { return log_path_; }

 private:
  struct Slot {
    bool used = false;
    std::uint16_t port = 0;
  };
  void run(std::uint32_t id, CommandRequest req, std::size_t slot);
  // Tells every page; log_it also appends the line to the command log (the verdict).
  void finish(std::uint32_t id, const CommandRequest& req, const std::string& state, const std::string& text,
              bool log_it);
  bool append_log(const std::string& line);

  const LinkOptions link_;
  const std::string exe_;
  const std::string log_path_;
  std::function<void(const std::string&)> result_;
  mutable std::mutex mu_;
  Slot slots_[kMaxInFlight];
  std::vector<std::string> history_;
  std::uint32_t next_id_ = 1;
  plat::UdpSocket relay_tx_;
  std::atomic<int> running_{0};
};

// The verdict for a child's exit status: 0 ACCEPTED, 1 REJECTED, 2 NOT SENT (the command
// or its arguments were refused on the ground), 3 NOT CONFIRMED.
const char* verdict_name(int exit_status);
// The line of a child's output that carries its verdict (ACCEPTED:/REJECTED/NOT CONFIRMED/
// "gnd cmd: ..."), or its last non-empty line.
std::string verdict_text(const std::string& output);

}  // namespace gnd

// gnd serve: the browser operator console (docs/ground.md, "Operator console").
#pragma once

#include <cstdint>
#include <string>

#include <fsw/msg.hpp>

#include "gnd_tool.hpp"

namespace gnd {

struct ServeOptions {
  std::uint16_t port = 8080;
  std::string bind_address = "127.0.0.1";
  bool allow_remote = false;       // needed to bind anything but loopback
  std::string token_file;          // access token (required with allow_remote; optional on loopback)
  std::string replay_file;         // serve a recording instead of the live link (commanding off)
  std::string command_log;         // "" = ~/.local/share/quadfsw/console_commands.log
  std::size_t queue_depth = 8192;  // messages buffered per browser before drops
  std::size_t images_kept = 16;
  std::size_t events_kept = 500;
  std::size_t max_clients = 8;
  double duration_s = 0;           // 0 = until Ctrl-C (tests stop it after a while)
};

int cmd_serve(const fsw::MessageDictionary& dict, const LinkOptions& link, const ServeOptions& opt);

}  // namespace gnd

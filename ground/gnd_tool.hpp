// The ground tool's subcommands as plain functions (gnd_main.cpp only parses arguments).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <fsw/command_ref.hpp>
#include <fsw/event.hpp>
#include <fsw/msg.hpp>
#include <plat/udp_socket.hpp>

#include "gnd_tlm_view.hpp"

namespace gnd {

struct LinkOptions {
  std::string host = "127.0.0.1";   // flight computer (command ingest)
  std::uint16_t cmd_port = 1234;
  std::uint16_t tlm_port = 1235;    // where telemetry arrives on this machine
  std::string key_file;             // "" = ci::default_key_path()
  std::string counter_file;         // "" = ci::default_ground_counter_path()
  bool unsigned_cmd = false;        // bench only: send a plain cFS command without a trailer
  bool create_dev_key = true;       // sim/bench: create the development key on first use
  double timeout_s = 3.0;
};

// Binds the telemetry listener on 127.0.0.1:opt.tlm_port (GND_LISTEN_ADDRESS overrides the
// address), without SO_REUSEADDR so no second listener can steal packets.
bool open_listener(const LinkOptions& o, plat::UdpSocket& s, std::string& error);

// Fills dict with every message of the flight configuration (the apps' own descriptions).
void build_dictionary(fsw::MessageDictionary& dict);

int cmd_dict(const fsw::MessageDictionary& dict);
int cmd_keygen(const LinkOptions& opt, std::uint16_t key_id);
int cmd_send(const fsw::MessageDictionary& dict, const LinkOptions& opt, const std::string& name,
             const std::vector<std::string>& args, bool wait);
// gnd tlm's view: which packets and fields, compact (default) or one field per line.
struct TlmView {
  TlmFilter filter;
  bool full = false;
  std::size_t width_chars = 110;
};
int cmd_tlm(const fsw::MessageDictionary& dict, const LinkOptions& opt, bool events_only, double duration_s,
            const TlmView& view);
int cmd_record(const LinkOptions& opt, const std::string& file, double duration_s);
int cmd_replay(const fsw::MessageDictionary& dict, const std::string& file, const std::string& to_host,
               std::uint16_t to_port, double speed, bool print);
int cmd_plot(const fsw::MessageDictionary& dict, const std::string& file, const std::vector<std::string>& fields,
             const std::string& out_dir);
int cmd_images(const fsw::MessageDictionary& dict, const LinkOptions& opt, const std::string& dir, double duration_s, const std::string& from_file);
int cmd_table(const fsw::MessageDictionary& dict, const LinkOptions& opt, const std::string& action,
              const std::string& app, const std::string& file);
// The command name (EXEC.TABLE_<ACTION>) and key=value arguments gnd table sends, from the
// command's fields in the dictionary. False if the dictionary has no such command.
bool table_command(const fsw::MessageDictionary& dict, const std::string& action, const std::string& app,
                   const std::string& file, std::string& name, std::vector<std::string>& args);

// What an event says about the command gnd sent (tagged sent, fsw/command_ref.hpp):
// -1 rejected (an ERROR or CRITICAL event naming it), 1 accepted (for EXEC.TABLE_ACTIVATE,
// table_activate: the executive's "activated" verdict naming it), 0 not a verdict on it
// (untagged, or tagged with another command).
int event_verdict(const fsw::CommandRef& sent, bool table_activate, const fsw::EventPacket& ev);

// Robustness test of the uplink: count malformed datagrams at rate_hz (0 = as fast as the
// socket takes them) to opt.host:opt.cmd_port. Returns 0 if every one was sent.
int cmd_flood(const LinkOptions& opt, std::uint32_t count, double rate_hz, std::uint32_t seed);

// Builds, signs (unless opt.unsigned_cmd) and returns the datagram for a command; used by
// cmd_send and by tests. error gets operator text on failure.
bool build_uplink(const fsw::MessageDictionary& dict, const LinkOptions& opt, const std::string& name,
                  const std::vector<std::string>& args, std::vector<std::uint8_t>& datagram, std::string& error);

}  // namespace gnd

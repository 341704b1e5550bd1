// gnd: the ground command and telemetry tool. See docs/ground.md.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "gnd_serve.hpp"
#include "gnd_tool.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gnd: quadfsw ground command and telemetry tool (docs/ground.md)"};
  app.require_subcommand(1);
  // Global options are accepted after the subcommand too (gnd cmd CI.NOOP --timeout 5):
  // subcommands created below inherit this and hand options they do not know to gnd.
  app.fallthrough();
  gnd::LinkOptions opt;
  app.add_option("--host", opt.host, "flight computer address (command ingest)")->capture_default_str();
  app.add_option("--cmd-port", opt.cmd_port, "command ingest UDP port")->capture_default_str();
  app.add_option("--tlm-port", opt.tlm_port, "telemetry UDP port to listen on")->capture_default_str();
  app.add_option("--key", opt.key_file, "key file (default $QUADFSW_KEY_FILE or ~/.local/share/quadfsw/dev.key)");
  app.add_option("--counter-file", opt.counter_file, "ground counter file (default ~/.local/share/quadfsw/gnd_next_counter)");
  app.add_option("--timeout", opt.timeout_s, "seconds to wait for confirmation")->capture_default_str();

  auto* dict_cmd = app.add_subcommand("dict", "print the command and telemetry dictionary as JSON");

  std::uint16_t key_id = 1;
  auto* keygen = app.add_subcommand("keygen", "create a new command key file (mode 0600)");
  keygen->add_option("--id", key_id, "key id")->capture_default_str();

  std::string cmd_name;
  std::vector<std::string> cmd_args;
  bool no_wait = false;
  auto* cmd = app.add_subcommand("cmd", "send APP.COMMAND key=value ... and wait for confirmation");
  cmd->add_option("command", cmd_name, "APP.COMMAND (see gnd dict)")->required();
  cmd->add_option("args", cmd_args, "key=value arguments");
  cmd->add_flag("--no-wait", no_wait, "do not wait for the command counter or an error event");
  cmd->add_flag("--unsigned", opt.unsigned_cmd, "bench only: no authentication trailer");
  cmd->add_flag("--no-dev-key{false}", opt.create_dev_key, "never create a development key");

  double duration = 0;
  gnd::TlmView view;
  std::vector<std::string> packet_patterns, field_patterns;
  auto* tlm = app.add_subcommand("tlm", "show live telemetry (latest value of each field) and events");
  tlm->add_option("--duration", duration, "seconds (0 = until Ctrl-C)");
  tlm->add_option("--packet", packet_patterns, "only packets matching this glob (CI.HK, 'AUTONOMY.*'); repeatable");
  tlm->add_option("--field", field_patterns, "only fields matching this glob (cmd_count, 'CI.HK.rej_*'); repeatable");
  tlm->add_flag("--full", view.full, "one field per line with units (default: compact)");
  tlm->add_option("--width", view.width_chars, "compact view line width")->capture_default_str()->check(CLI::Range(40, 1000));
  auto* events = app.add_subcommand("events", "show events only");
  events->add_option("--duration", duration, "seconds (0 = until Ctrl-C)");

  std::string file;
  auto* record = app.add_subcommand("record", "record the raw telemetry stream to FILE");
  record->add_option("file", file, "output file")->required();
  record->add_option("--duration", duration, "seconds (0 = until Ctrl-C)");

  std::string to_host = "127.0.0.1";
  std::uint16_t to_port = 1235;
  double speed = 1.0;
  bool print = false;
  auto* replay = app.add_subcommand("replay", "replay a recording onto a UDP port (or print it)");
  replay->add_option("file", file, "recording")->required();
  replay->add_option("--to-host", to_host, "destination address")->capture_default_str();
  replay->add_option("--to-port", to_port, "destination port")->capture_default_str();
  replay->add_option("--speed", speed, "time scale (0 = as fast as possible)")->capture_default_str();
  replay->add_flag("--print", print, "decode to stdout instead of sending");

  std::vector<std::string> fields;
  std::string out_dir = ".";
  auto* plot = app.add_subcommand("plot", "write PNG plots of fields over time from a recording");
  plot->add_option("file", file, "recording")->required();
  plot->add_option("fields", fields, "PACKET.field, e.g. CI.HK.commands_accepted")->required();
  plot->add_option("--out", out_dir, "output folder")->capture_default_str();

  std::string dir, from_file;
  auto* images = app.add_subcommand("images", "save downlinked diagnostic images into DIR");
  images->add_option("dir", dir, "output folder")->required();
  images->add_option("--duration", duration, "seconds (0 = until Ctrl-C)");
  images->add_option("--from", from_file, "read a recording instead of the live link");

  std::string action, table_app, table_file;
  auto* table = app.add_subcommand("table", "table load APP FILE | activate APP | dump APP [FILE]");
  table->add_option("action", action, "load, activate or dump")->required()->check(CLI::IsMember({"load", "activate", "dump"}));
  table->add_option("app", table_app, "app name")->required();
  table->add_option("file", table_file, "table file on the flight computer");

  std::uint32_t flood_count = 100000;
  double flood_rate_hz = 20000;
  std::uint32_t flood_seed = 1;
  auto* flood = app.add_subcommand("flood", "robustness test: send malformed datagrams to command ingest");
  flood->add_option("--count", flood_count, "datagrams to send")->capture_default_str()->check(CLI::Range(1u, 100000000u));
  flood->add_option("--rate", flood_rate_hz, "datagrams per second (0 = as fast as possible)")
      ->capture_default_str()->check(CLI::Range(0.0, 10000000.0));
  flood->add_option("--seed", flood_seed, "random seed")->capture_default_str();

  gnd::ServeOptions serve_opt;
  auto* serve = app.add_subcommand("serve", "browser operator console on http://127.0.0.1:PORT (docs/ground.md)");
  serve->add_option("--port", serve_opt.port, "HTTP port")->capture_default_str();
  serve->add_option("--bind", serve_opt.bind_address, "address to serve on (beyond loopback needs --allow-remote)")
      ->capture_default_str();
  serve->add_flag("--allow-remote", serve_opt.allow_remote, "allow a non-loopback --bind (an access token is then required)");
  serve->add_option("--token-file", serve_opt.token_file, "access token file (first line; default with --allow-remote: a new random token)");
  serve->add_option("--replay", serve_opt.replay_file, "serve a recording (gnd record) with a time slider; commanding off");
  serve->add_option("--command-log", serve_opt.command_log, "command log (default ~/.local/share/quadfsw/console_commands.log)");
  serve->add_option("--queue-depth", serve_opt.queue_depth, "messages buffered per browser before drops")
      ->capture_default_str()->check(CLI::Range(16, 1000000));
  serve->add_option("--images", serve_opt.images_kept, "diagnostic images kept for scrubbing")
      ->capture_default_str()->check(CLI::Range(1, 256));
  serve->add_option("--duration", serve_opt.duration_s, "seconds (0 = until Ctrl-C)");

  CLI11_PARSE(app, argc, argv);
  for (const std::string& p : packet_patterns) view.filter.add_packet_pattern(p);
  for (const std::string& p : field_patterns) view.filter.add_field_pattern(p);
  // The flood needs no dictionary (and must start quickly next to a running flight).
  if (*flood) return gnd::cmd_flood(opt, flood_count, flood_rate_hz, flood_seed);

  // The dictionary is large (fixed capacity); keep it off the stack.
  std::unique_ptr<fsw::MessageDictionary> dict(new fsw::MessageDictionary());
  gnd::build_dictionary(*dict);

  if (*dict_cmd) return gnd::cmd_dict(*dict);
  if (*keygen) return gnd::cmd_keygen(opt, key_id);
  if (*cmd) return gnd::cmd_send(*dict, opt, cmd_name, cmd_args, !no_wait);
  if (*tlm) return gnd::cmd_tlm(*dict, opt, false, duration, view);
  if (*events) return gnd::cmd_tlm(*dict, opt, true, duration, view);
  if (*serve) return gnd::cmd_serve(*dict, opt, serve_opt);
  if (*record) return gnd::cmd_record(opt, file, duration);
  if (*replay) return gnd::cmd_replay(*dict, file, to_host, to_port, speed, print);
  if (*plot) return gnd::cmd_plot(*dict, file, fields, out_dir);
  if (*images) return gnd::cmd_images(*dict, opt, dir, duration, from_file);
  if (*table) {
    if (action == "load" && table_file.empty()) {
      std::fprintf(stderr, "gnd table load: needs APP and FILE\n");
      return 2;
    }
    return gnd::cmd_table(*dict, opt, action, table_app, table_file);
  }
  return 0;
}

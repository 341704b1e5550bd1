// Which command an event is about: message id, function code and the CCSDS sequence count
// the sender put in the primary header. Every rejection of a command (the app base's
// dispatch checks, an app's own refusal, ci's uplink checks) and the executive's verdict on a
// table activation start their event text with this tag, e.g.
//   "[0x1880 fc 0 seq 9321] command rejected: unknown function code 0"
// so the ground can match a verdict to the command it sent and to nothing else (gnd cmd
// stamps a fresh sequence count on each command it sends).
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/msg.hpp"

namespace fsw {

struct CommandRef {
  MsgId mid = 0;
  std::uint8_t function_code = 0;
  std::uint16_t sequence = 0;  // 14-bit CCSDS sequence count
  bool operator==(const CommandRef& o) const {
    return mid == o.mid && function_code == o.function_code && sequence == o.sequence;
  }
  bool operator!=(const CommandRef& o) const { return !(*this == o); }
};

// Longest tag format_command_ref() writes, without the terminating NUL.
constexpr std::size_t kCommandRefTextMax = 26;

// The reference of a command packet; false if len is shorter than a command header.
bool command_ref_of(const void* packet, std::size_t len, CommandRef& out);
// Writes "[0x1880 fc 0 seq 9321] " into out (NUL-terminated). Returns the characters
// written, 0 if cap is too small.
std::size_t format_command_ref(const CommandRef& ref, char* out, std::size_t cap);
// Reads a tag at the start of text; false if text does not start with a well-formed one.
bool parse_command_ref(const char* text, CommandRef& out);

}  // namespace fsw

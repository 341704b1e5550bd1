// CCSDS space packets as cFS uses them, plus the message dictionary.
//
// Layout (all multi-byte header fields big-endian):
//   primary header, 6 bytes:
//     word 0: version(3)=0 | type(1) | sec-hdr flag(1) | APID(11)   -- the "stream id"
//     word 1: sequence flags(2)=0b11 | sequence count(14)
//     word 2: packet data length = total length - 7
//   command secondary header, 2 bytes: function code (7 bits), checksum byte
//     checksum: 0xFF XOR every byte of the packet; a valid packet XORs to 0.
//   telemetry secondary header, 6 bytes: seconds (4, BE), subseconds (2, BE, 1/65536 s),
//     followed by 4 bytes of padding so payloads start 8-aligned at byte 16 (as cFE does).
//
// Message id (cFS v1 style): the stream id word with version 0, i.e. 0x1800|APID for
// commands and 0x0800|APID for telemetry.
//
// Payload fields are host byte order (little-endian on every target we fly). The dictionary
// records that, so the ground tool decodes the same way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace fsw {

using MsgId = std::uint16_t;

constexpr std::size_t kPrimaryHeaderSize = 6;
constexpr std::size_t kCmdHeaderSize = 8;   // primary + function code + checksum
constexpr std::size_t kTlmHeaderSize = 16;  // primary + 6-byte time + 4 pad
constexpr std::size_t kMaxPacketSize = 1024;  // largest packet the bus carries
constexpr std::uint16_t kApidMask = 0x07FF;

constexpr MsgId make_cmd_mid(std::uint16_t apid) { return static_cast<MsgId>(0x1800u | (apid & kApidMask)); }
constexpr MsgId make_tlm_mid(std::uint16_t apid) { return static_cast<MsgId>(0x0800u | (apid & kApidMask)); }
constexpr bool mid_is_cmd(MsgId mid) { return (mid & 0x1000u) != 0; }
constexpr std::uint16_t mid_apid(MsgId mid) { return static_cast<std::uint16_t>(mid & kApidMask); }
// Message ids are dense in [0, kMaxMsgId]: the bus indexes routing tables by id.
constexpr MsgId kMaxMsgId = 0x1FFF;

// Header structs are plain byte arrays so a packet struct has no padding surprises and
// can be copied with memcpy. Accessors below do the big-endian conversions.
struct PrimaryHeader {
  std::uint8_t stream_id[2];
  std::uint8_t sequence[2];
  std::uint8_t length[2];
};
static_assert(sizeof(PrimaryHeader) == 6, "CCSDS primary header is 6 bytes");

struct CmdHeader {
  PrimaryHeader pri;
  std::uint8_t function_code;
  std::uint8_t checksum;
};
static_assert(sizeof(CmdHeader) == kCmdHeaderSize, "command header is 8 bytes");

struct alignas(8) TlmHeader {
  PrimaryHeader pri;
  std::uint8_t seconds[4];
  std::uint8_t subseconds[2];
  std::uint8_t spare[4];
};
static_assert(sizeof(TlmHeader) == kTlmHeaderSize, "telemetry header is 16 bytes");

// ---- Raw header access on byte buffers (len-checked by callers) ----
MsgId get_msg_id(const void* packet);
// Total packet length in bytes from the header (data length + 7).
std::size_t get_total_length(const void* packet);
std::uint16_t get_sequence(const void* packet);
void set_sequence(void* packet, std::uint16_t count);
bool set_total_length(void* packet, std::size_t total_len);  // false if < 7 or > 65542

// Zero the packet and write the primary header (and the sec-hdr flag). total_len includes
// all headers. Returns false if total_len is too small for the header type.
bool init_packet(void* packet, MsgId mid, std::size_t total_len);

// ---- Commands ----
std::uint8_t get_function_code(const void* packet);
void set_function_code(void* packet, std::uint8_t fc);
// Computes the cFS checksum over total_len bytes and stores it in the checksum byte.
void set_checksum(void* packet, std::size_t total_len);
bool checksum_valid(const void* packet, std::size_t total_len);

// ---- Telemetry time stamp (mission time, microseconds) ----
void set_timestamp_us(void* packet, std::uint64_t time_us);
std::uint64_t get_timestamp_us(const void* packet);  // subsecond resolution ~15.3 us

// Typed helpers: for packet structs that begin with CmdHeader / TlmHeader.
template <typename Pkt>
void init_tlm(Pkt& pkt, MsgId mid) {
  init_packet(&pkt, mid, sizeof(Pkt));
}
template <typename Pkt>
void init_cmd(Pkt& pkt, MsgId mid, std::uint8_t fc) {
  init_packet(&pkt, mid, sizeof(Pkt));
  set_function_code(&pkt, fc);
  set_checksum(&pkt, sizeof(Pkt));
}

// ---- Message dictionary: one definition per packet, read by docs and the ground tool ----
enum class FieldType : std::uint8_t { kU8, kI8, kU16, kI16, kU32, kI32, kU64, kI64, kF32, kF64, kChar };
const char* to_string(FieldType t);
constexpr std::size_t field_type_size(FieldType t) {
  switch (t) {
    case FieldType::kU8: case FieldType::kI8: case FieldType::kChar: return 1;
    case FieldType::kU16: case FieldType::kI16: return 2;
    case FieldType::kU32: case FieldType::kI32: case FieldType::kF32: return 4;
    case FieldType::kU64: case FieldType::kI64: case FieldType::kF64: return 8;
  }
  return 1;
}

struct FieldDesc {
  const char* name = "";
  FieldType type = FieldType::kU8;
  std::uint16_t offset = 0;   // byte offset from the start of the packet
  std::uint16_t count = 1;    // array length (kChar: string capacity)
  const char* unit = "";      // "" for dimensionless / counters
  const char* description = "";
  bool has_range = false;     // commands: the ground tool checks arguments against it
  double min = 0;
  double max = 0;
};

enum class MsgKind : std::uint8_t { kCommand, kTelemetry };

struct MessageDesc {
  const char* name = "";        // "APP.NAME", e.g. "HEARTBEAT.HK", "HEARTBEAT.NOOP"
  MsgId mid = 0;
  MsgKind kind = MsgKind::kTelemetry;
  std::uint8_t function_code = 0;  // commands only
  std::uint16_t size = 0;          // total packet bytes (fixed-size packets)
  const char* description = "";
  const FieldDesc* fields = nullptr;  // static array owned by the app
  std::uint16_t field_count = 0;
};

enum class DictStatus : std::uint8_t { kOk, kFull, kDuplicate, kBadDesc };

// Registry of every message the running configuration knows. Populated at start-up by each
// app's describe step; fixed capacity, never grows after construction.
class MessageDictionary {
 public:
  static constexpr std::size_t kCapacity = 512;
  DictStatus add(const MessageDesc& d);
  std::size_t size() const { return count_; }
  const MessageDesc& at(std::size_t i) const { return entries_[i]; }
  // Command: (mid, fc) pair; telemetry: mid only (fc ignored). nullptr if unknown.
  const MessageDesc* find(MsgId mid, std::uint8_t fc = 0) const;
  const MessageDesc* find_by_name(const char* name) const;
  // Every refused add() is counted and the last one remembered, so the executive can refuse
  // to start an app whose messages clash with another's (apps need not check each add()).
  std::size_t rejected_count() const { return rejected_; }
  const char* last_rejected_name() const { return last_rejected_name_; }
  DictStatus last_rejected_status() const { return last_rejected_status_; }

 private:
  DictStatus add_checked(const MessageDesc& d);
  MessageDesc entries_[kCapacity];
  std::size_t count_ = 0;
  std::size_t rejected_ = 0;
  const char* last_rejected_name_ = "";
  DictStatus last_rejected_status_ = DictStatus::kOk;
};
const char* to_string(DictStatus s);

// One call per message an app describes; fields is a static array owned by the app.
DictStatus add_message(MessageDictionary& dict, const char* name, MsgId mid, MsgKind kind,
                       std::uint8_t function_code, std::size_t size, const char* description,
                       const FieldDesc* fields, std::size_t field_count);
// A message without payload fields (no-argument commands).
inline DictStatus add_message(MessageDictionary& dict, const char* name, MsgId mid, MsgKind kind,
                              std::uint8_t function_code, std::size_t size, const char* description) {
  return add_message(dict, name, mid, kind, function_code, size, description, nullptr, 0);
}
// A static field array, counted by the compiler (no pointer overload takes this call, so
// the count cannot silently become 0).
template <std::size_t N>
DictStatus add_message(MessageDictionary& dict, const char* name, MsgId mid, MsgKind kind,
                       std::uint8_t function_code, std::size_t size, const char* description,
                       const FieldDesc (&fields)[N]) {
  return add_message(dict, name, mid, kind, function_code, size, description, fields, N);
}

// Writers for the ground dictionary (JSON) and docs/icd.md (markdown). Not flight path.
bool write_dictionary_json(const MessageDictionary& dict, const char* path);
bool write_dictionary_markdown(const MessageDictionary& dict, const char* path);

}  // namespace fsw

// Convenience for field lists: FSW_FIELD(Packet, member, type, unit, description)
#define FSW_FIELD(PKT, MEMBER, TYPE, UNIT, DESC) \
  ::fsw::FieldDesc { #MEMBER, ::fsw::FieldType::TYPE, static_cast<std::uint16_t>(offsetof(PKT, MEMBER)), \
                     static_cast<std::uint16_t>(sizeof(PKT::MEMBER) / ::fsw::field_type_size(::fsw::FieldType::TYPE)), \
                     UNIT, DESC, false, 0, 0 }
#define FSW_FIELD_RANGE(PKT, MEMBER, TYPE, UNIT, DESC, MIN, MAX) \
  ::fsw::FieldDesc { #MEMBER, ::fsw::FieldType::TYPE, static_cast<std::uint16_t>(offsetof(PKT, MEMBER)), \
                     static_cast<std::uint16_t>(sizeof(PKT::MEMBER) / ::fsw::field_type_size(::fsw::FieldType::TYPE)), \
                     UNIT, DESC, true, MIN, MAX }

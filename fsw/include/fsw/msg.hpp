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
#include <iterator>
#include <type_traits>
#include <utility>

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

// One member of a packet struct, as its declaration generated it (offsetof / sizeof).
enum class MemberKind : std::uint8_t {
  kHeader,   // the CCSDS header (and the HK common block's parent, never described itself)
  kField,    // described by exactly one FieldDesc of the same offset and size
  kStruct,   // a nested struct: described by FieldDescs of some of its members
  kPadding,  // spare bytes: in the struct, not in the dictionary
};
struct MemberDesc {
  const char* name = "";
  std::uint16_t offset = 0;
  std::uint16_t size = 0;
  MemberKind kind = MemberKind::kField;
};

// Why the field rows do not describe the members of a struct of `size` bytes (nullptr: they
// do). Members must tile the struct in order, with gaps only for alignment (< 8 bytes); every
// field lies inside one member, in order, without overlap; a kField member is exactly one
// field; a kStruct member holds at least one; header and padding members hold none.
// constexpr: each packet declaration checks itself at compile time, the dictionary at start-up.
constexpr const char* layout_error(const FieldDesc* fields, std::size_t field_count, const MemberDesc* members,
                                   std::size_t member_count, std::size_t size) {
  constexpr std::size_t kMaxAlignGap = 8;
  std::size_t end = 0;
  std::size_t f = 0;
  for (std::size_t m = 0; m < member_count; ++m) {
    const MemberDesc& md = members[m];
    if (md.offset < end || md.offset - end >= kMaxAlignGap) return "members do not tile the struct";
    end = md.offset + std::size_t{md.size};
    std::size_t inside = 0;
    std::size_t field_end = md.offset;
    for (; f < field_count && fields[f].offset < end; ++f) {
      const FieldDesc& fd = fields[f];
      const std::size_t bytes = field_type_size(fd.type) * fd.count;
      if (fd.offset < field_end || fd.offset + bytes > end || fd.count == 0) return "field outside its member or overlapping";
      if (md.kind == MemberKind::kField && (fd.offset != md.offset || bytes != md.size)) return "field size or offset differs from its member";
      field_end = fd.offset + bytes;
      ++inside;
    }
    if (md.kind == MemberKind::kField && inside != 1) return "a field member without exactly one field row";
    if (md.kind == MemberKind::kStruct && inside == 0) return "a struct member without a field row";
    if ((md.kind == MemberKind::kHeader || md.kind == MemberKind::kPadding) && inside != 0) return "a field row in a header or padding member";
  }
  if (f != field_count) return "a field row beyond the last member";
  if (end > size || size - end >= kMaxAlignGap) return "members do not reach the end of the struct";
  return nullptr;
}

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
  // Every member of the packet struct (from its declaration, FSW_*_PACKET below): the
  // dictionary checks the fields against them. nullptr only for a description written by hand.
  const MemberDesc* members = nullptr;
  std::uint16_t member_count = 0;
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
  // A copy of text in the dictionary's own storage, for names built at start-up (the common
  // commands' "<APP>.NOOP"), so they outlive the app that described them; nullptr when full.
  const char* store_name(const char* text);
  static constexpr std::size_t kNameStoreBytes = 4096;

 private:
  DictStatus add_checked(const MessageDesc& d);
  MessageDesc entries_[kCapacity];
  char name_store_[kNameStoreBytes] = {};
  std::size_t name_store_used_ = 0;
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

// ---- Packets declared once (the macros at the end of this header) ----

// The dictionary type of a member's element type.
template <class T>
constexpr FieldType field_type_of() {
  static_assert(std::is_arithmetic<T>::value && !std::is_same<T, bool>::value && sizeof(T) <= 8,
                "a packet field is a char, a fixed-width integer, float or double");
  if constexpr (std::is_same<T, char>::value) {
    return FieldType::kChar;
  } else if constexpr (std::is_floating_point<T>::value) {
    return sizeof(T) == 4 ? FieldType::kF32 : FieldType::kF64;
  } else if constexpr (std::is_signed<T>::value) {
    return sizeof(T) == 1 ? FieldType::kI8 : sizeof(T) == 2 ? FieldType::kI16 : sizeof(T) == 4 ? FieldType::kI32 : FieldType::kI64;
  } else {
    return sizeof(T) == 1 ? FieldType::kU8 : sizeof(T) == 2 ? FieldType::kU16 : sizeof(T) == 4 ? FieldType::kU32 : FieldType::kU64;
  }
}
template <class M>
using member_element_t = std::remove_cv_t<std::remove_all_extents_t<std::remove_reference_t<M>>>;

// The generated description of packet Pkt (found next to Pkt by argument-dependent lookup).
template <class Pkt>
using PacketDecl = decltype(fsw_packet_decl(static_cast<const Pkt*>(nullptr)));

template <class Decl>
constexpr bool packet_layout_ok() {
  return layout_error(Decl::kFields, Decl::kFieldCount, Decl::kMembers, Decl::kMemberCount, sizeof(typename Decl::P)) ==
         nullptr;
}

// Add a declared packet to the dictionary: its fields and members come from its declaration.
template <class Pkt>
DictStatus add_tlm(MessageDictionary& dict, const char* name, MsgId mid, const char* description) {
  static_assert(std::is_same<decltype(Pkt::hdr), TlmHeader>::value, "a telemetry packet starts with TlmHeader");
  using D = PacketDecl<Pkt>;
  return dict.add(MessageDesc{name, mid, MsgKind::kTelemetry, 0, static_cast<std::uint16_t>(sizeof(Pkt)), description,
                              D::kFieldCount ? D::kFields : nullptr, D::kFieldCount, D::kMembers, D::kMemberCount});
}
template <class Pkt>
DictStatus add_cmd(MessageDictionary& dict, const char* name, MsgId mid, std::uint8_t function_code,
                   const char* description) {
  static_assert(std::is_same<decltype(Pkt::hdr), CmdHeader>::value, "a command packet starts with CmdHeader");
  using D = PacketDecl<Pkt>;
  return dict.add(MessageDesc{name, mid, MsgKind::kCommand, function_code, static_cast<std::uint16_t>(sizeof(Pkt)),
                              description, D::kFieldCount ? D::kFields : nullptr, D::kFieldCount, D::kMembers,
                              D::kMemberCount});
}

// Writers for the ground dictionary (JSON) and docs/icd.md (markdown). Not flight path.
bool write_dictionary_json(const MessageDictionary& dict, const char* path);
bool write_dictionary_markdown(const MessageDictionary& dict, const char* path);

}  // namespace fsw

// ---- One declaration per packet ----
//
// A packet is one X-macro list in msg/<app>_msgs.hpp; each row is one member of the struct and
// (unless it is padding) one row of the dictionary, so docs/icd.md, the ground tool and the
// struct cannot disagree:
//
//   #define HEARTBEAT_BEAT_PACKET(F, A, R, P, M, D)
//     F(std::uint32_t, beat_number, "", "beat counter")
//     A(char, label, kLabelMax, "", "label from the table")
//   FSW_TLM_PACKET(BeatPacket, HEARTBEAT_BEAT_PACKET)
//   (each row but the last ends in a backslash: the list is one macro)
//
//   F(type, name, unit, description)                 a scalar field
//   A(type, name, count, unit, description)          an array field (char: a string of count bytes)
//   R(type, name, unit, min, max, description)       a command argument the ground checks against [min, max]
//   P(type, name, count)                             spare bytes: type name[count], not in the dictionary
//   M(type, name)                                    a nested struct member, described by D rows
//   D(name.member, unit, description)                a described member of the preceding M member
//
// FSW_TLM_PACKET(Name, LIST) starts the struct with fsw::TlmHeader hdr, FSW_CMD_PACKET with
// fsw::CmdHeader hdr, FSW_HK_PACKET (fsw/app.hpp) with the header and fsw::AppHkCommon common,
// whose rows it adds. Field types come from the member types (uint8..uint64, int8..int64,
// float32/64, char). Each declaration checks at compile time that its rows tile the struct
// (fsw::layout_error); register it with fsw::add_tlm<Name> / fsw::add_cmd<Name>.
#define FSW_MSG_M_F(type, name, unit, desc) type name;
#define FSW_MSG_M_A(type, name, n, unit, desc) type name[n];
#define FSW_MSG_M_R(type, name, unit, lo, hi, desc) type name;
#define FSW_MSG_M_P(type, name, n) type name[n];
#define FSW_MSG_M_M(type, name) type name;
#define FSW_MSG_M_D(path, unit, desc)
#define FSW_MSG_MEMBERS(LIST) LIST(FSW_MSG_M_F, FSW_MSG_M_A, FSW_MSG_M_R, FSW_MSG_M_P, FSW_MSG_M_M, FSW_MSG_M_D)

#define FSW_MSG_FIELD_ROW(path, unit, desc, ranged, lo, hi)                                              \
  ::fsw::FieldDesc{#path,                                                                              \
                   ::fsw::field_type_of<::fsw::member_element_t<decltype(std::declval<P&>().path)>>(), \
                   static_cast<std::uint16_t>(offsetof(P, path)),                                      \
                   static_cast<std::uint16_t>(sizeof(std::declval<P&>().path) /                        \
                                              sizeof(::fsw::member_element_t<decltype(std::declval<P&>().path)>)), \
                   unit, desc, ranged, lo, hi},
#define FSW_MSG_F_F(type, name, unit, desc) FSW_MSG_FIELD_ROW(name, unit, desc, false, 0, 0)
#define FSW_MSG_F_A(type, name, n, unit, desc) FSW_MSG_FIELD_ROW(name, unit, desc, false, 0, 0)
#define FSW_MSG_F_R(type, name, unit, lo, hi, desc) FSW_MSG_FIELD_ROW(name, unit, desc, true, lo, hi)
#define FSW_MSG_F_P(type, name, n)
#define FSW_MSG_F_M(type, name)
#define FSW_MSG_F_D(path, unit, desc) FSW_MSG_FIELD_ROW(path, unit, desc, false, 0, 0)
#define FSW_MSG_FIELDS(LIST) LIST(FSW_MSG_F_F, FSW_MSG_F_A, FSW_MSG_F_R, FSW_MSG_F_P, FSW_MSG_F_M, FSW_MSG_F_D)

#define FSW_MSG_MEMBER_ROW(name, kind) \
  ::fsw::MemberDesc{#name, static_cast<std::uint16_t>(offsetof(P, name)), static_cast<std::uint16_t>(sizeof(P::name)), kind},
#define FSW_MSG_L_F(type, name, unit, desc) FSW_MSG_MEMBER_ROW(name, ::fsw::MemberKind::kField)
#define FSW_MSG_L_A(type, name, n, unit, desc) FSW_MSG_MEMBER_ROW(name, ::fsw::MemberKind::kField)
#define FSW_MSG_L_R(type, name, unit, lo, hi, desc) FSW_MSG_MEMBER_ROW(name, ::fsw::MemberKind::kField)
#define FSW_MSG_L_P(type, name, n) FSW_MSG_MEMBER_ROW(name, ::fsw::MemberKind::kPadding)
#define FSW_MSG_L_M(type, name) FSW_MSG_MEMBER_ROW(name, ::fsw::MemberKind::kStruct)
#define FSW_MSG_L_D(path, unit, desc)
#define FSW_MSG_LAYOUT(LIST) LIST(FSW_MSG_L_F, FSW_MSG_L_A, FSW_MSG_L_R, FSW_MSG_L_P, FSW_MSG_L_M, FSW_MSG_L_D)

// The struct, its description (Name##Decl: kFields, kMembers) and the lookup hook.
#define FSW_MSG_PACKET(NAME, HEAD_MEMBERS, HEAD_FIELDS, HEAD_LAYOUT, LIST)                                  \
  struct NAME {                                                                                            \
    HEAD_MEMBERS                                                                                           \
    FSW_MSG_MEMBERS(LIST)                                                                                  \
  };                                                                                                       \
  struct NAME##Decl {                                                                                      \
    using P = NAME;                                                                                        \
    static constexpr ::fsw::FieldDesc kFields[] = {HEAD_FIELDS FSW_MSG_FIELDS(LIST)::fsw::FieldDesc{}};    \
    static constexpr std::uint16_t kFieldCount = static_cast<std::uint16_t>(std::size(kFields) - 1);       \
    static constexpr ::fsw::MemberDesc kMembers[] = {HEAD_LAYOUT FSW_MSG_LAYOUT(LIST)};                    \
    static constexpr std::uint16_t kMemberCount = static_cast<std::uint16_t>(std::size(kMembers));         \
  };                                                                                                       \
  static_assert(::fsw::packet_layout_ok<NAME##Decl>(), #NAME ": dictionary rows do not tile the struct"); \
  NAME##Decl fsw_packet_decl(const NAME*)

#define FSW_MSG_HEAD_LAYOUT ::fsw::MemberDesc{"hdr", 0, static_cast<std::uint16_t>(sizeof(P::hdr)), ::fsw::MemberKind::kHeader},
#define FSW_TLM_PACKET(NAME, LIST) \
  FSW_MSG_PACKET(NAME, ::fsw::TlmHeader hdr;, , FSW_MSG_HEAD_LAYOUT, LIST)
#define FSW_CMD_PACKET(NAME, LIST) \
  FSW_MSG_PACKET(NAME, ::fsw::CmdHeader hdr;, , FSW_MSG_HEAD_LAYOUT, LIST)
// A command without arguments.
#define FSW_MSG_NO_ROWS(F, A, R, P, M, D)
#define FSW_CMD_NO_ARGS(NAME) FSW_CMD_PACKET(NAME, FSW_MSG_NO_ROWS)

// Hand-written dictionary rows, for tests that build a message description by hand (the
// dictionary's own checks, the ground tool's decoder on made-up packets). Flight code declares
// its packets once instead (FSW_TLM_PACKET / FSW_CMD_PACKET, fsw/msg.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/msg.hpp"

// FSW_FIELD(Packet, member, type, unit, description)
#define FSW_FIELD(PKT, MEMBER, TYPE, UNIT, DESC) \
  ::fsw::FieldDesc { #MEMBER, ::fsw::FieldType::TYPE, static_cast<std::uint16_t>(offsetof(PKT, MEMBER)), \
                     static_cast<std::uint16_t>(sizeof(PKT::MEMBER) / ::fsw::field_type_size(::fsw::FieldType::TYPE)), \
                     UNIT, DESC, false, 0, 0 }
#define FSW_FIELD_RANGE(PKT, MEMBER, TYPE, UNIT, DESC, MIN, MAX) \
  ::fsw::FieldDesc { #MEMBER, ::fsw::FieldType::TYPE, static_cast<std::uint16_t>(offsetof(PKT, MEMBER)), \
                     static_cast<std::uint16_t>(sizeof(PKT::MEMBER) / ::fsw::field_type_size(::fsw::FieldType::TYPE)), \
                     UNIT, DESC, true, MIN, MAX }

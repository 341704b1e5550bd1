#include "gnd_segment.hpp"

#include <cstring>
#include <initializer_list>

#include "gnd_codec.hpp"

namespace gnd {

namespace {

// Finds a field by any of its accepted names; -1 if none.
int field_index(const fsw::MessageDesc& d, std::initializer_list<const char*> names) {
  for (std::uint16_t i = 0; i < d.field_count; ++i) {
    for (const char* n : names) {
      if (std::strcmp(d.fields[i].name, n) == 0) return i;
    }
  }
  return -1;
}

}  // namespace

bool segment_from_packet(const fsw::MessageDesc& d, const std::uint8_t* p, std::size_t len, to::SegmentView& v) {
  const int id = field_index(d, {"image_id"});
  const int idx = field_index(d, {"segment_index", "segment"});
  const int cnt = field_index(d, {"segment_count"});
  const int tot = field_index(d, {"image_bytes", "total_bytes"});
  const int nb = field_index(d, {"data_bytes", "bytes"});
  if (id < 0 || idx < 0 || cnt < 0 || tot < 0 || nb < 0 || len != d.size) return false;
  double f[5];
  const int which[5] = {id, idx, cnt, tot, nb};
  for (int i = 0; i < 5; ++i) {
    if (!read_field(d, p, len, d.fields[which[i]].name, f[i])) return false;
  }
  const int data = field_index(d, {"data"});
  // Without a described data field the bytes follow the u16 count and a u16 spare.
  const std::size_t data_offset = data >= 0 ? d.fields[data].offset : d.fields[nb].offset + 4u;
  if (data_offset >= len) return false;
  v.image_id = static_cast<std::uint32_t>(f[0]);
  v.segment_index = static_cast<std::uint16_t>(f[1]);
  v.segment_count = static_cast<std::uint16_t>(f[2]);
  v.image_bytes = static_cast<std::uint32_t>(f[3]);
  v.data_bytes = static_cast<std::uint16_t>(f[4]);
  v.segment_capacity = data >= 0 ? d.fields[data].count : len - data_offset;
  v.data = p + data_offset;
  return v.data_bytes <= len - data_offset;
}

}  // namespace gnd

// Fixed byte-order loads and stores on byte buffers: the one place wire formats turn
// integers into bytes and back. CCSDS headers and the command authentication trailer are
// big-endian; the pose and camera UDP formats are little-endian (docs/icd.md, docs/operations.md).
// Callers check the buffer length first; these only read or write the bytes named.
#pragma once

#include <cstdint>
#include <cstring>

namespace fsw {

template <typename U>
inline void store_be(std::uint8_t* p, U v) {
  for (int i = static_cast<int>(sizeof(U)) - 1; i >= 0; --i) {
    p[i] = static_cast<std::uint8_t>(v);
    v = static_cast<U>(v >> 8);
  }
}

template <typename U>
inline U load_be(const std::uint8_t* p) {
  U v = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) v = static_cast<U>((v << 8) | p[i]);
  return v;
}

template <typename U>
inline void store_le(std::uint8_t* p, U v) {
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    p[i] = static_cast<std::uint8_t>(v);
    v = static_cast<U>(v >> 8);
  }
}

template <typename U>
inline U load_le(const std::uint8_t* p) {
  U v = 0;
  for (int i = static_cast<int>(sizeof(U)) - 1; i >= 0; --i) v = static_cast<U>((v << 8) | p[i]);
  return v;
}

inline void store_be16(std::uint8_t* p, std::uint16_t v) { store_be(p, v); }
inline void store_be32(std::uint8_t* p, std::uint32_t v) { store_be(p, v); }
inline void store_be64(std::uint8_t* p, std::uint64_t v) { store_be(p, v); }
inline std::uint16_t load_be16(const std::uint8_t* p) { return load_be<std::uint16_t>(p); }
inline std::uint32_t load_be32(const std::uint8_t* p) { return load_be<std::uint32_t>(p); }
inline std::uint64_t load_be64(const std::uint8_t* p) { return load_be<std::uint64_t>(p); }

inline void store_le16(std::uint8_t* p, std::uint16_t v) { store_le(p, v); }
inline void store_le32(std::uint8_t* p, std::uint32_t v) { store_le(p, v); }
inline void store_le64(std::uint8_t* p, std::uint64_t v) { store_le(p, v); }
inline std::uint16_t load_le16(const std::uint8_t* p) { return load_le<std::uint16_t>(p); }
inline std::uint32_t load_le32(const std::uint8_t* p) { return load_le<std::uint32_t>(p); }
inline std::uint64_t load_le64(const std::uint8_t* p) { return load_le<std::uint64_t>(p); }

// IEEE-754 binary64, little-endian byte order on the wire.
inline void store_le_f64(std::uint8_t* p, double d) {
  std::uint64_t v = 0;
  std::memcpy(&v, &d, sizeof v);
  store_le64(p, v);
}
inline double load_le_f64(const std::uint8_t* p) {
  const std::uint64_t v = load_le64(p);
  double d = 0;
  std::memcpy(&d, &v, sizeof d);
  return d;
}

}  // namespace fsw

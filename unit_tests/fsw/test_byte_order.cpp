// The wire byte orders every codec relies on: CCSDS headers and the command trailer
// big-endian, the pose and camera UDP formats little-endian.
#include <CppUTest/TestHarness.h>

#include <cstdint>
#include <cstring>
#include <limits>

#include "fsw/byte_order.hpp"

TEST_GROUP(ByteOrder){};

TEST(ByteOrder, BigEndianPutsTheMostSignificantByteFirst) {
  std::uint8_t b[8] = {};
  fsw::store_be16(b, 0x1803);
  CHECK_EQUAL(0x18, b[0]);
  CHECK_EQUAL(0x03, b[1]);
  fsw::store_be32(b, 0x01020304u);
  const std::uint8_t want32[4] = {1, 2, 3, 4};
  MEMCMP_EQUAL(want32, b, 4);
  fsw::store_be64(b, 0x0102030405060708ull);
  const std::uint8_t want64[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  MEMCMP_EQUAL(want64, b, 8);
  CHECK_EQUAL(0x0102030405060708ull, fsw::load_be64(b));
  CHECK_EQUAL(0x01020304u, fsw::load_be32(b));
  CHECK_EQUAL(0x0102u, fsw::load_be16(b));
}

TEST(ByteOrder, LittleEndianPutsTheLeastSignificantByteFirst) {
  std::uint8_t b[8] = {};
  fsw::store_le16(b, 0x1803);
  CHECK_EQUAL(0x03, b[0]);
  CHECK_EQUAL(0x18, b[1]);
  fsw::store_le64(b, 0x0102030405060708ull);
  const std::uint8_t want64[8] = {8, 7, 6, 5, 4, 3, 2, 1};
  MEMCMP_EQUAL(want64, b, 8);
  CHECK_EQUAL(0x0102030405060708ull, fsw::load_le64(b));
  CHECK_EQUAL(0x05060708u, fsw::load_le32(b));
  CHECK_EQUAL(0x0708u, fsw::load_le16(b));
}

TEST(ByteOrder, ExtremeValuesRoundTripWithoutSignOrWidthLoss) {
  std::uint8_t b[8] = {};
  const std::uint64_t top = std::numeric_limits<std::uint64_t>::max();
  fsw::store_be64(b, top);
  CHECK_EQUAL(top, fsw::load_be64(b));
  fsw::store_le64(b, 0x8000000000000001ull);
  CHECK_EQUAL(0x8000000000000001ull, fsw::load_le64(b));
  fsw::store_be16(b, 0xFFFF);
  CHECK_EQUAL(0xFFFFu, fsw::load_be16(b));
  fsw::store_le32(b, 0x80000000u);
  CHECK_EQUAL(0x80000000u, fsw::load_le32(b));
}

TEST(ByteOrder, DoublesTravelAsLittleEndianBinary64) {
  std::uint8_t b[8] = {};
  fsw::store_le_f64(b, 1.0);  // 0x3FF0000000000000
  CHECK_EQUAL(0x3F, b[7]);
  CHECK_EQUAL(0xF0, b[6]);
  CHECK_EQUAL(0x00, b[0]);
  const double values[] = {-0.0, 1.5e-300, -123.456, std::numeric_limits<double>::infinity()};
  for (double v : values) {
    fsw::store_le_f64(b, v);
    const double back = fsw::load_le_f64(b);
    CHECK_EQUAL(0, std::memcmp(&v, &back, sizeof v));
  }
}

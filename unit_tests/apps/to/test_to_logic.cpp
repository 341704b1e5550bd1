// Telemetry routing and image segmentation/reassembly.
#include <CppUTest/TestHarness.h>

#include <vector>

#include "to_image.hpp"
#include "to_router.hpp"

TEST_GROUP(ToRouter) {};

TEST(ToRouter, RateLimitsPerMessageId) {
  to::TelemetryRouter r;
  const to::Route routes[] = {{0x0880, 1000000}, {0x0801, 0}};
  CHECK_TRUE(r.set_routes(routes, 2));
  // HK at 1 Hz max: packets at 0, 0.5 s, 1.0 s, 1.5 s -> two pass.
  CHECK_TRUE(r.admit(0x0880, 5000000));
  CHECK_FALSE(r.admit(0x0880, 5500000));
  CHECK_TRUE(r.admit(0x0880, 6000000));
  CHECK_FALSE(r.admit(0x0880, 6500000));
  // Unlimited route: every event passes, independent of HK's limiter.
  for (int i = 0; i < 5; ++i) CHECK_TRUE(r.admit(0x0801, 6500000));
  CHECK_FALSE(r.admit(0x0842, 0));  // not in the table
  CHECK_EQUAL(2u, r.stats(0).sent);
  CHECK_EQUAL(2u, r.stats(0).rate_dropped);
  CHECK_EQUAL(5u, r.stats(1).sent);
  CHECK_EQUAL(1u, r.unrouted());
}

TEST(ToRouter, RefusesBadRouteSetsAndKeepsTheOldOne) {
  to::TelemetryRouter r;
  const to::Route good[] = {{0x0880, 0}};
  CHECK_TRUE(r.set_routes(good, 1));
  const to::Route dup[] = {{0x0890, 0}, {0x0890, 10}};
  CHECK_FALSE(r.set_routes(dup, 2));
  const to::Route cmd[] = {{0x1880, 0}};
  CHECK_FALSE(r.set_routes(cmd, 1));
  CHECK_TRUE(r.routed(0x0880));
  CHECK_FALSE(r.routed(0x0890));
  std::vector<to::Route> many(to::TelemetryRouter::kMaxRoutes + 1);
  for (std::size_t i = 0; i < many.size(); ++i) many[i].mid = static_cast<std::uint16_t>(0x0800 + i);
  CHECK_FALSE(r.set_routes(many.data(), many.size()));
}

namespace {

std::vector<std::uint8_t> fake_jpeg(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed + i * 7);
  return v;
}

std::vector<to::ImageSegmentPkt> segments(std::uint32_t id, const std::vector<std::uint8_t>& img) {
  static to::ImageSegmenter seg;  // large buffer: keep it off the stack
  std::vector<to::ImageSegmentPkt> out;
  CHECK_TRUE(seg.begin(id, img.data(), img.size()));
  to::ImageSegmentPkt p{};
  for (int guard = 0; guard < 100 && seg.next(p); ++guard) out.push_back(p);
  return out;
}

}  // namespace

TEST_GROUP(ToImages) {};

TEST(ToImages, SegmentsReassembleInAnyOrder) {
  const auto img = fake_jpeg(3000, 1);
  auto segs = segments(42, img);
  CHECK_EQUAL(4u, segs.size());
  CHECK_EQUAL(3000u - 3 * 960u, segs[3].data_bytes);
  to::ImageReassembler r;
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kStored), static_cast<int>(r.add(segs[2])));
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kStored), static_cast<int>(r.add(segs[0])));
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kDuplicate), static_cast<int>(r.add(segs[0])));
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kStored), static_cast<int>(r.add(segs[3])));
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kComplete), static_cast<int>(r.add(segs[1])));
  CHECK_EQUAL(42u, r.image_id());
  CHECK_EQUAL(3000u, r.image_bytes());
  CHECK_TRUE(std::vector<std::uint8_t>(r.image(), r.image() + r.image_bytes()) == img);
}

TEST(ToImages, LostSegmentLosesThatImageOnly) {
  const auto a = fake_jpeg(2500, 3), b = fake_jpeg(1900, 9);
  auto sa = segments(1, a), sb = segments(2, b);
  to::ImageReassembler r;
  r.add(sa[0]);  // sa[1] lost on the link
  r.add(sa[2]);
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kStored), static_cast<int>(r.add(sb[0])));
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kComplete), static_cast<int>(r.add(sb[1])));
  CHECK_TRUE(std::vector<std::uint8_t>(r.image(), r.image() + r.image_bytes()) == b);
  r.flush();
  CHECK_EQUAL(1u, r.images_complete());
  CHECK_EQUAL(1u, r.images_lost());
}

TEST(ToImages, OldestIncompleteImageGivesWayToNewOnes) {
  to::ImageReassembler r;
  for (std::uint32_t id = 1; id <= to::ImageReassembler::kSlots + 2; ++id) {
    auto s = segments(id, fake_jpeg(2000, static_cast<std::uint8_t>(id)));
    r.add(s[0]);  // second segment never arrives
  }
  CHECK_EQUAL(2u, r.images_lost());
  auto last = segments(99, fake_jpeg(100, 5));
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kComplete), static_cast<int>(r.add(last[0])));
}

TEST(ToImages, MalformedSegmentsAreDropped) {
  auto s = segments(5, fake_jpeg(2000, 1));
  to::ImageReassembler r;
  auto bad = s[0];
  bad.segment_index = 5;  // beyond count
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kMalformed), static_cast<int>(r.add(bad)));
  bad = s[0];
  bad.data_bytes = 961;
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kMalformed), static_cast<int>(r.add(bad)));
  bad = s[0];
  bad.image_bytes = 100000;
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kMalformed), static_cast<int>(r.add(bad)));
  bad = s[0];
  bad.segment_count = 0;
  CHECK_EQUAL(static_cast<int>(to::SegmentResult::kMalformed), static_cast<int>(r.add(bad)));
}

TEST(ToImages, SegmenterRefusesOversizeAndEmpty) {
  static to::ImageSegmenter seg;
  std::vector<std::uint8_t> huge(to::kMaxImageBytes + 1, 1);
  CHECK_FALSE(seg.begin(1, huge.data(), huge.size()));
  CHECK_FALSE(seg.begin(1, huge.data(), 0));
  CHECK_EQUAL(2u, seg.images_rejected());
  CHECK_FALSE(seg.busy());
}

// RateGate and FrameDemand: which frames of a 30 Hz stream a 10 Hz consumer takes, and what
// the camera grabs for its registered consumers.
#include <CppUTest/TestHarness.h>

#include <cstdint>

#include "camera_logic.hpp"

using camera::FrameDemand;
using camera::RateGate;

namespace {
// Mid-exposure of frame i on the 200 Hz schedule: 30 frames per 200 minor frames of 5 ms,
// steps of 30 or 35 ms (tables/schedule.toml).
std::uint64_t frame_us(int i) { return 5000ull * static_cast<std::uint64_t>((i * 200) / 30); }
constexpr std::uint32_t kHalfFrameUs = 16666;
}  // namespace

TEST_GROUP(RateGate){};

TEST(RateGate, TenHertzTakesEveryThirdFrameOfThe30HzSchedule) {
  RateGate g;
  g.configure(100000, kHalfFrameUs);
  int taken = 0;
  for (int i = 0; i < 300; ++i) {
    const bool due = g.due(frame_us(i));
    CHECK_EQUAL(i % 3 == 0, due);
    if (due) {
      g.take(frame_us(i));
      ++taken;
    }
  }
  CHECK_EQUAL(100, taken);
}

TEST(RateGate, FullRateTakesEveryFrameDespiteThe30And35MsSteps) {
  RateGate g;
  g.configure(33333, kHalfFrameUs);
  for (int i = 0; i < 90; ++i) {
    CHECK(g.due(frame_us(i)));
    g.take(frame_us(i));
  }
}

TEST(RateGate, AMissedFrameMakesTheNextOneDue) {
  RateGate g;
  g.configure(100000, kHalfFrameUs);
  g.take(frame_us(0));
  CHECK_FALSE(g.due(frame_us(2)));
  // Frame 3 was dropped by the source: frame 4 is taken, and the pattern follows it.
  CHECK(g.due(frame_us(4)));
  g.take(frame_us(4));
  CHECK_FALSE(g.due(frame_us(6)));
  CHECK(g.due(frame_us(7)));
}

TEST(RateGate, PeriodZeroNeverDueAndResetMakesTheNextFrameDue) {
  RateGate g;
  g.configure(0, kHalfFrameUs);
  CHECK_FALSE(g.due(0));
  CHECK_FALSE(g.due(1000000));
  g.configure(100000, kHalfFrameUs);
  g.take(frame_us(30));
  CHECK_FALSE(g.due(frame_us(31)));
  g.reset();
  CHECK(g.due(frame_us(31)));
}

TEST(RateGate, ToleranceIsCappedAtHalfThePeriod) {
  // A tolerance as large as the period would make every frame due.
  RateGate g;
  g.configure(20000, 50000);
  g.take(0);
  CHECK_FALSE(g.due(5000));
  CHECK(g.due(10000));
}

TEST_GROUP(FrameDemand){};

TEST(FrameDemand, EveryFrameDueUntilAConsumerRegisters) {
  FrameDemand d;
  CHECK_FALSE(d.registered());
  for (int i = 0; i < 10; ++i) {
    CHECK(d.due(frame_us(i)));
    d.taken(frame_us(i));
  }
}

TEST(FrameDemand, VisionAtTenHertzGrabsOneFrameInThree) {
  FrameDemand d;
  CHECK(d.set(0, 100000, kHalfFrameUs));  // consumer 0: vision (camera_msgs.hpp)
  CHECK(d.registered());
  int grabbed = 0;
  for (int i = 0; i < 90; ++i) {
    if (!d.due(frame_us(i))) continue;
    d.taken(frame_us(i));
    ++grabbed;
  }
  CHECK_EQUAL(30, grabbed);
}

TEST(FrameDemand, NoFramesWhileTheOnlyConsumerWantsNoneAndAtOnceWhenItResumes) {
  FrameDemand d;
  CHECK(d.set(0, 100000, kHalfFrameUs));
  d.taken(frame_us(0));
  CHECK(d.set(0, 0, kHalfFrameUs));
  for (int i = 1; i < 60; ++i) CHECK_FALSE(d.due(frame_us(i)));
  CHECK(d.set(0, 100000, kHalfFrameUs));
  CHECK(d.due(frame_us(60)));  // not a period after frame 0's take: after a pause, at once
}

TEST(FrameDemand, TwoConsumersGetTheUnionOfTheirFrames) {
  FrameDemand d;
  CHECK(d.set(0, 100000, kHalfFrameUs));  // 10 Hz
  CHECK(d.set(1, 200000, kHalfFrameUs));  // 5 Hz
  int grabbed = 0;
  for (int i = 0; i < 60; ++i) {
    if (!d.due(frame_us(i))) continue;
    d.taken(frame_us(i));
    ++grabbed;
  }
  // The 5 Hz consumer's frames are a subset of the 10 Hz ones (both start at frame 0).
  CHECK_EQUAL(20, grabbed);
  CHECK_EQUAL(200000u, d.period_us(1));
}

TEST(FrameDemand, BadConsumerOrPeriodIsRefusedAndChangesNothing) {
  FrameDemand d;
  CHECK_FALSE(d.set(FrameDemand::kMaxConsumers, 100000, kHalfFrameUs));
  CHECK_FALSE(d.set(0, 10, kHalfFrameUs));                          // faster than 1 kHz
  CHECK_FALSE(d.set(0, FrameDemand::kMaxPeriodUs + 1, kHalfFrameUs));  // slower than a minute
  CHECK_FALSE(d.registered());
  CHECK_EQUAL(0u, d.period_us(0));
  CHECK(d.due(0));
}

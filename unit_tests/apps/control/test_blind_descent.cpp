// The blind descent's bound and thrust law: what the operator reads in the event (height,
// bound) and what the vehicle is told to do until the cut.
#include <CppUTest/TestHarness.h>

#include "blind_descent.hpp"

using control::BlindCause;
using control::BlindDescent;
using control::BlindDescentConfig;

namespace {
BlindDescentConfig cfg() {
  BlindDescentConfig c;
  c.hover_thrust_n = 10.0;
  c.gravity_mps2 = 10.0;
  c.entry_fraction = 0.9;  // 1 m/s^2 of entry acceleration
  c.hold_fraction = 0.97;
  c.rate_mps = 0.5;
  c.margin_s = 2.0;
  c.default_height_m = 3.0;
  return c;
}
constexpr std::uint64_t kS = 1000000;
}  // namespace

TEST_GROUP(BlindDescent) {
  BlindDescent b;
  void setup() override { b.configure(cfg()); }
};

TEST(BlindDescent, BoundIsHeightOverRatePlusEntryPlusMargin) {
  b.note_takeoff_point(true, 0.2);
  b.note_valid_state(1.7, 0.0);  // hovering 1.5 m above the take-off point
  b.begin(10 * kS, BlindCause::kPoseInvalid);
  CHECK_TRUE(b.active());
  DOUBLES_EQUAL(1.5, b.height_m(), 1e-12);
  DOUBLES_EQUAL(0.5, b.entry_s(), 1e-12);  // 0.5 m/s of descent at 1 m/s^2
  DOUBLES_EQUAL(1.5 / 0.5 + 0.5 + 2.0, b.bound_s(), 1e-12);
  CHECK_FALSE(b.expired(10 * kS + 5499999));
  CHECK_TRUE(b.expired(10 * kS + 5500000));
}

TEST(BlindDescent, EntryBelowHoverThenHoldFraction) {
  b.note_takeoff_point(true, 0.0);
  b.note_valid_state(1.0, 0.0);
  b.begin(0, BlindCause::kPoseStale);
  DOUBLES_EQUAL(9.0, b.thrust_n(kS / 4), 1e-9);   // entry: 90 % of hover
  DOUBLES_EQUAL(9.7, b.thrust_n(kS), 1e-9);       // after 0.5 s: 97 %
}

TEST(BlindDescent, ClimbingAtLossTakesLongerEntryAndCountsItInTheBound) {
  b.note_takeoff_point(true, 0.0);
  b.note_valid_state(1.0, 0.5);  // climbing at 0.5 m/s
  b.begin(0, BlindCause::kCommanded);
  DOUBLES_EQUAL(1.0, b.entry_s(), 1e-12);  // 1 m/s of change
  DOUBLES_EQUAL(1.0 / 0.5 + 1.0 + 2.0, b.bound_s(), 1e-12);
}

TEST(BlindDescent, FallingFasterThanTheRateIsBrakedAboveHover) {
  b.note_takeoff_point(true, 0.0);
  b.note_valid_state(2.0, -1.5);
  b.begin(0, BlindCause::kPoseInvalid);
  DOUBLES_EQUAL(1.0, b.entry_s(), 1e-12);         // 1 m/s to take off the descent speed
  DOUBLES_EQUAL(11.0, b.thrust_n(kS / 2), 1e-9);  // 110 % of hover while braking
  DOUBLES_EQUAL(9.7, b.thrust_n(2 * kS), 1e-9);
}

TEST(BlindDescent, NoValidPoseSinceArmingUsesTheDefaultHeight) {
  b.note_takeoff_point(false, 0.0);
  b.begin(0, BlindCause::kPoseInvalid);
  DOUBLES_EQUAL(3.0, b.height_m(), 0);
  DOUBLES_EQUAL(3.0 / 0.5 + 0.5 + 2.0, b.bound_s(), 1e-12);
}

TEST(BlindDescent, BelowTheTakeoffPointCountsAsOnTheGround) {
  b.note_takeoff_point(true, 1.0);
  b.note_valid_state(0.8, 0.0);
  b.begin(0, BlindCause::kPoseInvalid);
  DOUBLES_EQUAL(0.0, b.height_m(), 0);
  DOUBLES_EQUAL(2.5, b.bound_s(), 1e-12);
}

TEST(BlindDescent, BeginTwiceKeepsTheFirstBoundAndEndStops) {
  b.note_takeoff_point(true, 0.0);
  b.note_valid_state(1.0, 0.0);
  b.begin(0, BlindCause::kPoseInvalid);
  const double bound = b.bound_s();
  b.note_valid_state(5.0, 0.0);
  b.begin(kS, BlindCause::kSetpointStale);
  DOUBLES_EQUAL(bound, b.bound_s(), 0);
  CHECK(BlindCause::kPoseInvalid == b.cause());
  b.end();
  CHECK_FALSE(b.active());
  CHECK_FALSE(b.expired(100 * kS));
}

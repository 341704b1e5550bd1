// Contact from the pose with the IMU silent: fires for a vehicle held up while commanded below,
// never for one hovering where it is told or still descending.
#include <CppUTest/TestHarness.h>

#include "pose_contact.hpp"

using touchdown::PoseContact;

namespace {
constexpr std::uint64_t kMs = 1000;
}

TEST_GROUP(PoseContact) {
  PoseContact pc;
};

TEST(PoseContact, HeldUpWhileCommandedBelowFiresAfterTheStillTime) {
  int fired_at_ms = -1;
  for (int ms = 0; ms <= 2000 && fired_at_ms < 0; ms += 10) {
    if (pc.feed(ms * kMs, true, 0.11 + (ms % 20 == 0 ? 0.001 : 0.0), -0.2)) fired_at_ms = ms;
  }
  CHECK_EQUAL(1000, fired_at_ms);
  CHECK_TRUE(pc.fired());
  CHECK_FALSE(pc.feed(2100 * kMs, true, 0.11, -0.2));  // latched: fires once
}

TEST(PoseContact, HoveringAtItsSetpointNeverFires) {
  for (int ms = 0; ms <= 10000; ms += 10) CHECK_FALSE(pc.feed(ms * kMs, true, 1.0, 0.95));
}

TEST(PoseContact, StillDescendingNeverFires) {
  for (int ms = 0; ms <= 5000; ms += 10) CHECK_FALSE(pc.feed(ms * kMs, true, 2.0 - 0.3 * ms * 1e-3, 0.0));
}

TEST(PoseContact, AnInvalidPoseRestartsTheWindow) {
  for (int ms = 0; ms < 900; ms += 10) CHECK_FALSE(pc.feed(ms * kMs, true, 0.1, -0.3));
  CHECK_FALSE(pc.feed(900 * kMs, false, 0.1, -0.3));
  for (int ms = 910; ms < 1900; ms += 10) CHECK_FALSE(pc.feed(ms * kMs, true, 0.1, -0.3));
  CHECK_TRUE(pc.feed(1910 * kMs, true, 0.1, -0.3));
}

TEST(PoseContact, ResetArmsItAgain) {
  for (int ms = 0; ms <= 1000; ms += 10) pc.feed(ms * kMs, true, 0.1, -0.3);
  CHECK_TRUE(pc.fired());
  pc.reset();
  CHECK_FALSE(pc.fired());
  CHECK_FALSE(pc.feed(5000 * kMs, true, 0.1, -0.3));
}

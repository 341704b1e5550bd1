// The bench's reading of the flight software's telemetry (platform/linux/bench/hil_telemetry).
//
// The stream is the one make hil produces: TOUCHDOWN.STATUS every 5 ms minor frame, autonomy
// at 20 Hz (after touchdown in its frame), telemetry output at 50 Hz sending what queued since
// its last run as one burst, the bench reading its socket once per burst. The monitor's
// "fired" lasts from the detection until the autonomy tick that disarms it -- as little as
// two minor frames. Session 2's make hil run 1 reported "detected: no" for a landing the
// monitor did detect: the bench kept only the newest packet of each burst.
#include <CppUTest/TestHarness.h>

#include <cstring>
#include <vector>

#include "apps/autonomy/mission_types.hpp"
#include "hil_ground.hpp"
#include "hil_telemetry.hpp"
#include "wait_until.hpp"

using namespace plat;
using autonomy::Mode;

namespace {

constexpr fsw::MsgId kWaypointMid = fsw::make_tlm_mid(0x41);

struct Packet {
  std::vector<std::uint8_t> bytes;
};

// The flight side of the stream, frame by frame, as the schedule table runs it.
class FlightStream {
 public:
  std::uint16_t td_seq = 0, st_seq = 0;
  std::vector<Packet> queued;  // telemetry output's pipe since its last run

  void touchdown(bool armed, bool fired, bool cut, std::uint64_t fire_us) {
    touchdown::TouchdownStatusPkt t{};
    fsw::init_tlm(t, touchdown::kTouchdownStatusMid);
    fsw::set_sequence(&t, td_seq++ & 0x3FFF);
    t.armed = armed;
    t.fired = fired;
    t.motor_cut = cut;
    t.fire_time_us = fire_us;
    push(&t, sizeof t);
  }
  void status(Mode m) {
    autonomy::AutonomyStatusPkt s{};
    fsw::init_tlm(s, autonomy::kAutonomyStatusMid);
    fsw::set_sequence(&s, st_seq++ & 0x3FFF);
    s.mode = static_cast<std::uint8_t>(m);
    push(&s, sizeof s);
  }
  void push(const void* p, std::size_t n) {
    Packet k;
    k.bytes.assign(static_cast<const std::uint8_t*>(p), static_cast<const std::uint8_t*>(p) + n);
    queued.push_back(k);
  }
};

// Flies frames [0, frames) of a landing: `mode_before` until the monitor fires at
// `fire_frame`, autonomy sees it at its next 20 Hz tick and goes touchdown -> motors_off, the
// monitor is disarmed the frame after. Every telemetry-output run (frames 3, 7, 11, ...)
// hands its burst to `deliver`.
template <class Deliver>
void fly(FlightStream& fs, Mode mode_before, int fire_frame, int frames, Deliver deliver) {
  bool fired = false, armed = true;
  Mode mode = mode_before;
  for (int f = 0; f < frames; ++f) {
    if (f == fire_frame) fired = true;
    fs.touchdown(armed, fired && armed, fired && armed, fired ? 5000ull * fire_frame : 0);
    if (f % 10 == 0) {
      if (fired && armed) mode = Mode::kMotorsOff;  // touchdown and motors_off in one tick
      fs.status(mode);
      if (mode == Mode::kMotorsOff) armed = false;  // touchdown reads it next frame: disarmed
    }
    if (f % 4 == 3) {
      deliver(fs.queued, static_cast<std::uint64_t>(f) * 5000);
      fs.queued.clear();
    }
  }
}

}  // namespace

TEST_GROUP(HilTelemetry) {
  HilTelemetry tm{kWaypointMid};
  FlightStream fs;
  void feed(const std::vector<Packet>& burst, std::uint64_t t_us) {
    for (const Packet& p : burst) CHECK(tm.on_packet(p.bytes.data(), p.bytes.size(), t_us));
  }
};

TEST(HilTelemetry, AFiredWindowInsideOneBurstIsSeenAndAttributedToFinalDescent) {
  // Fires in frame 9, autonomy's tick in frame 10 disarms: fired only in frames 9 and 10,
  // both in the burst sent at frame 11 whose newest packet (frame 11) says fired = 0.
  fly(fs, Mode::kFinalDescent, 9, 40, [&](const std::vector<Packet>& b, std::uint64_t t) { feed(b, t); });
  CHECK_EQUAL(0, tm.touchdown().fired);  // the newest packet alone says "not fired"
  const TouchdownWitness& w = tm.witness();
  CHECK(w.fired_seen);
  CHECK_EQUAL(2u, w.fired_packets);
  CHECK(w.motor_cut_seen);
  CHECK_EQUAL(45000u, w.fire_time_us);
  CHECK_EQUAL(55000u, w.seen_at_us);  // the burst read at frame 11
  CHECK_EQUAL(static_cast<int>(Mode::kFinalDescent), w.mode_at_fire);
  CHECK(attribute_motor_cut(w, true, false) == MotorCutPath::kMonitorFinalDescent);
  STRCMP_EQUAL("touchdown_monitor_final_descent", to_string(attribute_motor_cut(w, true, false)));
  CHECK_EQUAL(0u, tm.touchdown_gaps());
  CHECK_EQUAL(0u, tm.status_gaps());
}

TEST(HilTelemetry, ContactDuringApproachIsReportedAsTheApproachContactPath) {
  fly(fs, Mode::kApproach, 22, 40, [&](const std::vector<Packet>& b, std::uint64_t t) { feed(b, t); });
  CHECK(tm.witness().fired_seen);
  CHECK_EQUAL(static_cast<int>(Mode::kApproach), tm.witness().mode_at_fire);
  CHECK(attribute_motor_cut(tm.witness(), true, false) == MotorCutPath::kMonitorApproachContact);
}

TEST(HilTelemetry, EveryModeChangeIsKeptInOrderEvenWhenABurstHoldsSeveral) {
  fs.status(Mode::kApproach);
  fs.status(Mode::kFinalDescent);
  fs.status(Mode::kMotorsOff);
  feed(fs.queued, 1000);
  CHECK_EQUAL(3u, tm.mode_mark_count());
  CHECK_EQUAL(static_cast<int>(Mode::kFinalDescent), tm.mode_mark(1).mode);
  CHECK_EQUAL(static_cast<int>(Mode::kMotorsOff), tm.status().mode);
}

TEST(HilTelemetry, MotorsOffWithoutAnyFiredPacketIsNotCalledADetection) {
  fly(fs, Mode::kFinalDescent, 1000, 40, [&](const std::vector<Packet>& b, std::uint64_t t) { feed(b, t); });
  CHECK_FALSE(tm.witness().fired_seen);
  CHECK(attribute_motor_cut(tm.witness(), true, false) == MotorCutPath::kWithoutDetection);
  CHECK(attribute_motor_cut(tm.witness(), true, true) == MotorCutPath::kNotCut);
  CHECK(attribute_motor_cut(tm.witness(), false, false) == MotorCutPath::kNotCut);
}

TEST(HilTelemetry, LostPacketsAreCountedAsSequenceGapsAcrossTheWrap) {
  fs.td_seq = 0x3FFE;
  fs.touchdown(true, false, false, 0);  // 0x3FFE
  fs.touchdown(true, false, false, 0);  // 0x3FFF
  fs.touchdown(true, false, false, 0);  // 0x0000 (wrap: no gap)
  fs.td_seq = 3;                        // 1 and 2 lost
  fs.touchdown(true, false, false, 0);
  feed(fs.queued, 0);
  CHECK_EQUAL(2u, tm.touchdown_gaps());
}

TEST(HilTelemetry, ADatagramWhoseLengthDisagreesWithItsHeaderIsRejectedAndCounted) {
  fs.touchdown(true, true, true, 1);
  std::vector<std::uint8_t> b = fs.queued[0].bytes;
  CHECK_FALSE(tm.on_packet(b.data(), b.size() - 4, 0));
  CHECK_FALSE(tm.on_packet(b.data(), 8, 0));
  CHECK_FALSE(tm.on_packet(nullptr, 0, 0));
  CHECK_EQUAL(3u, tm.malformed());
  CHECK_FALSE(tm.have_touchdown());
  CHECK_FALSE(tm.witness().fired_seen);
}

// The same stream through the bench ground's socket: a UDP datagram per packet, read with
// one poll per burst, exactly as bench_sim reads telemetry output.
TEST_GROUP(HilGroundStream) {};

TEST(HilGroundStream, TheDetectionIsSeenThroughTheSocketWhenItsBurstEndsNotFired) {
  HilGround g;
  HilGroundConfig gc;
  gc.tlm_port = 0;
  CHECK(g.open(gc));
  UdpSocket to;
  CHECK(to.open(Endpoint::loopback(0)) == NetStatus::kOk);
  FlightStream fs;
  std::size_t sent = 0;
  fly(fs, Mode::kFinalDescent, 9, 40, [&](const std::vector<Packet>& burst, std::uint64_t t) {
    for (const Packet& p : burst) {
      CHECK(to.send_to(Endpoint::loopback(g.tlm_port()), p.bytes.data(), p.bytes.size()) == NetStatus::kOk);
      ++sent;
    }
    g.set_time(t);
    CHECK(test_support::wait_until([&] {
      (void)g.poll();
      return g.packets() == sent;
    }));
  });
  CHECK_EQUAL(0, g.touchdown().fired);
  CHECK_FALSE(g.newest_rule_saw_fired());  // what the session-2 bench looked at: missed
  CHECK(g.telemetry().witness().fired_seen);
  CHECK_EQUAL(static_cast<int>(Mode::kFinalDescent), g.telemetry().witness().mode_at_fire);
  CHECK_EQUAL(0u, g.rejected());
}

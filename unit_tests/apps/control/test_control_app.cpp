// The control app shell on the standard base: a ground table that changes ki while the
// integrator carries a steady offset is taken bumplessly (the integral is rescaled).
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "msg/autonomy_msgs.hpp"
#include "msg/pose_msgs.hpp"
#include "control_app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"

namespace {
struct Rig {
  fsw::SoftwareBus sb;
  fsw::LockstepClock clock{0};
  std::unique_ptr<fsw::EventService> events;
  fsw::EventCapture capture;
  fsw::AppContext ctx;
  control::ControlApp app;
  fsw::PipeId out = fsw::kInvalidPipe;
  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];

  Rig() {
    fsw::EventConfig cfg;
    cfg.console = false;
    events.reset(new fsw::EventService(&sb, &clock, cfg));
    events->add_sink(&capture);
    ctx.sb = &sb;
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.tables_dir = "tables";
    app.attach(ctx);
    CHECK(fsw::Status::kOk == app.init(ctx));
    CHECK(fsw::SbStatus::kOk == sb.create_pipe("TEST_OUT", 4, out));
    CHECK(fsw::SbStatus::kOk == sb.subscribe_latest(out, control::kControlOutputMid));
  }
  // The vehicle held 0.1 m short of the setpoint in x (e.g. against a steady push), hovering.
  void cycle(std::uint64_t t_us) {
    pose::VehicleStatePkt p{};
    fsw::init_tlm(p, pose::kPoseStateMid);
    p.time_us = t_us;
    p.position_m[0] = -0.1;
    p.position_m[2] = 1.0;
    p.quat_wxyz[0] = 1.0;
    p.flags = pose::kFlagValid | pose::kFlagVelocityValid;
    CHECK(fsw::SbStatus::kOk == sb.publish(&p, sizeof p));
    autonomy::AutonomyStatusPkt s{};
    fsw::init_tlm(s, autonomy::kAutonomyStatusMid);
    s.flags = autonomy::kStMotorsEnabled | autonomy::kStControlActive;
    s.setpoint_m[2] = 1.0;
    CHECK(fsw::SbStatus::kOk == sb.publish(&s, sizeof s));
    clock.advance_to(t_us);
    app.cycle(t_us);
  }
  double integrator_x() {
    std::size_t len = 0;
    control::ControlOutputPkt o{};
    if (sb.receive(out, rx, sizeof rx, len) == fsw::SbStatus::kOk && len == sizeof o) std::memcpy(&o, rx, sizeof o);
    CHECK_EQUAL(static_cast<unsigned>(control::OutputMode::kPosition), o.mode);
    return o.integrator_mps2[0];
  }
};
}  // namespace

TEST_GROUP(ControlApp) {};

TEST(ControlApp, AGroundTableDoublingKiKeepsTheIntegratorsPush) {
  Rig r;
  std::uint64_t t = 0;
  for (int k = 0; k < 400; ++k) r.cycle(t += 10000);  // 4 s: the slew settles, the integral builds
  const double before = r.integrator_x();
  CHECK(before > 0.1);
  DOUBLES_EQUAL(0.6, r.app.params().ki_xy, 0);
  // EXEC.TABLE_LOAD + TABLE_ACTIVATE of a table that differs only in ki_xy.
  const char* file = "/tmp/control_app_test_ki.toml";
  std::FILE* f = std::fopen(file, "w");
  CHECK(f != nullptr);
  std::fputs("ki_xy = 1.2\n", f);
  std::fclose(f);
  fsw::Table& table = const_cast<fsw::Table&>(r.app.table());
  CHECK(fsw::TableStatus::kOk == table.stage(file, r.events.get(), "control"));
  CHECK_TRUE(table.request_activate());
  std::remove(file);
  r.cycle(t += 10000);
  DOUBLES_EQUAL(1.2, r.app.params().ki_xy, 0);
  CHECK_EQUAL(1u, r.capture.count_id(fsw::kEvtTableActivated, "control"));
  // One cycle of integration at the new gain on top of the same push, not twice the push.
  const double after = r.integrator_x();
  DOUBLES_EQUAL(before, after, 0.02 * before);
}

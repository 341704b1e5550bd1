// Base of an app-shell test group (TEST_GROUP_BASE(Name, test_support::AppBusRig)): the
// lockstep clock, a software bus, an event service that captures every event with the console
// off, and an AppContext wired to the three. open_bus() in setup() before the app is made (the
// group then sets ctx.tables_dir, devices, frame pools, workers), close_bus() in teardown()
// after the app is deleted.
#pragma once

#include <CppUTest/TestHarness.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "fsw/app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"

namespace test_support {

// Whole text of a file ("" if it cannot be read): the shipped tables the app tests start from.
inline std::string read_text(const char* path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Mid-exposure of 30 Hz camera frame i on the 200 Hz schedule (steps of 30 or 35 ms).
inline std::uint64_t frame_us(int i) { return 5000ull * static_cast<std::uint64_t>((i * 200) / 30); }

class AppBusRig : public Utest {
 protected:
  // event_burst: events let through per app and id before the rate limit (0: the default).
  void open_bus(std::uint16_t event_burst = 0) {
    sb = new fsw::SoftwareBus();
    fsw::EventConfig ec;
    ec.console = false;
    if (event_burst > 0) ec.burst = event_burst;
    ev = new fsw::EventService(sb, &clock, ec);
    ev->add_sink(&cap);
    ctx.sb = sb;
    ctx.events = ev;
    ctx.clock = &clock;
  }
  void close_bus() {
    delete ev;
    delete sb;
    ev = nullptr;
    sb = nullptr;
  }

  fsw::LockstepClock clock;
  fsw::SoftwareBus* sb = nullptr;
  fsw::EventService* ev = nullptr;
  fsw::EventCapture cap;
  fsw::AppContext ctx;
};

}  // namespace test_support

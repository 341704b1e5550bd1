#include <CppUTest/TestHarness.h>

#include <cstring>
#include <string>

#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/sb.hpp"

TEST_GROUP(Events) {
  fsw::SoftwareBus* sb;
  fsw::LockstepClock* clock;
  fsw::EventService* ev;
  fsw::EventCapture* cap;
  fsw::PipeId pipe;
  void setup() override {
    sb = new fsw::SoftwareBus();
    clock = new fsw::LockstepClock(0);
    fsw::EventConfig cfg;
    cfg.console = false;
    cfg.burst = 3;
    cfg.window_us = 1000000;
    ev = new fsw::EventService(sb, clock, cfg);
    cap = new fsw::EventCapture();
    ev->add_sink(cap);
    sb->create_pipe("EVS", 32, pipe);
    sb->subscribe(pipe, fsw::kEventMid, 32);
  }
  void teardown() override {
    delete cap;
    delete ev;
    delete clock;
    delete sb;
  }
};

TEST(Events, DeliveredToSinkAndBusWithAllFields) {
  clock->advance_to(2500000);
  CHECK_TRUE(ev->send("CONTROL", 17, fsw::EventType::kError, "thrust %d N out of range", 42));
  CHECK_EQUAL(1u, cap->total());
  const fsw::EventRecord* r = cap->last();
  STRCMP_EQUAL("CONTROL", r->app);
  CHECK_EQUAL(17, r->event_id);
  CHECK(fsw::EventType::kError == r->type);
  STRCMP_EQUAL("thrust 42 N out of range", r->text);
  CHECK_EQUAL(2500000u, r->time_us);

  alignas(8) std::uint8_t rx[fsw::kMaxPacketSize];
  std::size_t len = 0;
  CHECK(fsw::SbStatus::kOk == sb->receive(pipe, rx, sizeof rx, len));
  CHECK_EQUAL(sizeof(fsw::EventPacket), len);
  fsw::EventPacket p;
  std::memcpy(&p, rx, sizeof p);
  STRCMP_EQUAL("CONTROL", p.app);
  CHECK_EQUAL(17, p.event_id);
  CHECK_EQUAL(3, p.type);
  STRCMP_EQUAL("thrust 42 N out of range", p.text);
  CHECK_EQUAL(2500000u, fsw::get_timestamp_us(rx));
}

TEST(Events, TextIsTruncatedTo122Characters) {
  const std::string longtext(300, 'x');
  ev->send("APP", 1, fsw::EventType::kInfo, "%s", longtext.c_str());
  CHECK_EQUAL(122u, std::strlen(cap->last()->text));
}

TEST(Events, RateLimitedPerAppAndEventIdWithinWindow) {
  for (int i = 0; i < 10; ++i) ev->send("A", 5, fsw::EventType::kInfo, "spam %d", i);
  CHECK_EQUAL(3u, cap->count_id(5, "A"));
  CHECK_EQUAL(7u, ev->suppressed_count());
  // Another id and another app are not affected.
  CHECK_TRUE(ev->send("A", 6, fsw::EventType::kInfo, "other id"));
  CHECK_TRUE(ev->send("B", 5, fsw::EventType::kInfo, "other app"));
  // A new window re-admits the id.
  clock->advance_to(1000000);
  CHECK_TRUE(ev->send("A", 5, fsw::EventType::kInfo, "next window"));
  CHECK_EQUAL(4u, cap->count_id(5, "A"));
}

TEST(Events, ResetFiltersReadmitsImmediately) {
  for (int i = 0; i < 5; ++i) ev->send("A", 5, fsw::EventType::kInfo, "x");
  CHECK_FALSE(ev->send("A", 5, fsw::EventType::kInfo, "x"));
  ev->reset_filters();
  CHECK_TRUE(ev->send("A", 5, fsw::EventType::kInfo, "x"));
}

TEST(Events, SeverityNames) {
  STRCMP_EQUAL("DEBUG", fsw::to_string(fsw::EventType::kDebug));
  STRCMP_EQUAL("INFO", fsw::to_string(fsw::EventType::kInfo));
  STRCMP_EQUAL("ERROR", fsw::to_string(fsw::EventType::kError));
  STRCMP_EQUAL("CRITICAL", fsw::to_string(fsw::EventType::kCritical));
}

TEST(Events, WorksWithoutBusOrClock) {
  fsw::EventConfig cfg;
  cfg.console = false;
  fsw::EventService bare(nullptr, nullptr, cfg);
  fsw::EventCapture c;
  bare.add_sink(&c);
  CHECK_TRUE(bare.send(nullptr, 1, fsw::EventType::kCritical, "no app name"));
  STRCMP_EQUAL("?", c.last()->app);
}

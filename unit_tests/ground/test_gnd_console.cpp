// gnd serve's logic: what the page receives for a datagram, bounded queues and history,
// images reassembled for the camera panel, the page dictionary, the command runner's
// verdicts and the replay player.
#include <CppUTest/TestHarness.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "gnd_codec.hpp"
#include "gnd_console.hpp"
#include "gnd_record.hpp"
#include "gnd_serve_cmd.hpp"
#include "gnd_serve_replay.hpp"
#include "gnd_tool.hpp"
#include "to_image.hpp"
#include "msg/to_msgs.hpp"

namespace {

std::vector<std::uint8_t> ci_hk(const fsw::MessageDictionary& dict, std::uint16_t seq) {
  const fsw::MessageDesc* d = dict.find_by_name("CI.HK");
  std::vector<std::uint8_t> p(d->size, 0);
  fsw::init_packet(p.data(), d->mid, d->size);
  fsw::set_sequence(p.data(), seq);
  fsw::set_timestamp_us(p.data(), 2500000);
  return p;
}

}  // namespace

TEST_GROUP(GndConsole) {
  std::unique_ptr<fsw::MessageDictionary> dict{new fsw::MessageDictionary()};
  void setup() override { gnd::build_dictionary(*dict); }
};

TEST(GndConsole, TelemetryBecomesOneMessageInDictionaryColumnOrder) {
  gnd::ConsoleState s(*dict, 4, 10);
  auto p = ci_hk(*dict, 7);
  std::vector<std::string> out;
  s.ingest(p.data(), p.size(), 1700000000123456ULL, out);
  LONGS_EQUAL(1, static_cast<long>(out.size()));
  STRCMP_CONTAINS("\"k\":\"t\",\"m\":2176,\"c\":1,\"q\":7,\"t\":2.500000,\"rx\":1700000000123.456", out[0].c_str());
  // common.table_crc is hex text, as gnd tlm prints it.
  STRCMP_CONTAINS("\"v\":[0,0,\"0x00000000\",", out[0].c_str());
  STRCMP_CONTAINS("\"CI.HK\":1", s.packet_counts_json().c_str());
  STRCMP_CONTAINS(out[0].c_str(), s.snapshot_json().c_str());
}

TEST(GndConsole, MalformedAndUnknownDatagramsAreCountedNotShown) {
  gnd::ConsoleState s(*dict, 4, 10);
  std::vector<std::string> out;
  auto p = ci_hk(*dict, 1);
  s.ingest(p.data(), p.size() - 1, 1, out);  // length field disagrees
  std::vector<std::uint8_t> unknown(32, 0);
  fsw::init_packet(unknown.data(), 0x08FE, 32);
  s.ingest(unknown.data(), unknown.size(), 1, out);
  s.ingest(p.data(), 3, 1, out);
  CHECK_TRUE(out.empty());
  const gnd::ConsoleCounters c = s.counters();
  CHECK_EQUAL(2u, c.malformed);
  CHECK_EQUAL(1u, c.unknown);
  CHECK_EQUAL(3u, c.datagrams);
}

TEST(GndConsole, EventHistoryIsBounded) {
  gnd::ConsoleState s(*dict, 4, 3);
  for (int i = 0; i < 10; ++i) {
    fsw::EventPacket ev{};
    fsw::init_tlm(ev, fsw::kEventMid);
    std::strcpy(ev.app, "CI");
    ev.event_id = static_cast<std::uint16_t>(i);
    ev.type = static_cast<std::uint8_t>(fsw::EventType::kError);
    std::snprintf(ev.text, sizeof ev.text, "text \"%d\"", i);
    std::vector<std::string> out;
    s.ingest(reinterpret_cast<const std::uint8_t*>(&ev), sizeof ev, 5, out);
    LONGS_EQUAL(1, static_cast<long>(out.size()));
    STRCMP_CONTAINS("\"app\":\"CI\"", out[0].c_str());
    STRCMP_CONTAINS("\"sev\":\"ERROR\"", out[0].c_str());
    STRCMP_CONTAINS("text \\\"", out[0].c_str());
  }
  const std::string snap = s.snapshot_json();
  CHECK_TRUE(snap.find("\"id\":6,") == std::string::npos);
  STRCMP_CONTAINS("\"id\":7,", snap.c_str());
  STRCMP_CONTAINS("\"id\":9,", snap.c_str());
}

TEST(GndConsole, DownlinkedImagesAreKeptForScrubbingUpToTheLimit) {
  gnd::ConsoleState s(*dict, 2, 10);
  cv::Mat img(60, 80, CV_8UC1);
  cv::randu(img, 0, 255);
  static to::ImageDownlink down;
  std::vector<std::string> images;
  for (int k = 0; k < 3; ++k) {
    CHECK_TRUE(down.offer(img.data, img.cols, img.rows, 90));
    to::ImageSegmentPkt seg;
    while (down.next_segment(seg, 1000)) {
      std::vector<std::string> out;
      s.ingest(reinterpret_cast<const std::uint8_t*>(&seg), sizeof seg, 1, out);
      for (const std::string& m : out) {
        if (m.find("\"k\":\"i\"") != std::string::npos) images.push_back(m);
      }
    }
  }
  LONGS_EQUAL(3, static_cast<long>(images.size()));
  STRCMP_CONTAINS("\"n\":3,", images[2].c_str());
  STRCMP_CONTAINS("\"src\":\"TO.IMAGE_SEGMENT\"", images[2].c_str());
  std::string jpeg;
  CHECK_FALSE(s.image(1, jpeg));  // only the last two are kept
  CHECK_TRUE(s.image(3, jpeg));
  CHECK_TRUE(jpeg.size() > 100 && static_cast<unsigned char>(jpeg[0]) == 0xFF && static_cast<unsigned char>(jpeg[1]) == 0xD8);
}

TEST(GndConsole, StreamQueueDropsAndCountsWhenFull) {
  gnd::StreamQueue q(3);
  for (int i = 0; i < 5; ++i) (void)q.push("m" + std::to_string(i));
  CHECK_EQUAL(2u, q.dropped());
  CHECK_EQUAL(3u, q.depth());
  std::string out;
  CHECK_EQUAL(2u, q.pop_sse(out, 2, 0));
  STRCMP_EQUAL("data: m0\n\ndata: m1\n\n", out.c_str());
  q.close();
  CHECK_FALSE(q.push("late"));
  CHECK_TRUE(q.closed());
}

TEST(GndConsole, PageDictionaryCarriesLabelsRangesAndSafetyCommands) {
  const std::string j = gnd::page_dictionary_json(*dict);
  STRCMP_CONTAINS("\"abort\":\"AUTONOMY.ABORT\",\"hold\":\"AUTONOMY.HOLD\"", j.c_str());
  STRCMP_CONTAINS("{\"n\":\"common.table_crc\",\"u\":\"\",\"f\":\"hex\"", j.c_str());
  STRCMP_CONTAINS("\"enum\":{\"0\":\"idle\",\"1\":\"takeoff\"", j.c_str());
  STRCMP_CONTAINS("\"f\":\"bulk\"", j.c_str());  // image data is not a column of values
  STRCMP_CONTAINS("{\"name\":\"CI.NOOP\"", j.c_str());
}

TEST(GndConsole, DescriptionsYieldEnumerationsAndBitNames) {
  auto e = gnd::description_enum("mode (0 idle,1 takeoff,2 hold)");
  LONGS_EQUAL(3, static_cast<long>(e.size()));
  STRCMP_EQUAL("takeoff", e[1].c_str());
  e = gnd::description_enum("last arm refusal: 0 none, 1 kill line not open");
  STRCMP_EQUAL("kill line not open", e[1].c_str());
  CHECK_TRUE(gnd::description_enum("time since the last 3 transitions").empty());
  auto b = gnd::description_bits("bit0 valid, bit1 stale, bit4 velocity valid");
  STRCMP_EQUAL("velocity valid", b[4].c_str());
  CHECK_TRUE(gnd::description_enum("bit0 valid, bit1 stale").empty());
}

TEST(GndConsole, OnlyLoopbackNamesAreLoopbackHosts) {
  CHECK_TRUE(gnd::loopback_host("127.0.0.1:8080"));
  CHECK_TRUE(gnd::loopback_host("localhost:8080"));
  CHECK_TRUE(gnd::loopback_host("localhost"));
  CHECK_TRUE(gnd::loopback_host("[::1]:8080"));
  CHECK_FALSE(gnd::loopback_host("evil.example:8080"));  // a rebinding page's own name
  CHECK_FALSE(gnd::loopback_host("127.0.0.1.evil.example"));
  CHECK_FALSE(gnd::loopback_host(""));
}

TEST(GndConsole, VerdictsFollowGndCmdExitStatus) {
  STRCMP_EQUAL("ACCEPTED", gnd::verdict_name(0));
  STRCMP_EQUAL("REJECTED", gnd::verdict_name(1));
  STRCMP_EQUAL("NOT SENT", gnd::verdict_name(2));
  STRCMP_EQUAL("NOT CONFIRMED", gnd::verdict_name(3));
  STRCMP_EQUAL("ACCEPTED: CI.HK common.cmd_count 0 -> 1",
               gnd::verdict_text("sent CI.NOOP (50 bytes, signed)\nACCEPTED: CI.HK common.cmd_count 0 -> 1\n").c_str());
  STRCMP_EQUAL("gnd cmd: unknown command", gnd::verdict_text("gnd cmd: unknown command\n").c_str());
}

TEST(GndConsole, ReplaySeeksAndFeedsInOrder) {
  char dir_tmpl[] = "/tmp/gnd_console_XXXXXX";
  const std::string dir = ::mkdtemp(dir_tmpl);
  const std::string file = dir + "/r.rec";
  {
    gnd::RecordWriter w;
    CHECK_TRUE(w.open(file, nullptr));
    for (std::uint16_t i = 0; i < 50; ++i) {
      auto p = ci_hk(*dict, i);
      CHECK_TRUE(w.write(1000000000ULL + i * 20000ULL, p.data(), p.size()));  // 50 Hz for 1 s
    }
  }
  gnd::ReplayPlayer player;
  std::string error;
  CHECK_TRUE(player.load(file, error));
  DOUBLES_EQUAL(0.98, player.duration_s(), 1e-9);
  std::mutex mu;
  std::vector<std::uint16_t> seqs;
  int resets = 0;
  CHECK_TRUE(player.control("pause", 0, error));
  CHECK_FALSE(player.control("speed", 0, error));
  CHECK_TRUE(player.control("speed", 100, error));
  player.start([&](const std::uint8_t* p, std::size_t, std::uint64_t) {
    std::lock_guard<std::mutex> lock(mu);
    seqs.push_back(fsw::get_sequence(p));
  }, [&] {
    std::lock_guard<std::mutex> lock(mu);
    ++resets;
    seqs.clear();
  });
  CHECK_TRUE(player.control("seek", 0.5, error));
  CHECK_TRUE(player.control("play", 0, error));
  for (int i = 0; i < 400; ++i) {
    {
      std::lock_guard<std::mutex> lock(mu);
      if (seqs.size() >= 50) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  player.stop();
  std::lock_guard<std::mutex> lock(mu);
  LONGS_EQUAL(1, resets);
  // The seek refills the history before 0.5 s (all of it: less than a minute), then plays on.
  LONGS_EQUAL(50, static_cast<long>(seqs.size()));
  for (std::size_t i = 0; i < seqs.size(); ++i) LONGS_EQUAL(static_cast<long>(i), seqs[i]);
  ::unlink(file.c_str());
  ::rmdir(dir.c_str());
}

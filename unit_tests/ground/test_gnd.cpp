// Ground tool: argument checking against the dictionary, signing that flight accepts,
// ground counter monotonicity, recordings, plots and image reassembly from a recording.
#include <CppUTest/TestHarness.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "msg/ci_msgs.hpp"
#include "ci_validator.hpp"
#include "field_rows.hpp"
#include "fsw/executive.hpp"
#include "gnd_codec.hpp"
#include "gnd_record.hpp"
#include "gnd_tool.hpp"
#include "to_image.hpp"
#include "msg/to_msgs.hpp"

namespace {

struct ArgCmd {
  fsw::CmdHeader hdr;
  float altitude_m;
  std::uint16_t mode;
  std::int8_t offset;
  std::uint8_t spare;
  double gains[3];
};

const fsw::FieldDesc kArgFields[] = {
    FSW_FIELD_RANGE(ArgCmd, altitude_m, kF32, "m", "target altitude", 0.5, 10.0),
    FSW_FIELD_RANGE(ArgCmd, mode, kU16, "", "mode", 0, 3),
    FSW_FIELD(ArgCmd, offset, kI8, "", "signed offset"),
    FSW_FIELD(ArgCmd, gains, kF64, "", "three gains"),
};

fsw::MessageDesc arg_desc() {
  fsw::MessageDesc d;
  d.name = "TEST.SET";
  d.mid = 0x18F1;
  d.kind = fsw::MsgKind::kCommand;
  d.function_code = 4;
  d.size = sizeof(ArgCmd);
  d.fields = kArgFields;
  d.field_count = 4;
  return d;
}

std::string temp_dir() {
  char t[] = "/tmp/gnd_test_XXXXXX";
  return ::mkdtemp(t) != nullptr ? std::string(t) : std::string();
}

void remove_dir(const std::string& d) {
  if (d.rfind("/tmp/gnd_test_", 0) != 0) return;
  if (std::system(("rm -rf '" + d + "'").c_str()) != 0) {
    // harmless leftover
  }
}

}  // namespace

TEST_GROUP(GndCodec) {};

TEST(GndCodec, EncodesCheckedArgumentsAtDictionaryOffsets) {
  const auto r = gnd::encode_command(arg_desc(), {"altitude_m=2.5", "mode=0x2", "offset=-3", "gains=1,2.5,-4"});
  CHECK_TRUE(r.ok);
  CHECK_EQUAL(sizeof(ArgCmd), r.packet.size());
  ArgCmd c;
  std::memcpy(&c, r.packet.data(), sizeof c);
  DOUBLES_EQUAL(2.5, c.altitude_m, 1e-6);
  CHECK_EQUAL(2, c.mode);
  CHECK_EQUAL(-3, c.offset);
  DOUBLES_EQUAL(-4.0, c.gains[2], 1e-12);
  CHECK_EQUAL(0x18F1, fsw::get_msg_id(r.packet.data()));
  CHECK_EQUAL(4, fsw::get_function_code(r.packet.data()));
  CHECK_TRUE(fsw::checksum_valid(r.packet.data(), r.packet.size()));
}

TEST(GndCodec, OperatorErrorsNameTheProblem) {
  auto r = gnd::encode_command(arg_desc(), {"altitude_m=12", "mode=1", "offset=0", "gains=1,1,1"});
  CHECK_FALSE(r.ok);
  STRCMP_CONTAINS("out of range [0.5, 10] m", r.error.c_str());
  r = gnd::encode_command(arg_desc(), {"altitud_m=2", "mode=1"});
  STRCMP_CONTAINS("no argument 'altitud_m'", r.error.c_str());
  STRCMP_CONTAINS("altitude_m, mode, offset, gains", r.error.c_str());
  r = gnd::encode_command(arg_desc(), {"altitude_m=2", "mode=1", "offset=300", "gains=1,1,1"});
  STRCMP_CONTAINS("does not fit int8", r.error.c_str());
  r = gnd::encode_command(arg_desc(), {"altitude_m=abc"});
  STRCMP_CONTAINS("'abc' is not a number", r.error.c_str());
  r = gnd::encode_command(arg_desc(), {"altitude_m=2", "mode=1.5"});
  STRCMP_CONTAINS("not an integer", r.error.c_str());
  r = gnd::encode_command(arg_desc(), {"altitude_m=2", "mode=1", "offset=0", "gains=1,2"});
  STRCMP_CONTAINS("expects 3 comma-separated values", r.error.c_str());
  r = gnd::encode_command(arg_desc(), {"altitude_m=2"});
  STRCMP_CONTAINS("needs mode", r.error.c_str());
}

TEST(GndCodec, DecodesFieldsAndArrays) {
  const auto r = gnd::encode_command(arg_desc(), {"altitude_m=2.5", "mode=1", "offset=-1", "gains=7,8,9"});
  const auto vals = gnd::decode_fields(arg_desc(), r.packet.data(), r.packet.size());
  CHECK_EQUAL(6u, vals.size());
  STRCMP_EQUAL("gains[1]", vals[4].name.c_str());
  DOUBLES_EQUAL(8.0, vals[4].value, 1e-12);
  double v = 0;
  CHECK_TRUE(gnd::read_field(arg_desc(), r.packet.data(), r.packet.size(), "gains[2]", v));
  DOUBLES_EQUAL(9.0, v, 1e-12);
  CHECK_FALSE(gnd::read_field(arg_desc(), r.packet.data(), 10, "gains[2]", v));  // truncated packet
  CHECK_FALSE(gnd::read_field(arg_desc(), r.packet.data(), r.packet.size(), "gains[3]", v));
}

TEST_GROUP(GndTool) {
  std::unique_ptr<fsw::MessageDictionary> dict{new fsw::MessageDictionary()};
  std::string dir;
  gnd::LinkOptions opt;
  void setup() override {
    gnd::build_dictionary(*dict);
    dir = temp_dir();
    CHECK_FALSE(dir.empty());
    opt.key_file = dir + "/dev.key";
    opt.counter_file = dir + "/gnd_counter";
  }
  void teardown() override { remove_dir(dir); }
};

TEST(GndTool, DictionaryIsTheFlightOneAndSuggestsClosestNames) {
  CHECK_TRUE(dict->find_by_name("CI.NOOP") != nullptr);
  CHECK_TRUE(dict->find_by_name("TO.HK") != nullptr);
  CHECK_TRUE(dict->find_by_name("EVS.EVENT") != nullptr);
  std::vector<std::uint8_t> dg;
  std::string err;
  CHECK_FALSE(gnd::build_uplink(*dict, opt, "CI.NOOOP", {}, dg, err));
  STRCMP_CONTAINS("unknown command 'CI.NOOOP'; closest: CI.NOOP", err.c_str());
}

TEST(GndTool, SignedUplinkIsAcceptedByFlightValidatorAndCountersIncrease) {
  std::vector<std::uint8_t> a, b;
  std::string err;
  CHECK_TRUE(gnd::build_uplink(*dict, opt, "ci.noop", {}, a, err));
  CHECK_TRUE(gnd::build_uplink(*dict, opt, "CI.RESET_COUNTERS", {}, b, err));
  struct stat st {};
  CHECK_EQUAL(0, ::stat(opt.key_file.c_str(), &st));
  CHECK_EQUAL(0600, static_cast<int>(st.st_mode & 0777));
  // Flight side, same key file and the real catalog.
  ci::CommandCatalog catalog;
  CHECK_EQUAL(0u, catalog.add_all(*dict));
  ci::KeyRing ring;
  CHECK_EQUAL(static_cast<int>(ci::KeyFileStatus::kOk), static_cast<int>(ci::load_key_file(opt.key_file, ring, nullptr)));
  ci::CommandValidator v(catalog, ring, nullptr);
  CHECK_TRUE(v.init(ci::ValidatorConfig{}, nullptr));
  std::uint8_t out[1024];
  const ci::Verdict va = v.validate(a.data(), a.size(), out, sizeof out);
  CHECK_TRUE(va.ok());
  CHECK_EQUAL(ci::kCiCmdMid, va.mid);
  const ci::Verdict vb = v.validate(b.data(), b.size(), out, sizeof out);
  CHECK_TRUE(vb.ok());
  CHECK_TRUE(vb.counter > va.counter);
  // Losing the ground counter file must not make the ground reuse counters.
  CHECK_EQUAL(0, std::remove(opt.counter_file.c_str()));
  std::vector<std::uint8_t> c;
  CHECK_TRUE(gnd::build_uplink(*dict, opt, "CI.NOOP", {}, c, err));
  CHECK_TRUE(v.validate(c.data(), c.size(), out, sizeof out).ok());
}

TEST(GndTool, UnsignedUplinkIsAPlainCfsCommand) {
  opt.unsigned_cmd = true;
  std::vector<std::uint8_t> dg;
  std::string err;
  CHECK_TRUE(gnd::build_uplink(*dict, opt, "TO.NOOP", {}, dg, err));
  CHECK_EQUAL(8u, dg.size());
  CHECK_TRUE(fsw::checksum_valid(dg.data(), dg.size()));
}

TEST(GndTool, TableCommandsMissingFromFlightAreReported) {
  fsw::MessageDictionary empty;
  CHECK_EQUAL(2, gnd::cmd_table(empty, opt, "load", "ci", "ci.toml"));
}

TEST(GndTool, TableCommandsEncodeAsTheExecutiveExpects) {
  // gnd table load/activate/dump must produce exactly the executive's command layouts.
  opt.unsigned_cmd = true;
  std::string name, err;
  std::vector<std::string> args;
  std::vector<std::uint8_t> dg;
  CHECK_TRUE(gnd::table_command(*dict, "load", "heartbeat", "staging/hb.toml", name, args));
  STRCMP_EQUAL("EXEC.TABLE_LOAD", name.c_str());
  CHECK_TRUE(gnd::build_uplink(*dict, opt, name, args, dg, err));
  CHECK_EQUAL(sizeof(fsw::ExecTableFileCmd), dg.size());
  fsw::ExecTableFileCmd c;
  std::memcpy(&c, dg.data(), sizeof c);
  CHECK_EQUAL(fsw::kExecCmdMid, fsw::get_msg_id(dg.data()));
  CHECK_EQUAL(fsw::kExecFcTableLoad, c.hdr.function_code);
  STRCMP_EQUAL("heartbeat", c.table);
  STRCMP_EQUAL("staging/hb.toml", c.file);
  CHECK_TRUE(gnd::table_command(*dict, "activate", "heartbeat", "", name, args));
  CHECK_TRUE(gnd::build_uplink(*dict, opt, name, args, dg, err));
  CHECK_EQUAL(sizeof(fsw::ExecTableCmd), dg.size());
  CHECK_EQUAL(fsw::kExecFcTableActivate, dg[6]);
  CHECK_TRUE(gnd::table_command(*dict, "dump", "heartbeat", "", name, args));  // file optional
  CHECK_TRUE(gnd::build_uplink(*dict, opt, name, args, dg, err));
  CHECK_EQUAL(sizeof(fsw::ExecTableFileCmd), dg.size());
  std::memcpy(&c, dg.data(), sizeof c);
  CHECK_EQUAL(fsw::kExecFcTableDump, c.hdr.function_code);
  STRCMP_EQUAL("", c.file);
}

TEST(GndTool, RecordingRoundTripAndPlot) {
  const std::string rec = dir + "/run.rec";
  {
    gnd::RecordWriter w;
    CHECK_TRUE(w.open(rec, nullptr));
    for (std::uint32_t i = 0; i < 20; ++i) {
      ci::CiHkPkt hk{};
      fsw::init_tlm(hk, ci::kCiHkMid);
      fsw::set_timestamp_us(&hk, 1000000ull * i);
      hk.commands_accepted = i * i;
      CHECK_TRUE(w.write(gnd::unix_now_us(), reinterpret_cast<const std::uint8_t*>(&hk), sizeof hk));
    }
  }
  gnd::RecordReader r;
  CHECK_TRUE(r.open(rec, nullptr));
  gnd::Record one;
  std::size_t n = 0;
  while (r.next(one)) ++n;
  CHECK_EQUAL(20u, n);
  CHECK_EQUAL(0, gnd::cmd_plot(*dict, rec, {"CI.HK.commands_accepted"}, dir + "/plots"));
  const cv::Mat png = cv::imread(dir + "/plots/CI_HK_commands_accepted.png");
  CHECK_FALSE(png.empty());
  CHECK_EQUAL(900, png.cols);
  CHECK_EQUAL(2, gnd::cmd_plot(*dict, rec, {"CI.HK.no_such_field"}, dir + "/plots"));
  CHECK_EQUAL(2, gnd::cmd_plot(*dict, rec, {"CIX.HKK.x"}, dir + "/plots"));
}

TEST(GndTool, NotARecordingIsRefused) {
  std::ofstream(dir + "/junk") << "hello";
  gnd::RecordReader r;
  std::string err;
  CHECK_FALSE(r.open(dir + "/junk", &err));
  STRCMP_CONTAINS("not a gnd recording", err.c_str());
}

TEST(GndTool, RecordingInMemoryReadsAsTheFileDoes) {
  const std::string rec = dir + "/mem.rec";
  {
    gnd::RecordWriter w;
    CHECK_TRUE(w.open(rec, nullptr));
    for (std::uint32_t i = 0; i < 5; ++i) {
      ci::CiHkPkt hk{};
      fsw::init_tlm(hk, ci::kCiHkMid);
      hk.commands_accepted = 10 + i;
      CHECK_TRUE(w.write(1000u * i, reinterpret_cast<const std::uint8_t*>(&hk), sizeof hk));
    }
  }
  std::ifstream in(rec, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  gnd::RecordReader r;
  std::string err;
  CHECK_TRUE(r.open_memory(bytes.data(), bytes.size(), &err));
  gnd::Record one;
  std::uint32_t n = 0;
  while (r.next(one)) {
    CHECK_EQUAL(1000u * n, one.rx_unix_us);
    CHECK_EQUAL(sizeof(ci::CiHkPkt), one.bytes.size());
    ci::CiHkPkt hk{};
    std::memcpy(&hk, one.bytes.data(), sizeof hk);
    CHECK_EQUAL(10u + n, hk.commands_accepted);
    ++n;
  }
  CHECK_EQUAL(5u, n);
  // The last record cut short: four whole records, then the cut is reported.
  CHECK_TRUE(r.open_memory(bytes.data(), bytes.size() - 3, &err));
  bool truncated = false;
  n = 0;
  while (r.next(one, &truncated)) ++n;
  CHECK_EQUAL(4u, n);
  CHECK_TRUE(truncated);
  // Too short for the magic, or the wrong magic: refused with the reason.
  CHECK_FALSE(r.open_memory(bytes.data(), 4, &err));
  STRCMP_CONTAINS("not a gnd recording", err.c_str());
  const std::uint8_t junk[16] = {'h', 'e', 'l', 'l', 'o'};
  err.clear();
  CHECK_FALSE(r.open_memory(junk, sizeof junk, &err));
  STRCMP_CONTAINS("not a gnd recording", err.c_str());
  CHECK_FALSE(r.next(one));
}

TEST(GndTool, ImagesFromRecordingLoseOnlyTheDamagedOne) {
  cv::Mat img(120, 160, CV_8UC1);
  cv::randu(img, 0, 255);
  static to::ImageDownlink down;
  const std::string rec = dir + "/img.rec";
  gnd::RecordWriter w;
  CHECK_TRUE(w.open(rec, nullptr));
  for (int k = 0; k < 3; ++k) {
    CHECK_TRUE(down.offer(img.data, img.cols, img.rows, 90));
    to::ImageSegmentPkt seg;
    int index = 0;
    while (down.next_segment(seg, 1000)) {
      const bool lost = (k == 1 && index == 1);  // second image loses its second segment
      if (!lost) w.write(gnd::unix_now_us(), reinterpret_cast<const std::uint8_t*>(&seg), sizeof seg);
      ++index;
    }
    CHECK_TRUE(index >= 2);  // random pixels do not compress: several segments per image
  }
  w.close();
  CHECK_EQUAL(0, gnd::cmd_images(*dict, opt, dir + "/imgs", 0, rec));
  const cv::Mat first = cv::imread(dir + "/imgs/image_000001.jpg", cv::IMREAD_GRAYSCALE);
  CHECK_EQUAL(160, first.cols);
  CHECK_EQUAL(120, first.rows);
  CHECK_FALSE(cv::imread(dir + "/imgs/image_000003.jpg").empty());
  struct stat st {};
  CHECK_TRUE(::stat((dir + "/imgs/image_000002.jpg").c_str(), &st) != 0);
}

namespace {
// Same layout as vision's VISION.DIAG (800-byte segments, no described data field).
struct VisionLikeDiag {
  fsw::TlmHeader hdr;
  std::uint32_t image_id;
  std::uint16_t segment;
  std::uint16_t segment_count;
  std::uint32_t total_bytes;
  std::uint16_t bytes;
  std::uint16_t spare;
  std::uint8_t data[800];
};
const fsw::FieldDesc kDiagFields[] = {
    FSW_FIELD(VisionLikeDiag, image_id, kU32, "", ""),
    FSW_FIELD(VisionLikeDiag, segment, kU16, "", ""),
    FSW_FIELD(VisionLikeDiag, segment_count, kU16, "", ""),
    FSW_FIELD(VisionLikeDiag, total_bytes, kU32, "bytes", ""),
    FSW_FIELD(VisionLikeDiag, bytes, kU16, "bytes", ""),
};
}  // namespace

TEST(GndTool, ImagesInAnotherDescribedSegmentLayoutReassembleToo) {
  fsw::MessageDesc d;
  d.name = "FAKE.DIAG";
  d.mid = 0x08E7;
  d.kind = fsw::MsgKind::kTelemetry;
  d.size = sizeof(VisionLikeDiag);
  d.fields = kDiagFields;
  d.field_count = 5;
  CHECK_TRUE(dict->add(d) == fsw::DictStatus::kOk);
  std::vector<std::uint8_t> jpeg(2000);
  for (std::size_t i = 0; i < jpeg.size(); ++i) jpeg[i] = static_cast<std::uint8_t>(i * 13);
  const std::string rec = dir + "/diag.rec";
  gnd::RecordWriter w;
  CHECK_TRUE(w.open(rec, nullptr));
  for (std::uint16_t s = 0; s < 3; ++s) {
    VisionLikeDiag p{};
    fsw::init_tlm(p, 0x08E7);
    p.image_id = 7;
    p.segment = s;
    p.segment_count = 3;
    p.total_bytes = 2000;
    p.bytes = static_cast<std::uint16_t>(s < 2 ? 800 : 400);
    std::memcpy(p.data, jpeg.data() + s * 800, p.bytes);
    w.write(gnd::unix_now_us(), reinterpret_cast<const std::uint8_t*>(&p), sizeof p);
  }
  w.close();
  CHECK_EQUAL(0, gnd::cmd_images(*dict, opt, dir + "/diag", 0, rec));
  std::ifstream in(dir + "/diag/image_000007.jpg", std::ios::binary);
  std::vector<std::uint8_t> got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_TRUE(got == jpeg);
}

namespace {
fsw::EventPacket event_packet(const char* app, std::uint16_t id, fsw::EventType type, const std::string& text) {
  fsw::EventPacket ev{};
  std::snprintf(ev.app, sizeof ev.app, "%s", app);
  ev.event_id = id;
  ev.type = static_cast<std::uint8_t>(type);
  std::snprintf(ev.text, sizeof ev.text, "%s", text.c_str());
  return ev;
}
std::string tag_of(const fsw::CommandRef& r) {
  char t[fsw::kCommandRefTextMax + 1];
  (void)fsw::format_command_ref(r, t, sizeof t);
  return t;
}
}  // namespace

// gnd cmd's verdict comes only from an event that names the command it sent: an unrelated ci
// ERROR (a kernel-drop report) or another command's rejection never makes it REJECTED.
TEST(GndTool, OnlyAnEventNamingTheSentCommandIsItsVerdict) {
  std::vector<std::uint8_t> a, b;
  std::string err;
  CHECK_TRUE(gnd::build_uplink(*dict, opt, "CI.NOOP", {}, a, err));
  fsw::CommandRef sent;
  CHECK_TRUE(fsw::command_ref_of(a.data(), a.size(), sent));
  CHECK_EQUAL(ci::kCiCmdMid, sent.mid);
  CHECK_EQUAL(0, sent.function_code);
  const fsw::CommandRef other{sent.mid, sent.function_code, static_cast<std::uint16_t>((sent.sequence + 1) & 0x3FFF)};
  CHECK_EQUAL(0, gnd::event_verdict(sent, false, event_packet("ci", 18, fsw::EventType::kError,
                                                              "uplink queue overflowed: kernel dropped 3 datagram(s)")));
  CHECK_EQUAL(0, gnd::event_verdict(sent, false, event_packet("ci", 29, fsw::EventType::kError,
                                                              tag_of(other) + "uplink rejected: wrong HMAC")));
  CHECK_EQUAL(0, gnd::event_verdict(sent, false, event_packet("ci", 1, fsw::EventType::kInfo, tag_of(sent) + "noted")));
  CHECK_EQUAL(-1, gnd::event_verdict(sent, false, event_packet("ci", 29, fsw::EventType::kError,
                                                               tag_of(sent) + "uplink rejected: wrong HMAC")));
  // Table activation: the executive's verdict on the TABLE_ACTIVATE command.
  fsw::CommandRef act{fsw::kExecCmdMid, fsw::kExecFcTableActivate, 77};
  CHECK_EQUAL(1, gnd::event_verdict(act, true, event_packet("exec", fsw::kEvtExecTableActivated, fsw::EventType::kInfo,
                                                            tag_of(act) + "table ci activated by ci")));
  CHECK_EQUAL(-1, gnd::event_verdict(act, true, event_packet("exec", fsw::kEvtExecTableRefused, fsw::EventType::kError,
                                                             tag_of(act) + "table ci refused by ci")));
  CHECK_EQUAL(0, gnd::event_verdict(act, false, event_packet("exec", fsw::kEvtExecTableActivated, fsw::EventType::kInfo,
                                                             tag_of(act) + "table ci activated by ci")));
  // Each command gets its own sequence count (milliseconds): two sent 2 ms apart differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  CHECK_TRUE(gnd::build_uplink(*dict, opt, "CI.NOOP", {}, b, err));
  CHECK(fsw::get_sequence(b.data()) != sent.sequence);
}

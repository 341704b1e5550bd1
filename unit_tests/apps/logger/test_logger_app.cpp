// logger app shell on a real bus and frame pool: what it records lands on disk, bad tables
// and bad commands are rejected and counted, missing storage is reported and never fatal.
#include <CppUTest/TestHarness.h>

#include <sys/stat.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/frame_pool.hpp"
#include "fsw/sb.hpp"
#include "fsw/table.hpp"
#include "logger_app.hpp"
#include "plat/camera.hpp"
#include "plat/clock.hpp"
#include "msg/pose_msgs.hpp"

namespace {
std::string tmpdir() {
  char t[] = "/tmp/logger_app_XXXXXX";
  const char* d = mkdtemp(t);
  return d ? d : "/tmp";
}

constexpr fsw::MsgId kRecordedMid = 0x0821;  // POSE.STATE
constexpr fsw::MsgId kOtherMid = 0x0899;

struct Rig {
  std::string dir = tmpdir();
  fsw::LockstepClock clock{1000};
  std::unique_ptr<fsw::SoftwareBus> sb{new fsw::SoftwareBus()};
  std::unique_ptr<fsw::EventService> events;
  fsw::EventCapture capture;
  std::unique_ptr<fsw::FramePool> pool{new fsw::FramePool(fsw::FramePoolConfig{4, 32, 24})};
  fsw::AppContext ctx;
  // The app's table registers here as under the executive (scope closed in the constructor).
  fsw::TableRegistry tables;
  std::unique_ptr<fsw::TableRegistrationScope> scope{new fsw::TableRegistrationScope(tables, "logger")};
  logger::LoggerApp app;

  std::string table_text(const std::string& root, const std::string& mids, const std::string& every) const {
    return "enabled = true\nroot_dir = \"" + root + "\"\n"
           "max_total_mb = 1\ntlm_file_kb = 64\nframes_per_segment = 10\nrecord_frames = true\n"
           "frame_every = 1\nrecord_mids = [" + mids + "]\nrecord_every = [" + every + "]\npipe_depth = 16\n"
           "max_packets_per_cycle = 16\nhk_period_us = 1000000\n";
  }

  explicit Rig(const std::string& extra = "", const std::string& root = "") {
    scope.reset();
    fsw::EventConfig ec;
    ec.console = false;
    events.reset(new fsw::EventService(sb.get(), &clock, ec));
    events->add_sink(&capture);
    ctx.sb = sb.get();
    ctx.events = events.get();
    ctx.clock = &clock;
    ctx.frames = pool.get();
    ctx.tables_dir = dir.c_str();
    std::ofstream t(dir + "/logger.toml");
    t << "enabled = true\nroot_dir = \"" << (root.empty() ? dir + "/logs" : root) << "\"\n"
      << "max_total_mb = 1\ntlm_file_kb = 64\nframes_per_segment = 10\nrecord_frames = true\n"
      << "frame_every = 1\nrecord_mids = [0x0821]\nrecord_every = [1]\npipe_depth = 16\n"
      << "max_packets_per_cycle = 16\nhk_period_us = 1000000\n"
      << extra;
    app.attach(ctx);
  }
  ~Rig() { CHECK_EQUAL(0, std::system(("rm -rf '" + dir + "'").c_str())); }

  void step() {
    clock.advance_to(clock.now_us() + 100000);
    app.cycle(clock.now_us());
  }
  void publish_pose(double z) {
    pose::VehicleStatePkt p{};
    fsw::init_tlm(p, kRecordedMid);
    fsw::set_timestamp_us(&p, clock.now_us());
    p.time_us = clock.now_us();
    p.position_m[2] = z;
    p.quat_wxyz[0] = 1;
    CHECK(sb->publish(&p, sizeof p) == fsw::SbStatus::kOk);
  }
  void publish_frame(std::uint8_t value) {
    fsw::FrameHandle h;
    std::uint8_t* px = nullptr;
    CHECK(pool->acquire(h, px));
    std::memset(px, value, 32 * 24);
    fsw::dev::CameraFrameMeta m{};
    m.width = 32;
    m.height = 24;
    m.exposure_mid_us = clock.now_us();
    m.sequence = value;
    CHECK(pool->publish(h, m));
  }
  template <typename Cmd>
  bool command(std::uint8_t fc) {
    Cmd c{};
    fsw::init_cmd(c, logger::kCmdMid, fc);
    return app.dispatch_command(&c, sizeof c);
  }
};
}  // namespace

TEST_GROUP(LoggerApp) {};

TEST(LoggerApp, RecordsChosenTelemetryAndFramesThatReplayBack) {
  Rig r;
  CHECK(r.app.init(r.ctx) == fsw::Status::kOk);
  CHECK(r.app.recording());
  for (int i = 0; i < 3; ++i) {
    r.publish_pose(1.0 + i);
    fsw::TlmHeader other{};
    fsw::init_tlm(other, kOtherMid);
    (void)r.sb->publish(&other, sizeof other);  // not subscribed: never recorded
    r.publish_frame(static_cast<std::uint8_t>(10 + i));
    r.step();
  }
  CHECK_EQUAL(3u, r.app.store().counters().packets_written);
  CHECK_EQUAL(3u, r.app.store().counters().frames_written);
  // The recording plays back through the replay camera with the pose at each frame.
  const std::string seg = std::string(r.app.store().session_dir()) + "/frames_000001";
  plat::ManualClock mc;
  plat::ReplayCamera cam(mc);
  CHECK(cam.open(plat::ReplayConfig{seg, 32, 24, 10, false, false}) == fsw::dev::DevStatus::kOk);
  CHECK_EQUAL(3u, cam.frame_count());
  std::uint8_t px[32 * 24];
  fsw::dev::CameraFrameMeta m{};
  CHECK(cam.grab(px, sizeof px, m) == fsw::dev::DevStatus::kOk);
  CHECK_EQUAL(10, px[0]);
  fsw::dev::PoseSample p{};
  CHECK(cam.last_pose(p));
  DOUBLES_EQUAL(1.0, p.position_m[2], 1e-6);
}

TEST(LoggerApp, StopAndStartCommandsAndBadLengthIsCounted) {
  Rig r;
  CHECK(r.app.init(r.ctx) == fsw::Status::kOk);
  CHECK(r.command<logger::NoArgsCmd>(logger::kFcStop));
  CHECK_FALSE(r.app.recording());
  r.publish_pose(1.0);
  r.step();
  CHECK_EQUAL(0u, r.app.store().counters().packets_written);
  CHECK(r.command<logger::NoArgsCmd>(logger::kFcStart));
  CHECK(r.app.recording());
  struct Long {
    fsw::CmdHeader hdr;
    std::uint8_t extra[4];
  };
  CHECK_FALSE(r.command<Long>(logger::kFcStart));
  CHECK_FALSE(r.command<logger::NoArgsCmd>(9));
  CHECK_EQUAL(2u, r.app.cmd_error_count());
  CHECK(r.command<logger::NoArgsCmd>(fsw::kFcNoop));
}

TEST(LoggerApp, TableThatBreaksARuleIsRejected) {
  Rig r("record_every = [1, 2]\n");  // duplicate key -> syntax error
  CHECK(r.app.init(r.ctx) == fsw::Status::kError);
  CHECK(r.capture.total() >= 1);
}

TEST(LoggerApp, MismatchedArraysFailTheCrossRule) {
  Rig r;
  std::ofstream t(r.dir + "/logger.toml");
  t << "enabled = true\nroot_dir = \"" << r.dir << "/logs\"\nmax_total_mb = 1\ntlm_file_kb = 64\n"
    << "frames_per_segment = 10\nrecord_frames = true\nframe_every = 1\nrecord_mids = [0x0821, 0x0822]\n"
    << "record_every = [1]\npipe_depth = 16\nmax_packets_per_cycle = 16\nhk_period_us = 1000000\n";
  t.close();
  CHECK(r.app.init(r.ctx) == fsw::Status::kError);
  CHECK(r.capture.contains("record_mids"));
}

TEST(LoggerApp, MissingStorageIsReportedNotFatal) {
  Rig r("", "/proc/no_such_dir/logs");
  CHECK(r.app.init(r.ctx) == fsw::Status::kOk);
  CHECK_FALSE(r.app.recording());
  CHECK(r.capture.count_id(logger::kEvtStoreFailed) >= 1);
  CHECK_FALSE(r.command<logger::NoArgsCmd>(logger::kFcStart));
  r.publish_pose(1.0);
  r.step();  // must not crash
}

// A ground-activated table changes what is recorded at the start of the next cycle; one that
// would move or resize the store (open since start-up) is refused whole.
TEST(LoggerApp, GroundTableChangesWhatIsRecordedAndIsRefusedForTheStore) {
  Rig r;
  CHECK(r.app.init(r.ctx) == fsw::Status::kOk);
  CHECK_EQUAL(1u, r.tables.size());
  fsw::Table* t = r.tables.table_at(0);
  const std::uint32_t crc0 = t->crc();
  {
    std::ofstream f(r.dir + "/next.toml");
    f << r.table_text(r.dir + "/logs", "0x0821, 0x0899", "1, 1");
  }
  CHECK(t->stage((r.dir + "/next.toml").c_str()) == fsw::TableStatus::kOk);
  CHECK_TRUE(t->request_activate());
  r.step();
  CHECK(t->crc() != crc0);
  CHECK_TRUE(r.capture.contains("table activated"));
  const std::uint32_t before = r.app.store().counters().packets_written;
  r.publish_pose(1.0);
  fsw::TlmHeader other{};
  fsw::init_tlm(other, kOtherMid);
  CHECK(r.sb->publish(&other, sizeof other) == fsw::SbStatus::kOk);  // subscribed now
  r.step();
  CHECK_EQUAL(before + 2u, r.app.store().counters().packets_written);

  const std::uint32_t crc1 = t->crc();
  {
    std::ofstream f(r.dir + "/moved.toml");
    f << r.table_text(r.dir + "/elsewhere", "0x0821", "1");
  }
  CHECK(t->stage((r.dir + "/moved.toml").c_str()) == fsw::TableStatus::kOk);
  CHECK_TRUE(t->request_activate());
  r.step();
  CHECK_EQUAL(crc1, t->crc());
  CHECK_FALSE(t->pending());
  CHECK_TRUE(r.capture.contains("ground table refused: root_dir"));
}

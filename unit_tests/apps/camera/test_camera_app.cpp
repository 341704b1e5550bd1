// camera app shell on a real bus with a scripted camera: on-demand grabbing follows the
// consumers' CAMERA.SET_DEMAND, frames left in the source on purpose are not counted as drops,
// and bad demand commands are refused and counted.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "camera_app.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/frame_pool.hpp"
#include "fsw/sb.hpp"

using namespace camera;

namespace {

// A camera that makes one frame per tick() (sequence +1, or +2 when told to drop one) and
// counts the grabs that copied pixels (what rendering costs in SIL).
class ScriptedCamera final : public fsw::dev::CameraSource {
 public:
  std::uint16_t width() const override { return 640; }
  std::uint16_t height() const override { return 480; }
  fsw::dev::DevStatus grab(std::uint8_t* px, std::size_t cap, fsw::dev::CameraFrameMeta& meta) override {
    if (!pending_) return fsw::dev::DevStatus::kNoData;
    if (cap < 640u * 480u) return fsw::dev::DevStatus::kError;
    std::memset(px, static_cast<int>(seq_ & 0xFF), 640u * 480u);
    pending_ = false;
    meta.exposure_mid_us = t_us_;
    meta.exposure_us = 4000;
    meta.sequence = seq_;
    meta.width = 640;
    meta.height = 480;
    ++grabs;
    return fsw::dev::DevStatus::kOk;
  }
  void tick(std::uint64_t t_us, bool drop_one = false) {
    seq_ += drop_one ? 2 : 1;  // a newer frame replaces one never grabbed, as a driver does
    t_us_ = t_us;
    pending_ = true;
  }
  int grabs = 0;

 private:
  std::uint32_t seq_ = 0;
  std::uint64_t t_us_ = 0;
  bool pending_ = false;
};

std::string read_text(const char* path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Mid-exposure of frame i on the 200 Hz schedule (steps of 30 or 35 ms).
std::uint64_t frame_us(int i) { return 5000ull * static_cast<std::uint64_t>((i * 200) / 30); }

}  // namespace

TEST_GROUP(CameraApp) {
  fsw::LockstepClock clock;
  fsw::SoftwareBus* sb = nullptr;
  fsw::EventService* ev = nullptr;
  fsw::EventCapture cap;
  fsw::FramePool* pool = nullptr;
  fsw::AppContext ctx;
  ScriptedCamera cam;
  CameraApp* app = nullptr;
  fsw::PipeId frames = fsw::kInvalidPipe;
  char dir[64] = "/tmp/camera_app_test_XXXXXX";
  int frame_i = 0;

  void setup() override {
    // tables/camera.toml with grab_on_demand switched on, in a scratch tables directory.
    CHECK(mkdtemp(dir) != nullptr);
    std::string t = read_text("tables/camera.toml");
    const std::size_t k = t.find("grab_on_demand = false");
    CHECK(k != std::string::npos);
    t.replace(k, std::strlen("grab_on_demand = false"), "grab_on_demand = true");
    std::ofstream((std::string(dir) + "/camera.toml").c_str()) << t;
    sb = new fsw::SoftwareBus();
    fsw::EventConfig ec;
    ec.console = false;
    ev = new fsw::EventService(sb, &clock, ec);
    ev->add_sink(&cap);
    fsw::FramePoolConfig pc;
    pool = new fsw::FramePool(pc);
    ctx.sb = sb;
    ctx.events = ev;
    ctx.clock = &clock;
    ctx.tables_dir = dir;
    ctx.frames = pool;
    ctx.devices.down_camera = &cam;
    app = new CameraApp();
    app->attach(ctx);
    CHECK(app->init(ctx) == fsw::Status::kOk);
    sb->create_pipe("T_FRAMES", 64, frames);
    sb->subscribe(frames, kFrameMid, 64);
  }
  void teardown() override {
    delete app;
    delete pool;
    delete ev;
    delete sb;
    (void)unlink((std::string(dir) + "/camera.toml").c_str());
    (void)rmdir(dir);
  }
  // One camera tick: the source makes a frame, the app runs.
  void tick(bool drop_one = false) {
    const std::uint64_t t = frame_us(frame_i++);
    clock.advance_to(t);
    cam.tick(t, drop_one);
    app->cycle(t);
  }
  int published() {
    int n = 0;
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    std::size_t len = 0;
    while (sb->receive(frames, buf, sizeof buf, len) == fsw::SbStatus::kOk) ++n;
    return n;
  }
  void demand(std::uint8_t consumer, std::uint32_t period_us) {
    SetDemandCmd c{};
    fsw::init_packet(&c, kCmdMid, sizeof c);
    fsw::set_function_code(&c, kFcSetDemand);
    c.consumer = consumer;
    c.period_us = period_us;
    fsw::set_checksum(&c, sizeof c);
    sb->publish(&c, sizeof c);
  }
};

TEST(CameraApp, GrabsEveryFrameUntilAConsumerRegistersADemand) {
  for (int i = 0; i < 9; ++i) tick();
  CHECK_EQUAL(9, cam.grabs);
  CHECK_EQUAL(9, published());
  CHECK_EQUAL(0u, app->hk().frames_not_demanded);
}

TEST(CameraApp, TenHertzDemandGrabsOneFrameInThreeAndCountsNoDrops) {
  demand(kConsumerVision, 100000);
  for (int i = 0; i < 30; ++i) tick();
  CHECK_EQUAL(10, cam.grabs);
  CHECK_EQUAL(10, published());
  CHECK_EQUAL(20u, app->hk().frames_not_demanded);
  // The frames left in the source replaced each other there: not drops.
  CHECK_EQUAL(0u, app->hk().frames_dropped);
  CHECK(cap.contains("consumer 0 takes 100000 us frames"));
  CHECK_EQUAL(1, app->cmd_count());
}

TEST(CameraApp, ASourceDropIsStillCountedBetweenDemandedFrames) {
  demand(kConsumerVision, 100000);
  for (int i = 0; i < 6; ++i) tick();
  tick(true);  // the source loses a frame where the app does not grab
  for (int i = 0; i < 5; ++i) tick();
  CHECK_EQUAL(1u, app->hk().frames_dropped);
}

TEST(CameraApp, NoDemandMeansNoGrabsAndResumingGrabsAtOnce) {
  demand(kConsumerVision, 100000);
  tick();
  demand(kConsumerVision, 0);
  for (int i = 0; i < 20; ++i) tick();
  CHECK_EQUAL(1, cam.grabs);
  demand(kConsumerVision, 100000);
  tick();
  CHECK_EQUAL(2, cam.grabs);
}

TEST(CameraApp, BadDemandIsRefusedCountedAndChangesNothing) {
  demand(FrameDemand::kMaxConsumers, 100000);  // no such consumer slot
  demand(kConsumerVision, 5);                  // 200 kHz
  tick();
  CHECK_EQUAL(2, app->cmd_error_count());
  CHECK(cap.contains("demand refused"));
  for (int i = 0; i < 5; ++i) tick();
  CHECK_EQUAL(6, cam.grabs);  // still unregistered: every frame
  // Wrong length: the base class refuses it before the handler sees it.
  SetDemandCmd c{};
  fsw::init_packet(&c, kCmdMid, sizeof c - 2);
  fsw::set_function_code(&c, kFcSetDemand);
  fsw::set_checksum(&c, sizeof c - 2);
  CHECK_FALSE(app->dispatch_command(&c, sizeof c - 2));
  CHECK_EQUAL(3, app->cmd_error_count());
}

// vision app shell on a real bus, frame pool and lockstep worker: the processing rate
// (process_rate_hz of a 30 Hz stream), idle and resume (VISION.SET_ACTIVE), the camera demand
// it sends (CAMERA.SET_DEMAND), and refusal of bad commands and rate tables.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "app_bus_rig.hpp"
#include "camera_msgs.hpp"
#include "fsw/clock.hpp"
#include "fsw/event.hpp"
#include "fsw/frame_pool.hpp"
#include "fsw/sb.hpp"
#include "fsw/worker.hpp"
#include "vision_app.hpp"

using namespace vision;

namespace {

class TestHost final : public fsw::WorkerHost {
 public:
  TestHost(fsw::SoftwareBus& sb, const fsw::Clock& c) : sb_(sb), clock_(c) {}
  fsw::Worker* create_worker(fsw::WorkerTask& task, const fsw::WorkerConfig& cfg) override {
    if (worker) return nullptr;
    worker.reset(new fsw::Worker(task, sb_, clock_, cfg));
    return worker->start() ? worker.get() : nullptr;
  }
  std::unique_ptr<fsw::Worker> worker;

 private:
  fsw::SoftwareBus& sb_;
  const fsw::Clock& clock_;
};

}  // namespace

using test_support::frame_us;
using test_support::read_text;

TEST_GROUP_BASE(VisionApp, test_support::AppBusRig) {
  fsw::FramePool* pool = nullptr;
  TestHost* host = nullptr;
  VisionApp* app = nullptr;
  fsw::PipeId demand_pipe = fsw::kInvalidPipe;
  char dir[64] = "/tmp/vision_app_test_XXXXXX";
  bool have_dir = false;
  int frame_i = 0;
  std::uint32_t seq = 0;

  void setup() override {
    open_bus();
    pool = new fsw::FramePool(fsw::FramePoolConfig{});
    host = new TestHost(*sb, clock);
    ctx.tables_dir = "tables";
    ctx.frames = pool;
    ctx.workers = host;
    sb->create_pipe("T_DEMAND", 16, demand_pipe);
    sb->subscribe(demand_pipe, camera::kCmdMid, 16);
    app = new VisionApp();
    app->attach(ctx);
  }
  void teardown() override {
    delete app;
    delete host;
    delete pool;
    close_bus();
    if (have_dir) {
      (void)unlink((std::string(dir) + "/vision.toml").c_str());
      (void)unlink((std::string(dir) + "/camera.toml").c_str());
      (void)rmdir(dir);
    }
  }
  // The flight tables with one vision.toml line replaced, in a scratch directory.
  void tables_with(const char* old_line, const char* new_line) {
    CHECK(mkdtemp(dir) != nullptr);
    have_dir = true;
    std::string v = read_text("tables/vision.toml");
    const std::size_t k = v.find(old_line);
    CHECK(k != std::string::npos);
    v.replace(k, std::strlen(old_line), new_line);
    std::ofstream((std::string(dir) + "/vision.toml").c_str()) << v;
    std::ofstream((std::string(dir) + "/camera.toml").c_str()) << read_text("tables/camera.toml");
    ctx.tables_dir = dir;
  }
  // The camera's part of one 30 Hz tick: a frame in the pool and CAMERA.FRAME; then vision's
  // cycle and the worker's lockstep step.
  void tick() {
    const std::uint64_t t = frame_us(frame_i++);
    clock.advance_to(t);
    fsw::FrameHandle h;
    std::uint8_t* px = nullptr;
    CHECK(pool->acquire(h, px));
    std::memset(px, 128, pool->frame_bytes());
    fsw::dev::CameraFrameMeta meta;
    meta.exposure_mid_us = t;
    meta.sequence = ++seq;
    meta.width = 640;
    meta.height = 480;
    CHECK(pool->publish(h, meta));
    camera::FramePkt f{};
    fsw::init_tlm(f, camera::kFrameMid);
    f.handle = h;
    f.exposure_mid_us = t;
    f.sequence = seq;
    f.width = 640;
    f.height = 480;
    f.quat_wxyz[0] = 1;
    f.flags = camera::kFramePoseValid;
    sb->publish(&f, sizeof f);
    app->cycle(t);
    host->worker->step(t);
  }
  void set_active(std::uint8_t a) {
    SetActiveCmd c{};
    fsw::init_packet(&c, kCmdMid, sizeof c);
    fsw::set_function_code(&c, kFcSetActive);
    c.active = a;
    fsw::set_checksum(&c, sizeof c);
    sb->publish(&c, sizeof c);
  }
  // Period of the newest CAMERA.SET_DEMAND vision sent (-1: none since the last call).
  long last_demand_us() {
    long p = -1;
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    std::size_t len = 0;
    while (sb->receive(demand_pipe, buf, sizeof buf, len) == fsw::SbStatus::kOk) {
      if (len != sizeof(camera::SetDemandCmd) || fsw::get_function_code(buf) != camera::kFcSetDemand) continue;
      camera::SetDemandCmd c;
      std::memcpy(&c, buf, sizeof c);
      CHECK_EQUAL(camera::kConsumerVision, c.consumer);
      CHECK(fsw::checksum_valid(buf, len));
      p = static_cast<long>(c.period_us);
    }
    return p;
  }
  std::uint32_t posted() const { return host->worker->stats().posted; }
};

TEST(VisionApp, TenHertzTakesEveryThirdFrameAndAsksTheCameraForThem) {
  CHECK(app->init(ctx) == fsw::Status::kOk);  // tables/vision.toml: process_rate_hz = 10
  for (int i = 0; i < 30; ++i) tick();
  CHECK_EQUAL(10u, posted());
  CHECK_EQUAL(10u, app->task().processed.load());
  CHECK_EQUAL(100000L, last_demand_us());
}

TEST(VisionApp, IdleTakesNoFramesTellsTheCameraAndResumesAtOnce) {
  CHECK(app->init(ctx) == fsw::Status::kOk);
  tick();
  CHECK_EQUAL(1u, posted());
  CHECK_EQUAL(100000L, last_demand_us());
  set_active(0);
  for (int i = 0; i < 30; ++i) tick();
  CHECK_EQUAL(1u, posted());
  CHECK_EQUAL(0L, last_demand_us());
  CHECK(cap.contains("idle: no frames taken"));
  set_active(1);
  tick();  // the first frame after the pause is due, whatever the last one taken was
  CHECK_EQUAL(2u, posted());
  CHECK_EQUAL(100000L, last_demand_us());
  CHECK(cap.contains("processing resumed"));
  CHECK_EQUAL(2, app->cmd_count());
}

TEST(VisionApp, HousekeepingShowsIdleAndTheFramesPassedOver) {
  CHECK(app->init(ctx) == fsw::Status::kOk);
  fsw::PipeId hk = fsw::kInvalidPipe;
  sb->create_pipe("T_HK", 4, hk);
  sb->subscribe_latest(hk, kHkMid);
  set_active(0);
  for (int i = 0; i < 30; ++i) tick();  // hk_divisor = 30
  alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
  std::size_t len = 0;
  CHECK(sb->receive(hk, buf, sizeof buf, len) == fsw::SbStatus::kOk);
  CHECK_EQUAL(sizeof(HkPkt), len);
  HkPkt p;
  std::memcpy(&p, buf, sizeof p);
  CHECK_EQUAL(0, p.active);
  CHECK_EQUAL(30u, p.frames_not_due);
  CHECK_EQUAL(0u, p.frames_processed);
}

TEST(VisionApp, BadActiveValueIsRefusedAndCounted) {
  CHECK(app->init(ctx) == fsw::Status::kOk);
  set_active(2);
  tick();
  CHECK_EQUAL(1, app->cmd_error_count());
  CHECK(cap.contains("active 2 invalid"));
  CHECK_EQUAL(1u, posted());  // still processing
}

TEST(VisionApp, AllowIdleFalseRefusesIdle) {
  tables_with("allow_idle = true", "allow_idle = false");
  CHECK(app->init(ctx) == fsw::Status::kOk);
  set_active(0);
  for (int i = 0; i < 6; ++i) tick();
  CHECK_EQUAL(1, app->cmd_error_count());
  CHECK(cap.contains("idle refused"));
  CHECK_EQUAL(2u, posted());
}

TEST(VisionApp, FullCameraRateTakesEveryFrame) {
  tables_with("process_rate_hz = 10.0", "process_rate_hz = 30.0");
  CHECK(app->init(ctx) == fsw::Status::kOk);
  for (int i = 0; i < 12; ++i) tick();
  CHECK_EQUAL(12u, posted());
  CHECK_EQUAL(33333L, last_demand_us());
}

TEST(VisionApp, RateAboveTheCameraRateIsRefusedAtStartUp) {
  tables_with("process_rate_hz = 10.0", "process_rate_hz = 60.0");
  CHECK(app->init(ctx) == fsw::Status::kError);
  CHECK(cap.contains("process_rate_hz 60.00 must be > 0 and <= the camera rate_hz 30.00"));
}

TEST(VisionApp, RateOutsideTheSchemaRangeIsRefusedByTheTable) {
  tables_with("process_rate_hz = 10.0", "process_rate_hz = 0.1");
  CHECK(app->init(ctx) == fsw::Status::kError);
  CHECK(cap.contains("process_rate_hz"));
}

TEST(VisionApp, IngressRetryBaselineBelowTheMinimumIsRefusedByTheTable) {
  // The retry could never find a reference: refused, not silently never tried.
  tables_with("retry_baseline_m = 0.2", "retry_baseline_m = 0.08");
  CHECK(app->init(ctx) == fsw::Status::kError);
  CHECK(cap.contains("retry_baseline_m"));
}

TEST(VisionApp, ReferenceCapBelowTheMinimumBaselineIsRefusedByTheTable) {
  // No pair could ever be used: the table is refused, not flown blind.
  tables_with("max_baseline_m = 0.3", "max_baseline_m = 0.05");
  CHECK(app->init(ctx) == fsw::Status::kError);
  CHECK(cap.contains("max_baseline_m"));
}

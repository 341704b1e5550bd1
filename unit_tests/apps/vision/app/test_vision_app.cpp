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
#include "msg/camera_msgs.hpp"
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

// The camera's part of one 30 Hz tick at time t: a frame in the pool and CAMERA.FRAME.
void publish_frame(fsw::FramePool& pool, fsw::SoftwareBus& sb, std::uint64_t t, std::uint32_t seq) {
  fsw::FrameHandle h;
  std::uint8_t* px = nullptr;
  CHECK(pool.acquire(h, px));
  std::memset(px, 128, pool.frame_bytes());
  fsw::dev::CameraFrameMeta meta;
  meta.exposure_mid_us = t;
  meta.sequence = seq;
  meta.width = 640;
  meta.height = 480;
  CHECK(pool.publish(h, meta));
  camera::FramePkt f{};
  fsw::init_tlm(f, camera::kFrameMid);
  f.handle = h;
  f.exposure_mid_us = t;
  f.sequence = seq;
  f.width = 640;
  f.height = 480;
  f.quat_wxyz[0] = 1;
  f.flags = camera::kFramePoseValid;
  sb.publish(&f, sizeof f);
}

}  // namespace

using test_support::frame_us;

namespace {
// A 10 Hz cap with the pipeline modelled at 30 ms: every third frame of the 30 Hz stream.
const char* const kTenHertz = "process_rate_hz = 10.0\nworker_latency_us = 30000";
}  // namespace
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
    pool = new fsw::FramePool(fsw::FramePoolConfig{8, 640, 480});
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
    delete host;  // the worker references the app's task: destroyed first (as the executive does)
    delete app;
    delete pool;
    close_bus();
    if (have_dir) {
      (void)unlink((std::string(dir) + "/vision.toml").c_str());
      (void)unlink((std::string(dir) + "/camera.toml").c_str());
      (void)rmdir(dir);
    }
  }
  // The flight tables with one vision.toml line replaced (or, old_line nullptr, new_line
  // added at the top: a key the flight file leaves at its default), in a scratch directory.
  void tables_with(const char* old_line, const char* new_line) {
    CHECK(mkdtemp(dir) != nullptr);
    have_dir = true;
    std::string v = read_text("tables/vision.toml");
    if (old_line == nullptr) {
      v = std::string(new_line) + "\n" + v;
    } else {
      const std::size_t k = v.find(old_line);
      CHECK(k != std::string::npos);
      v.replace(k, std::strlen(old_line), new_line);
    }
    std::ofstream((std::string(dir) + "/vision.toml").c_str()) << v;
    std::ofstream((std::string(dir) + "/camera.toml").c_str()) << read_text("tables/camera.toml");
    ctx.tables_dir = dir;
  }
  // The camera's part of one 30 Hz tick: a frame in the pool and CAMERA.FRAME; then vision's
  // cycle and the worker's lockstep step.
  void tick() {
    const std::uint64_t t = frame_us(frame_i++);
    clock.advance_to(t);
    publish_frame(*pool, *sb, t, ++seq);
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
  // A ground table (tables_with's scratch vision.toml) staged and released the way the
  // executive's EXEC.TABLE_LOAD + TABLE_ACTIVATE do; the app decides at its next cycle.
  void stage_ground_table(const char* old_line, const char* new_line) {
    tables_with(old_line, new_line);
    fsw::Table& table = const_cast<fsw::Table&>(app->table());
    CHECK(fsw::TableStatus::kOk == table.stage((std::string(dir) + "/vision.toml").c_str(), ev, "vision"));
    CHECK(table.request_activate());
  }
};

TEST(VisionApp, UncappedVisionIsOfferedEveryFrameAndRunsTheNewestWhenFree) {
  // The flight default: process_rate_hz 0, the worker modelled at 100 ms a frame. Every frame
  // is offered; the worker runs the newest whenever it is free (about one in three or four).
  CHECK(app->init(ctx) == fsw::Status::kOk);
  for (int i = 0; i < 30; ++i) tick();
  CHECK_EQUAL(30u, posted());
  const std::uint32_t processed = app->task().processed.load();
  CHECK_TEXT(processed >= 7 && processed <= 10, std::to_string(processed).c_str());
  CHECK(host->worker->stats().skipped >= 30u - processed - 1);
  // The lockstep camera is asked for a frame each modelled run: no frame rendered for nothing.
  CHECK_EQUAL(100000L, last_demand_us());
}

TEST(VisionApp, TenHertzTakesEveryThirdFrameAndAsksTheCameraForThem) {
  tables_with(nullptr, kTenHertz);
  CHECK(app->init(ctx) == fsw::Status::kOk);
  for (int i = 0; i < 30; ++i) tick();
  CHECK_EQUAL(10u, posted());
  CHECK_EQUAL(10u, app->task().processed.load());
  CHECK_EQUAL(100000L, last_demand_us());
}

TEST(VisionApp, IdleTakesNoFramesTellsTheCameraAndResumesAtOnce) {
  tables_with(nullptr, kTenHertz);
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
  tables_with(nullptr, "allow_idle = false\nprocess_rate_hz = 10.0\nworker_latency_us = 30000");
  CHECK(app->init(ctx) == fsw::Status::kOk);
  set_active(0);
  for (int i = 0; i < 6; ++i) tick();
  CHECK_EQUAL(1, app->cmd_error_count());
  CHECK(cap.contains("idle refused"));
  CHECK_EQUAL(2u, posted());
}

TEST(VisionApp, FullCameraRateTakesEveryFrame) {
  tables_with(nullptr, "process_rate_hz = 30.0\nworker_latency_us = 30000");
  CHECK(app->init(ctx) == fsw::Status::kOk);
  for (int i = 0; i < 12; ++i) tick();
  CHECK_EQUAL(12u, posted());
  CHECK_EQUAL(33333L, last_demand_us());
}

TEST(VisionApp, RateAboveTheCameraRateIsRefusedAtStartUp) {
  tables_with(nullptr, "process_rate_hz = 60.0");
  CHECK(app->init(ctx) == fsw::Status::kError);
  CHECK(cap.contains("process_rate_hz 60.00 must be 0 (uncapped) or <= the camera rate_hz 30.00"));
}

TEST(VisionApp, RateOutsideTheSchemaRangeIsRefusedByTheTable) {
  tables_with(nullptr, "process_rate_hz = -1.0");
  CHECK(app->init(ctx) == fsw::Status::kError);
  CHECK(cap.contains("process_rate_hz"));
}

TEST(VisionApp, IngressRetryBaselineBelowTheMinimumIsRefusedByTheTable) {
  // The retry could never find a reference: refused, not silently never tried.
  tables_with(nullptr, "ingress.retry_baseline_m = 0.08");
  CHECK(app->init(ctx) == fsw::Status::kError);
  CHECK(cap.contains("retry_baseline_m"));
}

TEST(VisionApp, ReferenceCapBelowTheMinimumBaselineIsRefusedByTheTable) {
  // No pair could ever be used: the table is refused, not flown blind.
  tables_with(nullptr, "tracker.max_baseline_m = 0.05");
  CHECK(app->init(ctx) == fsw::Status::kError);
  CHECK(cap.contains("max_baseline_m"));
}

namespace {

// Every key of the vision table written out with the value the flight table flew before the
// parameters were declared once. The declared defaults must reproduce it exactly: the same
// dump, so the same CRC in VISION.HK and the same flight.
const char* const kEveryKeyAsFlown = R"(mode = "landing"
refine_correspondences = true
hk_divisor = 30
worker_latency_us = 100000
process_rate_hz = 0.0
allow_idle = true
[detector]
kind = "censure"
num_scales = 4
response_threshold = 6.0
harris_ratio_max = 10.0
max_features = 600
bucket_cols = 8
bucket_rows = 6
border_px = 24
[matcher]
max_hamming = 60
ratio = 0.8
mutual = true
track_radius_px = 144.0
max_scale_diff = 1
predict_motion = true
[ransac]
threshold_px = 1.5
max_iterations = 400
confidence = 0.999
refine_rounds = 3
seed = 12345
[tracker]
min_tracked = 60
history = 20
keyframe_spacing_m = 0.02
min_baseline_m = 0.12
max_baseline_m = 0.3
preferred_baseline_m = 0.2
[landing]
min_matches = 40
min_floor_inliers = 30
min_platform_inliers = 12
min_floor_inlier_ratio = 0.25
align_homographies = true
parallel_platform = true
aim_box_centre = true
min_edge_margin_px = 4.0
max_rotation_disagreement_rad = 0.15
max_normal_angle_rad = 0.35
[ingress]
min_opening_outliers = 16
max_inliers_in_opening = 2
cell_px = 16
min_edge_step_dn = 6.0
min_opening_frac = 0.06
require_closed_box = true
max_axial_baseline_ratio = 0.5
retry_baseline_m = 0.2
[diag]
period_frames = 30
jpeg_quality = 60
)";

}  // namespace

TEST(VisionApp, DeclaredDefaultsAreTheValuesTheFlightTableFlew) {
  fsw::Table shipped(kTableSchema), every_key(kTableSchema);
  CHECK(shipped.load("tables/vision.toml") == fsw::TableStatus::kOk);
  CHECK(every_key.load_string(kEveryKeyAsFlown, "every_key") == fsw::TableStatus::kOk);
  CHECK(shipped.activate());
  CHECK(every_key.activate());
  CHECK_EQUAL(every_key.crc(), shipped.crc());
  AppParams p;
  CHECK(read_params(shipped.active(), p));
  CHECK_EQUAL(16, p.pipeline.ingress.min_opening_outliers);
  DOUBLES_EQUAL(4.0, p.pipeline.landing.min_edge_margin_px, 0);
  CHECK(p.pipeline.detector.kind == DetectorKind::kCenSurE);
  CHECK(p.pipeline.descriptor == DescriptorKind::kRingBinary);
  CHECK(p.mode == Mode::kLanding);
}

TEST(VisionApp, OrbDetectorNameSelectsTheOrbDescriptor) {
  fsw::Table t(kTableSchema);
  CHECK(t.load_string("mode = \"ingress\"\ndetector.kind = \"orb\"\n", "orb") == fsw::TableStatus::kOk);
  CHECK(t.activate());
  AppParams p;
  CHECK(read_params(t.active(), p));
  CHECK(p.pipeline.detector.kind == DetectorKind::kOrb);
  CHECK(p.pipeline.descriptor == DescriptorKind::kOrb);
  CHECK(p.mode == Mode::kIngress);
}

TEST(VisionApp, UnknownDetectorNameIsRefusedByTheTable) {
  fsw::Table t(kTableSchema);
  CHECK(t.load_string("detector.kind = \"sift\"\n", "sift") != fsw::TableStatus::kOk);
}

TEST(VisionApp, GroundTableIsTakenAtTheNextCycleAndItsRateApplied) {
  CHECK(app->init(ctx) == fsw::Status::kOk);
  const std::uint32_t crc0 = app->table().crc();
  stage_ground_table(nullptr, "process_rate_hz = 10.0");
  for (int i = 0; i < 6; ++i) tick();
  CHECK(crc0 != app->table().crc());
  CHECK(cap.contains("table activated"));
  DOUBLES_EQUAL(10.0, app->params().process_rate_hz, 0);
  CHECK_EQUAL(2u, posted());  // every third frame from the first cycle on
  CHECK_EQUAL(100000L, last_demand_us());
}

TEST(VisionApp, GroundTableChangingABufferSizeIsRefusedAndTheActiveOneKept) {
  CHECK(app->init(ctx) == fsw::Status::kOk);
  const std::uint32_t crc0 = app->table().crc();
  stage_ground_table(nullptr, "detector.max_features = 800");
  tick();
  CHECK_EQUAL(crc0, app->table().crc());
  CHECK(cap.contains("detector.max_features is fixed at start-up"));
  CHECK_EQUAL(600, app->params().pipeline.detector.max_features);
}

TEST(VisionApp, GroundTableFasterThanTheCameraIsRefusedInFlight) {
  CHECK(app->init(ctx) == fsw::Status::kOk);
  const std::uint32_t crc0 = app->table().crc();
  stage_ground_table(nullptr, "process_rate_hz = 60.0");
  for (int i = 0; i < 3; ++i) tick();
  CHECK_EQUAL(crc0, app->table().crc());
  CHECK(cap.contains("process_rate_hz 60.00 must be 0 (uncapped) or <= the camera rate_hz 30.00"));
  CHECK_EQUAL(3u, posted());  // still uncapped: every frame offered
}

// The worker's fault seam (the SIL wires it to a scenario's vision_hang / vision_throw): a
// hung run is caught by its 1 s deadline, a throwing run at the worker boundary; either makes
// VISION.HK report vision unavailable with one event, no waypoint comes, and the frame slots
// all come back; health returns with the first run that completes.
namespace {
class FakeSeam final : public fsw::dev::WorkerFaultSeam {
 public:
  fsw::dev::WorkerFault fault = fsw::dev::WorkerFault::kNone;
  std::uint64_t until_us = 0;
  fsw::dev::WorkerFault at_run(std::uint64_t, std::uint64_t& hang_until_us) override {
    hang_until_us = until_us;
    return fault;
  }
};
}  // namespace

TEST_GROUP_BASE(VisionWorkerFault, test_support::AppBusRig) {
  fsw::FramePool* pool = nullptr;
  TestHost* host = nullptr;
  VisionApp* app = nullptr;
  FakeSeam seam;
  fsw::PipeId wp = fsw::kInvalidPipe, hk = fsw::kInvalidPipe;
  int frame_i = 0;
  std::uint32_t seq = 0;
  void setup() override {
    open_bus();
    pool = new fsw::FramePool(fsw::FramePoolConfig{8, 640, 480});
    host = new TestHost(*sb, clock);
    ctx.tables_dir = "tables";
    ctx.frames = pool;
    ctx.workers = host;
    ctx.devices.vision_worker_fault = &seam;
    sb->create_pipe("T_WP", 64, wp);
    sb->subscribe(wp, kWaypointMid, 64);
    sb->create_pipe("T_HK", 4, hk);
    sb->subscribe_latest(hk, kHkMid);
    app = new VisionApp();
    app->attach(ctx);
    CHECK(app->init(ctx) == fsw::Status::kOk);
  }
  void teardown() override {
    delete host;
    delete app;
    delete pool;
    close_bus();
  }
  void tick() {
    const std::uint64_t t = frame_us(frame_i++);
    clock.advance_to(t);
    publish_frame(*pool, *sb, t, ++seq);
    app->cycle(t);
    host->worker->step(t);
  }
  std::size_t waypoints() {
    std::size_t n = 0, len = 0;
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    while (sb->receive(wp, buf, sizeof buf, len) == fsw::SbStatus::kOk) ++n;
    return n;
  }
  HkPkt last_hk() {
    HkPkt p{};
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    std::size_t len = 0;
    if (sb->receive(hk, buf, sizeof buf, len) == fsw::SbStatus::kOk && len == sizeof p) std::memcpy(&p, buf, sizeof p);
    return p;
  }
};

TEST(VisionWorkerFault, AHungWorkerIsCaughtByItsDeadlineAndComesBack) {
  for (int i = 0; i < 15; ++i) tick();
  CHECK(waypoints() > 0);
  const int free_before = pool->free_count();
  seam.fault = fsw::dev::WorkerFault::kHang;
  seam.until_us = frame_us(frame_i) + 2000000;  // 2 s from now
  for (int i = 0; i < 45; ++i) tick();  // to 2.0 s: the hang (to 2.5 s) goes on
  seam.fault = fsw::dev::WorkerFault::kNone;
  CHECK(cap.contains("vision worker hung"));
  CHECK_EQUAL(1u, cap.count_id(kEvtWorker, "vision"));
  // Only the run in progress when the hang started may have published.
  CHECK(waypoints() <= 1u);
  for (int i = 0; i < 45; ++i) tick();  // past the hang's end: runs complete again
  CHECK(waypoints() > 0u);
  CHECK(cap.contains("vision worker back (hung"));
  CHECK_EQUAL(0, static_cast<int>(last_hk().worker_state));
  CHECK(app->task().hangs.load() >= 1u);
  CHECK_EQUAL(free_before, static_cast<int>(pool->free_count()));  // every slot came back
}

TEST(VisionWorkerFault, AThrowingWorkerIsCaughtAtItsBoundaryCountedAndReported) {
  for (int i = 0; i < 15; ++i) tick();
  (void)waypoints();
  const int free_before = pool->free_count();
  seam.fault = fsw::dev::WorkerFault::kThrow;
  for (int i = 0; i < 30; ++i) tick();
  CHECK(waypoints() <= 1u);  // the run started before the fault may still publish
  const HkPkt bad = last_hk();
  CHECK_EQUAL(static_cast<int>(WorkerHealth::kThrew), static_cast<int>(bad.worker_state));
  CHECK(bad.worker_exceptions >= 5);
  CHECK_EQUAL(1u, cap.count_id(kEvtWorker, "vision"));  // one event, not one per run
  CHECK(cap.contains("vision worker threw"));
  seam.fault = fsw::dev::WorkerFault::kNone;
  for (int i = 0; i < 30; ++i) tick();
  CHECK(waypoints() > 0);
  CHECK_EQUAL(0, static_cast<int>(last_hk().worker_state));
  CHECK(cap.contains("vision worker back (throwing"));
  CHECK_EQUAL(free_before, static_cast<int>(pool->free_count()));
}

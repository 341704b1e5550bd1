// camera app shell on a real bus with a scripted camera: on-demand grabbing follows the
// consumers' CAMERA.SET_DEMAND, frames left in the source on purpose are not counted as drops,
// and bad demand commands are refused and counted; a frame waits for a pose state past its
// exposure, so its pose is interpolated and not the older newest state.
#include <CppUTest/TestHarness.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "app_bus_rig.hpp"
#include "msg/pose_msgs.hpp"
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

}  // namespace

using test_support::frame_us;
using test_support::read_text;

TEST_GROUP_BASE(CameraApp, test_support::AppBusRig) {
  fsw::FramePool* pool = nullptr;
  ScriptedCamera cam;
  CameraApp* app = nullptr;
  fsw::PipeId frames = fsw::kInvalidPipe;
  char dir[64] = "/tmp/camera_app_test_XXXXXX";
  int frame_i = 0;

  std::uint64_t next_pose_us = 0;

  // tables/camera.toml with grab_on_demand switched on, in a scratch tables directory. The
  // demand tests announce at once (no pose source in them); the pose tests keep the default
  // pose_wait_us. The shipped file leaves both keys at their defaults, so they are appended.
  void write_table(bool wait_for_pose) {
    std::string t = read_text("tables/camera.toml");
    CHECK(t.find("grab_on_demand =") == std::string::npos && t.find("pose_wait_us =") == std::string::npos);
    t += "grab_on_demand = true\n";
    if (!wait_for_pose) t += "pose_wait_us = 0\n";
    std::ofstream((std::string(dir) + "/camera.toml").c_str()) << t;
  }
  void start_app() {
    app = new CameraApp();
    app->attach(ctx);
    CHECK(app->init(ctx) == fsw::Status::kOk);
  }
  void restart_waiting_for_pose() {
    delete app;
    write_table(true);
    start_app();
  }

  void setup() override {
    CHECK(mkdtemp(dir) != nullptr);
    write_table(false);
    open_bus();
    fsw::FramePoolConfig pc;
    pool = new fsw::FramePool(pc);
    ctx.tables_dir = dir;
    ctx.frames = pool;
    ctx.devices.down_camera = &cam;
    start_app();
    sb->create_pipe("T_FRAMES", 64, frames);
    sb->subscribe(frames, kFrameMid, 64);
  }
  void teardown() override {
    delete app;
    delete pool;
    close_bus();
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
  // POSE.STATE as the pose app sends it: 100 Hz states of a vehicle moving at 1 m/s along x,
  // each arriving latency_us after its time of validity (motion capture is late).
  void send_poses_until(std::uint64_t now_us, std::uint64_t latency_us) {
    for (int i = 0; i < 1000 && next_pose_us + latency_us <= now_us; ++i, next_pose_us += 10000) {
      pose::VehicleStatePkt s{};
      fsw::init_tlm(s, pose::kPoseStateMid);
      s.time_us = next_pose_us;
      s.position_m[0] = static_cast<double>(next_pose_us) * 1e-6;
      s.position_m[2] = 1.0;
      s.quat_wxyz[0] = 1.0;
      s.flags = pose::kFlagValid;
      sb->publish(&s, sizeof s);
    }
  }
  // One camera tick with the pose source running latency_us late.
  void tick_with_poses(std::uint64_t latency_us) {
    const std::uint64_t t = frame_us(frame_i++);
    clock.advance_to(t);
    send_poses_until(t, latency_us);
    cam.tick(t);
    app->cycle(t);
  }
  bool next_frame(FramePkt& out) {
    alignas(8) std::uint8_t buf[fsw::kMaxPacketSize];
    std::size_t len = 0;
    if (sb->receive(frames, buf, sizeof buf, len) != fsw::SbStatus::kOk || len != sizeof out) return false;
    std::memcpy(&out, buf, sizeof out);
    return true;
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

TEST(CameraApp, AFrameWaitsForAPosePastItsExposureAndCarriesTheInterpolatedPose) {
  restart_waiting_for_pose();
  // At grab time the newest state is 10-20 ms older than the exposure: holding it would put
  // the camera 10-20 mm behind at 1 m/s.
  tick_with_poses(10000);
  FramePkt f{};
  CHECK_FALSE(next_frame(f));
  CHECK_EQUAL(0u, app->hk().frames_published);
  bool first = true;
  std::uint64_t last_exposure_us = 0;
  for (int i = 0; i < 8; ++i) {
    tick_with_poses(10000);
    CHECK(next_frame(f));  // the previous tick's frame, now bracketed
    FramePkt extra{};
    CHECK_FALSE(next_frame(extra));  // this tick's frame still waits
    CHECK(first || f.exposure_mid_us > last_exposure_us);
    first = false;
    last_exposure_us = f.exposure_mid_us;
    CHECK_EQUAL(kFramePoseValid, f.flags & (kFramePoseValid | kFramePoseExtrap));
    DOUBLES_EQUAL(static_cast<double>(f.exposure_mid_us) * 1e-6, f.position_m[0], 1e-9);
    // The handle is live in the pool: a reader can retain it.
    CHECK(pool->retain(f.handle));
    pool->release(f.handle);
  }
  CHECK_EQUAL(0u, app->hk().frames_pose_nearest);
}

TEST(CameraApp, WithoutALaterPoseAFrameGoesOutAfterTheWaitWithTheNearestOrNoneAndIsCounted) {
  restart_waiting_for_pose();
  tick_with_poses(10000);
  tick_with_poses(10000);
  FramePkt f{};
  CHECK(next_frame(f));
  // The pose source stops: the next frames wait pose_wait_us (60 ms), then go out in order
  // with the newest state (flagged "nearest", counted) while it is within pose_max_gap_us
  // (50 ms) of the exposure, and with no pose after that.
  const std::uint64_t last_state_us = next_pose_us - 10000;
  int nearest = 0, none = 0;
  std::uint64_t last_exposure_us = f.exposure_mid_us;
  for (int i = 0; i < 6; ++i) {
    tick();
    while (next_frame(f)) {
      CHECK(f.exposure_mid_us > last_exposure_us);
      last_exposure_us = f.exposure_mid_us;
      CHECK(clock.now_us() >= f.exposure_mid_us + 60000);
      if (f.exposure_mid_us - last_state_us <= 50000) {
        ++nearest;
        CHECK_EQUAL(kFramePoseExtrap, f.flags & (kFramePoseValid | kFramePoseExtrap));
        DOUBLES_EQUAL(static_cast<double>(last_state_us) * 1e-6, f.position_m[0], 1e-9);
      } else {
        ++none;
        CHECK_EQUAL(0u, f.flags & (kFramePoseValid | kFramePoseExtrap));
      }
    }
  }
  CHECK(nearest >= 1);
  CHECK(none >= 2);
  CHECK_EQUAL(static_cast<std::uint32_t>(nearest), app->hk().frames_pose_nearest);
  CHECK_EQUAL(static_cast<std::uint32_t>(none), app->hk().frames_no_pose);
  CHECK(cap.contains("has no pose at exposure"));
}

TEST(CameraApp, ShippedTableWaitsLongerThanTheSimulatedPoseLatencyPlusOnePeriod) {
  restart_waiting_for_pose();
  // Two ticks of 30 Hz frames with poses 25 ms late: still interpolated, never the nearest.
  for (int i = 0; i < 10; ++i) tick_with_poses(25000);
  FramePkt f{};
  int seen = 0;
  while (next_frame(f)) {
    ++seen;
    CHECK_EQUAL(kFramePoseValid, f.flags & (kFramePoseValid | kFramePoseExtrap));
  }
  CHECK(seen >= 8);
  CHECK_EQUAL(0u, app->hk().frames_pose_nearest);
}

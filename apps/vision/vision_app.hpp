// Vision app shell. Not in a schedule slot: cycle() (at the camera rate) only takes the
// newest CAMERA.FRAME, retains its frame-pool slot and posts it to the background worker;
// VisionTask::run() executes the pipeline there and publishes VISION.WAYPOINT (every
// processed frame, valid or with its reject reason) and, at a low rate, VISION.DIAG
// segments of an annotated JPEG. A slow pipeline only makes the worker skip frames.
//
// Table activation (fsw::StandardApp, kAnyCycle): a validated ground vision table is taken at
// the start of the next cycle and reaches the worker at the start of its next run (the
// pipeline is re-initialised there). Start-up only (a ground table that changes one is
// refused): detector.kind, detector.num_scales, detector.max_features and tracker.history,
// which size the buffers the pipeline takes at init, and worker_latency_us, with which the
// worker is created. A table whose process_rate_hz exceeds the camera's rate is refused.
// The camera model and rate come from tables/camera.toml, read once in start() and never
// again (camera's schema makes the model start-up only for that reason).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "fsw/frame_pool.hpp"
#include "fsw/standard_app.hpp"
#include "fsw/table.hpp"
#include "fsw/worker.hpp"
#include "rate_gate.hpp"
#include "pipeline.hpp"
#include "msg/vision_msgs.hpp"
#include "vision_table.hpp"

namespace vision {

enum EventId : std::uint16_t {
  kEvtInit = 10,
  kEvtTableLoadFailed = 12,
  kEvtPipelineInit = 13,
  kEvtMode = 14,
  kEvtFrameLost = 15,
  kEvtFirstWaypoint = 16,
  kEvtActive = 17,
  kEvtRate = 18,
  kEvtWorker = 19,
};

// A pipeline run still going this long after it started is a hung worker: the pipeline takes
// tens of milliseconds on the target (worker_latency_us models 100 ms), so 1 s is far beyond
// any real run and short against the mission's 6 s vision-lost bound.
constexpr std::uint64_t kWorkerDeadlineUs = 1000000;

// The worker's health as VISION.HK worker_state reports it.
enum class WorkerHealth : std::uint8_t { kOk = 0, kHung = 1, kThrew = 2 };

struct FrameInput {  // what cycle() posts to the worker
  fsw::FrameHandle handle;
  std::uint64_t exposure_mid_us;
  std::uint32_t flags;
  std::uint16_t width, height;
  double position_m[3];
  double quat_wxyz[4];
};

class VisionTask final : public fsw::WorkerTask {
 public:
  // Start-up: allocates the pipeline and the diagnostic buffers.
  bool configure(const AppParams& p, fsw::FramePool* pool);
  // Table or mode change from the app thread: applied at the start of the next run().
  void request(const AppParams& p);
  void request_mode(Mode m);
  // Clears the tracking history at the start of the next run() (vision back from idle).
  void request_reset();
  // The fault seam (SIL only; null elsewhere) and whether the worker runs in lockstep (a hang
  // is then modelled as a run whose result is held until the hang ends).
  void set_fault_seam(fsw::dev::WorkerFaultSeam* seam, bool lockstep) {
    seam_ = seam;
    lockstep_ = lockstep;
  }
  // The worker boundary: nothing the pipeline throws leaves run(); the frame is released and
  // the run counted in exceptions.
  void run(const void* input, std::size_t len, std::uint64_t now_us, fsw::WorkerOutput& out) override;
  void discard(const void* input, std::size_t len) override;
  void reset_counters();

  std::atomic<std::uint32_t> processed{0}, valid{0}, skipped{0}, last_us{0};
  std::atomic<std::uint32_t> exceptions{0};  // runs that threw (output dropped)
  std::atomic<std::uint32_t> hangs{0};       // runs the fault seam hung
  std::atomic<std::uint32_t> rejects[kNumRejectReasons] = {};
  std::atomic<std::uint8_t> mode{0};

 private:
  void apply_pending();
  void process(const FrameInput& in, std::uint64_t now_us, fsw::WorkerOutput& out);
  void hang(std::uint64_t now_us, std::uint64_t until_us, fsw::WorkerOutput& out);
  void fill_waypoint(const VisionResult& r, std::uint64_t now_us);
  void emit_diag(const cv::Mat& gray, std::uint64_t now_us, fsw::WorkerOutput& out);

  fsw::FramePool* pool_ = nullptr;
  VisionPipeline pipe_;
  AppParams params_;
  std::mutex mu_;
  AppParams pending_;
  bool has_pending_ = false;
  int pending_mode_ = -1;
  bool pending_reset_ = false;
  WaypointPkt wp_{};
  DiagPkt diag_{};
  cv::Mat diag_img_;
  std::vector<unsigned char> jpeg_;
  std::size_t jpeg_len_ = 0, jpeg_sent_ = 0;
  std::uint32_t image_id_ = 0;
  bool debug_ = false;
  fsw::dev::WorkerFaultSeam* seam_ = nullptr;
  bool lockstep_ = false;
};

class VisionApp final : public fsw::ParamApp<AppParams> {
 public:
  VisionApp();
  void register_app_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  const VisionTask& task() const { return task_; }

 protected:
  std::size_t command_length(std::uint8_t fc) const override;
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override;
  void on_reset_counters() override {
    task_.reset_counters();
    frames_not_due_ = 0;
    exceptions_seen_ = 0;
  }

 private:
  bool params_valid(const AppParams& p, char* why, std::size_t cap) const override;
  void apply_params(const AppParams& p, const AppParams* previous) override;
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;

  // The table's parameters with the camera part (model, rate) read from camera.toml at start.
  AppParams with_camera(const AppParams& p) const;
  bool load_camera(fsw::AppContext& ctx);
  // Rate gate and camera demand from the active parameters.
  void apply_rate(const AppParams& p);
  void take_frame();
  void set_active(bool active);
  void send_demand();
  // The worker's health against its deadline and its exception count (events at each change).
  void check_worker(std::uint64_t now_us);

  fsw::Table camera_table_;
  CameraModel camera_;
  double camera_rate_hz_ = 0;  // 0 until start() has read camera.toml
  VisionTask task_;
  fsw::Worker* worker_ = nullptr;
  fsw::PipeId frame_pipe_ = fsw::kInvalidPipe;
  std::uint32_t last_seq_ = 0;
  // Frame rate: the camera makes 30 Hz; vision takes a frame every process period.
  camera::RateGate gate_;
  std::uint32_t period_us_ = 0;         // vision's own frame gate
  std::uint32_t demand_period_us_ = 0;  // what it asks the camera to grab (CAMERA.SET_DEMAND)
  bool allow_idle_ = true;    // table allow_idle
  bool active_ = true;        // SET_ACTIVE: autonomy idles vision outside detection/refinement
  bool demand_dirty_ = true;  // CAMERA.SET_DEMAND still to be sent (retried until published)
  std::uint32_t frames_not_due_ = 0;
  WorkerHealth worker_health_ = WorkerHealth::kOk;
  std::uint64_t worker_bad_since_us_ = 0;
  std::uint32_t exceptions_seen_ = 0;
  std::uint32_t processed_at_throw_ = 0;
  HkPkt hk_{};
};

std::unique_ptr<fsw::App> make_app();

}  // namespace vision

#include "vision_app.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "msg/camera_msgs.hpp"
#include "camera_calibration.hpp"

namespace vision {

// ------------------------------------------------------------------ worker task
bool VisionTask::configure(const AppParams& p, fsw::FramePool* pool) {
  pool_ = pool;
  params_ = p;
  mode.store(static_cast<std::uint8_t>(p.mode));
  diag_img_.create(p.pipeline.camera.height, p.pipeline.camera.width, CV_8U);
  debug_ = std::getenv("VISION_DEBUG") != nullptr;  // per-run line on stderr (ground testing only)
  jpeg_.reserve(256 * 1024);
  return pipe_.init(p.pipeline, p.mode);
}

void VisionTask::request(const AppParams& p) {
  std::lock_guard<std::mutex> lk(mu_);
  pending_ = p;
  has_pending_ = true;
}

void VisionTask::request_mode(Mode m) {
  std::lock_guard<std::mutex> lk(mu_);
  pending_mode_ = static_cast<int>(m);
}

void VisionTask::request_reset() {
  std::lock_guard<std::mutex> lk(mu_);
  pending_reset_ = true;
}

void VisionTask::apply_pending() {
  AppParams p;
  bool have = false;
  bool reset = false;
  int m = -1;
  {
    std::lock_guard<std::mutex> lk(mu_);
    have = has_pending_;
    if (have) p = pending_;
    has_pending_ = false;
    m = pending_mode_;
    pending_mode_ = -1;
    reset = pending_reset_;
    pending_reset_ = false;
  }
  if (reset) pipe_.reset();  // no heap: clears slots and the footprint reference
  // Re-initialising allocates; it happens only on a table or mode change, on this thread.
  if (have) {
    params_ = p;
    (void)pipe_.init(params_.pipeline, params_.mode);
    mode.store(static_cast<std::uint8_t>(params_.mode));
  }
  if (m >= 0) {
    params_.mode = static_cast<Mode>(m);
    (void)pipe_.init(params_.pipeline, params_.mode);
    mode.store(static_cast<std::uint8_t>(m));
  }
}

void VisionTask::reset_counters() {
  processed = 0;
  valid = 0;
  skipped = 0;
  exceptions = 0;
  hangs = 0;
  for (auto& r : rejects) r = 0;
}

void VisionTask::discard(const void* input, std::size_t len) {
  if (len != sizeof(FrameInput) || pool_ == nullptr) return;
  FrameInput in;
  std::memcpy(&in, input, sizeof in);
  pool_->release(in.handle);
  skipped++;
}

void VisionTask::fill_waypoint(const VisionResult& r, std::uint64_t now_us) {
  fsw::init_tlm(wp_, kWaypointMid);
  fsw::set_timestamp_us(&wp_, now_us);
  wp_.frame_time_us = r.frame_time_us;
  wp_.ref_time_us = r.ref_time_us;
  for (int i = 0; i < 3; ++i) {
    wp_.waypoint_m[i] = r.waypoint_w(i);
    wp_.opening_left_m[i] = r.opening_left_w(i);
    wp_.opening_right_m[i] = r.opening_right_w(i);
    wp_.opening_top_m[i] = r.opening_top_w(i);
    wp_.opening_bottom_m[i] = r.opening_bottom_w(i);
    wp_.wall_normal[i] = static_cast<float>(r.wall_normal_w(i));
  }
  wp_.platform_height_m = r.platform_height_m;
  wp_.opening_width_m = r.opening_width_m;
  wp_.opening_height_m = r.opening_height_m;
  wp_.plane1_inlier_ratio = static_cast<float>(r.plane1_inlier_ratio);
  wp_.plane2_inlier_ratio = static_cast<float>(r.plane2_inlier_ratio);
  wp_.quality = static_cast<float>(r.quality);
  wp_.baseline_m = static_cast<float>(r.baseline_m);
  wp_.n_features = static_cast<std::uint16_t>(std::min(r.n_features, 65535));
  wp_.n_matches = static_cast<std::uint16_t>(std::min(r.n_matches, 65535));
  wp_.n_plane1_inliers = static_cast<std::uint16_t>(std::min(r.n_plane1_inliers, 65535));
  wp_.n_plane2_inliers = static_cast<std::uint16_t>(std::min(r.n_plane2_inliers, 65535));
  wp_.valid = r.valid ? 1 : 0;
  wp_.reject_reason = static_cast<std::uint8_t>(r.reason);
  wp_.mode = static_cast<std::uint8_t>(r.mode);
  wp_.edges_valid = static_cast<std::uint8_t>((r.width_valid ? 1 : 0) | (r.height_valid ? 2 : 0) |
                                              (r.has_platform_yaw ? kEdgesPlatformYaw : 0) |
                                              (r.sighting ? kEdgesSighting : 0));
  wp_.platform_yaw_rad = static_cast<float>(r.has_platform_yaw ? r.platform_yaw_rad : 0.0);
  wp_.footprint_long_m = static_cast<float>(r.has_platform_yaw ? r.footprint_long_m : 0.0);
  wp_.footprint_short_m = static_cast<float>(r.has_platform_yaw ? r.footprint_short_m : 0.0);
}

void VisionTask::emit_diag(const cv::Mat& gray, std::uint64_t now_us, fsw::WorkerOutput& out) {
  const std::int64_t period = params_.diag.period_frames;
  if (jpeg_sent_ >= jpeg_len_ && period > 0 && processed % static_cast<std::uint32_t>(period) == 0) {
    // Encoding allocates inside OpenCV: worker thread only, at the low diagnostic rate.
    try {
      if (pipe_.draw_diagnostic_gray(gray, diag_img_)) {
        const std::vector<int> q = {cv::IMWRITE_JPEG_QUALITY, static_cast<int>(params_.diag.jpeg_quality)};
        if (cv::imencode(".jpg", diag_img_, jpeg_, q) && jpeg_.size() <= 64 * kDiagSegmentBytes) {
          jpeg_len_ = jpeg_.size();
          jpeg_sent_ = 0;
          ++image_id_;
        }
      }
    } catch (const cv::Exception&) {
      jpeg_len_ = jpeg_sent_ = 0;
    }
  }
  // A few segments per run so an image never bursts the bus or the downlink.
  for (int k = 0; k < 4 && jpeg_sent_ < jpeg_len_; ++k) {
    fsw::init_tlm(diag_, kDiagMid);
    fsw::set_timestamp_us(&diag_, now_us);
    diag_.image_id = image_id_;
    diag_.segment = static_cast<std::uint16_t>(jpeg_sent_ / kDiagSegmentBytes);
    diag_.segment_count = static_cast<std::uint16_t>((jpeg_len_ + kDiagSegmentBytes - 1) / kDiagSegmentBytes);
    diag_.total_bytes = static_cast<std::uint32_t>(jpeg_len_);
    const std::size_t n = std::min(kDiagSegmentBytes, jpeg_len_ - jpeg_sent_);
    diag_.bytes = static_cast<std::uint16_t>(n);
    std::memcpy(diag_.data, jpeg_.data() + jpeg_sent_, n);
    if (!out.add(&diag_, sizeof diag_)) break;
    jpeg_sent_ += n;
  }
}

void VisionTask::run(const void* input, std::size_t len, std::uint64_t now_us, fsw::WorkerOutput& out) {
  apply_pending();
  if (len != sizeof(FrameInput) || pool_ == nullptr) return;
  FrameInput in;
  std::memcpy(&in, input, sizeof in);
  std::uint64_t hang_until_us = 0;
  const fsw::dev::WorkerFault fault =
      seam_ != nullptr ? seam_->at_run(now_us, hang_until_us) : fsw::dev::WorkerFault::kNone;
  if (fault == fsw::dev::WorkerFault::kHang) {
    hang(now_us, hang_until_us, out);
  } else {
    try {
      if (fault == fsw::dev::WorkerFault::kThrow) throw std::runtime_error("vision worker fault seam: injected throw");
      process(in, now_us, out);
    } catch (...) {
      out.clear();  // a run that threw publishes nothing (a half-filled output is not a result)
      exceptions++;
    }
  }
  pool_->release(in.handle);
}

// A hung run: no output until hang_until_us. In lockstep the worker holds the (empty) result
// for the hang's length, so it stays busy exactly as a blocked thread would; in real time the
// thread sleeps, bounded by kMaxHangUs.
void VisionTask::hang(std::uint64_t now_us, std::uint64_t until_us, fsw::WorkerOutput& out) {
  constexpr std::uint64_t kMaxHangUs = 600000000;  // 10 min: longer than any flight
  hangs++;
  const std::uint64_t left_us = until_us > now_us ? std::min(until_us - now_us, kMaxHangUs) : 0;
  out.clear();
  if (lockstep_) {
    out.set_latency_us(left_us > 0 ? left_us : 1);
    return;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(left_us);
  for (std::uint64_t i = 0; i <= kMaxHangUs / 1000 && std::chrono::steady_clock::now() < end; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void VisionTask::process(const FrameInput& in, std::uint64_t now_us, fsw::WorkerOutput& out) {
  const std::uint8_t* px = pool_->pixels(in.handle);
  const CameraModel& cam = params_.pipeline.camera;
  if (px == nullptr || in.width != cam.width || in.height != cam.height) {
    skipped++;
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  // Header over the pool slot: no copy, no allocation.
  const cv::Mat gray(in.height, in.width, CV_8U, const_cast<std::uint8_t*>(px));
  FrameIn fi;
  fi.gray = &gray;
  fi.time_us = in.exposure_mid_us;
  fi.pose_valid = (in.flags & (camera::kFramePoseValid | camera::kFramePoseExtrap)) != 0;
  fi.pose.p_w = Eigen::Vector3d(in.position_m[0], in.position_m[1], in.position_m[2]);
  fi.pose.q_wb = Eigen::Quaterniond(in.quat_wxyz[0], in.quat_wxyz[1], in.quat_wxyz[2], in.quat_wxyz[3]);
  if (fi.pose_valid && std::fabs(fi.pose.q_wb.norm() - 1.0) > 1e-3) fi.pose_valid = false;
  if (fi.pose_valid) fi.pose.q_wb.normalize();
  const VisionResult r = pipe_.process_frame(fi);
  processed++;
  if (r.valid) valid++;
  const int reason = static_cast<int>(r.reason);
  if (!r.valid && reason > 0 && reason < kNumRejectReasons) rejects[reason]++;
  if (debug_) {
    std::fprintf(stderr, "VISION %llu valid=%d reason=%s feats=%d matches=%d p1=%d p2=%d w=%.3f box=[%.0f %.0f %.0f %.0f] lines=%d/%d\n",
                 static_cast<unsigned long long>(now_us), r.valid, to_string(r.reason), r.n_features, r.n_matches,
                 r.n_plane1_inliers, r.n_plane2_inliers, r.opening_width_m, r.box.left_px, r.box.right_px, r.box.top_px,
                 r.box.bottom_px, r.box.n_vertical_lines, r.box.n_horizontal_lines);
  }
  fill_waypoint(r, now_us);
  (void)out.add(&wp_, sizeof wp_);
  emit_diag(gray, now_us, out);
  last_us = static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count());
}

// ------------------------------------------------------------------ app shell
VisionApp::VisionApp() : ParamApp("vision", {kTableSchema, kCmdMid, "VIS_CMD"}), camera_table_(camera::kTableSchema) {}

void VisionApp::register_tables(fsw::TableCatalog& cat) const { (void)cat.add(&kTableSchema); }
void VisionApp::register_app_messages(fsw::MessageDictionary& dict) const { vision::register_messages(dict); }

AppParams VisionApp::with_camera(const AppParams& p) const {
  AppParams full = p;
  full.pipeline.camera = camera_;
  full.camera_rate_hz = camera_rate_hz_;
  return full;
}

bool VisionApp::load_camera(fsw::AppContext& ctx) {
  char path[160];
  camera::Params c;
  if (!table_path(camera::kTableSchema.file, path, sizeof path) ||
      !camera::load_calibration(camera_table_, path, ctx.events, name(), c))
    return false;
  camera_.width = static_cast<int>(c.width);
  camera_.height = static_cast<int>(c.height);
  camera_.fx = c.fx; camera_.fy = c.fy; camera_.cx = c.cx; camera_.cy = c.cy; camera_.k1 = c.k1; camera_.k2 = c.k2;
  for (int i = 0; i < 9; ++i) camera_.r_cb[i] = c.r_cb[i];
  for (int i = 0; i < 3; ++i) camera_.t_cb_m[i] = c.lever_arm_m[i];
  camera_rate_hz_ = c.rate_hz;
  return true;
}

bool VisionApp::params_valid(const AppParams& p, char* why, std::size_t cap) const {
  if (!tracker_valid(p, why, cap)) return false;
  // At init the camera table is not read yet: start() checks the start-up table's rate.
  return camera_rate_hz_ <= 0 || rate_valid(with_camera(p), why, cap);
}

void VisionApp::apply_params(const AppParams& p, const AppParams* previous) {
  set_hk_every_cycles(static_cast<std::uint32_t>(p.hk_divisor));
  if (previous == nullptr) return;  // start-up: start() configures the worker and the rate
  const AppParams full = with_camera(p);
  task_.request(full);
  apply_rate(full);
}

void VisionApp::apply_rate(const AppParams& p) {
  const std::uint32_t period = process_period_us(p);
  // What vision asks the camera to grab: its period; uncapped on a lockstep worker, a frame
  // each modelled pipeline run (a SIL camera then renders no frame the worker could not
  // take). A board with grab_on_demand off grabs every frame whatever the demand.
  std::uint32_t demand = period;
  if (!(p.process_rate_hz > 0) && worker_ != nullptr && worker_->lockstep() &&
      p.worker_latency_us > static_cast<std::int64_t>(demand))
    demand = static_cast<std::uint32_t>(p.worker_latency_us);
  if (demand != demand_period_us_) demand_dirty_ = true;
  demand_period_us_ = demand;
  period_us_ = period;
  gate_.configure(period, frame_tolerance_us(p));
  allow_idle_ = p.allow_idle;
  if (!allow_idle_) set_active(true);
}

void VisionApp::set_active(bool active) {
  if (active == active_) return;
  active_ = active;
  demand_dirty_ = true;
  if (active) {
    // The last frame taken is from before the pause: the next one is due, and tracking
    // starts over so it is not paired with a reference from another place and time.
    gate_.reset();
    task_.request_reset();
  }
}

void VisionApp::send_demand() {
  if (!demand_dirty_) return;
  camera::SetDemandCmd c{};
  fsw::init_packet(&c, camera::kCmdMid, sizeof c);
  fsw::set_function_code(&c, camera::kFcSetDemand);
  c.consumer = camera::kConsumerVision;
  c.period_us = active_ ? demand_period_us_ : 0u;
  fsw::set_checksum(&c, sizeof c);
  // A full camera command pipe: try again next cycle.
  if (ctx_->sb->publish(&c, sizeof c) == fsw::SbStatus::kOk) demand_dirty_ = false;
}

fsw::Status VisionApp::start(fsw::AppContext& ctx) {
  if (ctx.sb->create_pipe("VIS_FRAME", 1, frame_pipe_) != fsw::SbStatus::kOk) return fsw::Status::kError;
  if (ctx.sb->subscribe_latest(frame_pipe_, camera::kFrameMid) != fsw::SbStatus::kOk) return fsw::Status::kError;
  if (!load_camera(ctx)) return fsw::Status::kError;
  const AppParams p = with_camera(params());
  char why[128];
  if (!rate_valid(p, why, sizeof why)) {
    event(kEvtRate, fsw::EventType::kError, "vision table refused: %s", why);
    return fsw::Status::kError;
  }
  if (ctx.frames == nullptr || ctx.workers == nullptr) {
    event(kEvtPipelineInit, fsw::EventType::kError, "no frame pool or worker host: vision cannot run");
    return fsw::Status::kError;
  }
  if (ctx.frames->width() != p.pipeline.camera.width || ctx.frames->height() != p.pipeline.camera.height) {
    event(kEvtPipelineInit, fsw::EventType::kError, "frame pool %ux%u != camera table %dx%d", ctx.frames->width(),
          ctx.frames->height(), p.pipeline.camera.width, p.pipeline.camera.height);
    return fsw::Status::kError;
  }
  if (!task_.configure(p, ctx.frames)) {
    event(kEvtPipelineInit, fsw::EventType::kError, "pipeline init failed (parameters)");
    return fsw::Status::kError;
  }
  worker_ = ctx.workers->create_worker(task_, fsw::WorkerConfig{"vision", static_cast<std::uint64_t>(p.worker_latency_us)});
  if (worker_ == nullptr) return fsw::Status::kError;
  task_.set_fault_seam(ctx.devices.vision_worker_fault, worker_->lockstep());
  apply_rate(p);
  event(kEvtInit, fsw::EventType::kInfo, "initialized: %s, %d features, fx %.1f, %.1f Hz of %.1f Hz frames, table crc 0x%08X",
        p.mode == Mode::kIngress ? "ingress" : "landing", p.pipeline.detector.max_features, p.pipeline.camera.fx,
        p.process_rate_hz, p.camera_rate_hz, table().crc());
  return fsw::Status::kOk;
}

void VisionApp::step(std::uint64_t now_us) {
  check_worker(now_us);
  take_frame();
  send_demand();
}

// Hung: a run older than kWorkerDeadlineUs. Threw: a run threw since the last check, until a
// later run completes. Either way vision is unavailable (VISION.HK worker_state) and no
// waypoint comes, which autonomy meets as it meets a lost camera (vision-lost strikes,
// detection timeout). One event per change of health, not per run.
void VisionApp::check_worker(std::uint64_t now_us) {
  if (worker_ == nullptr) return;
  const fsw::WorkerStats st = worker_->stats();
  const std::uint32_t exc = task_.exceptions.load();
  const std::uint32_t processed = task_.processed.load();
  WorkerHealth h = WorkerHealth::kOk;
  if (st.busy && now_us > st.run_started_us && now_us - st.run_started_us > kWorkerDeadlineUs) {
    h = WorkerHealth::kHung;
  } else if (exc != exceptions_seen_) {
    exceptions_seen_ = exc;
    processed_at_throw_ = processed;
    h = WorkerHealth::kThrew;
  } else if (worker_health_ == WorkerHealth::kThrew && processed == processed_at_throw_) {
    h = WorkerHealth::kThrew;  // no run has completed since the throw
  }
  if (h == worker_health_) return;
  if (h == WorkerHealth::kHung) {
    event(kEvtWorker, fsw::EventType::kError,
          "vision worker hung: run started %.2f s ago (deadline %.2f s); vision unavailable",
          (now_us - st.run_started_us) * 1e-6, kWorkerDeadlineUs * 1e-6);
  } else if (h == WorkerHealth::kThrew) {
    event(kEvtWorker, fsw::EventType::kError,
          "vision worker threw (%u run(s) so far): run dropped; vision unavailable until a run completes", exc);
  } else {
    event(kEvtWorker, fsw::EventType::kInfo, "vision worker back (%s for %.2f s)",
          worker_health_ == WorkerHealth::kHung ? "hung" : "throwing", (now_us - worker_bad_since_us_) * 1e-6);
  }
  if (h != WorkerHealth::kOk && worker_health_ == WorkerHealth::kOk) worker_bad_since_us_ = now_us;
  worker_health_ = h;
}

void VisionApp::take_frame() {
  alignas(8) std::uint8_t buf[sizeof(camera::FramePkt)];
  std::size_t len = 0;
  if (ctx_->sb->receive(frame_pipe_, buf, sizeof buf, len, 0) != fsw::SbStatus::kOk || len != sizeof(camera::FramePkt))
    return;
  camera::FramePkt f;
  std::memcpy(&f, buf, sizeof f);
  if (f.handle.sequence == last_seq_) return;
  last_seq_ = f.handle.sequence;
  if (!active_ || !gate_.due(f.exposure_mid_us)) {
    frames_not_due_++;
    return;
  }
  // Retain before posting: the camera may recycle the slot while the worker is busy.
  if (!ctx_->frames->retain(f.handle)) {
    task_.skipped++;
    event(kEvtFrameLost, fsw::EventType::kInfo, "frame %u recycled before vision could retain it", f.handle.sequence);
    return;
  }
  FrameInput in{f.handle, f.exposure_mid_us, f.flags, f.width, f.height, {}, {}};
  std::memcpy(in.position_m, f.position_m, sizeof in.position_m);
  std::memcpy(in.quat_wxyz, f.quat_wxyz, sizeof in.quat_wxyz);
  if (!worker_->post(&in, sizeof in)) {
    ctx_->frames->release(f.handle);
    return;
  }
  gate_.take(f.exposure_mid_us);
}

void VisionApp::publish_hk(std::uint64_t now_us) {
  fsw::init_tlm(hk_, kHkMid);
  fsw::set_timestamp_us(&hk_, now_us);
  fill_hk_common(hk_.common, table().crc());
  hk_.frames_processed = task_.processed;
  hk_.waypoints_valid = task_.valid;
  hk_.frames_skipped = task_.skipped;
  hk_.last_process_us = task_.last_us;
  for (int i = 0; i < kNumRejectReasons; ++i) hk_.reject_counts[i] = task_.rejects[i];
  hk_.mode = task_.mode;
  hk_.active = active_ ? 1 : 0;
  hk_.frames_not_due = frames_not_due_;
  hk_.worker_state = static_cast<std::uint8_t>(worker_health_);
  hk_.worker_exceptions = static_cast<std::uint8_t>(std::min<std::uint32_t>(task_.exceptions.load(), 255u));
  (void)ctx_->sb->publish(&hk_, sizeof hk_);
}

std::size_t VisionApp::command_length(std::uint8_t fc) const {
  switch (fc) {
    case kFcSetMode: return sizeof(SetModeCmd);
    case kFcLoadTable: return sizeof(LoadTableCmd);
    case kFcSetActive: return sizeof(SetActiveCmd);
    default: return 0;
  }
}

bool VisionApp::handle_command(std::uint8_t fc, const void* packet, std::size_t len) {
  if (fc == kFcSetMode) {
    SetModeCmd c;
    std::memcpy(&c, packet, sizeof c);
    if (c.mode > kModeIngress) {
      event(kEvtMode, fsw::EventType::kError, "mode %u invalid (0 landing, 1 ingress)", c.mode);
      return false;
    }
    task_.request_mode(static_cast<Mode>(c.mode));
    event(kEvtMode, fsw::EventType::kInfo, "mode -> %s", c.mode == kModeIngress ? "ingress" : "landing");
    return true;
  }
  if (fc == kFcSetActive) {
    SetActiveCmd c;
    std::memcpy(&c, packet, sizeof c);
    if (c.active > 1) {
      event(kEvtActive, fsw::EventType::kError, "active %u invalid (0 idle, 1 processing)", c.active);
      return false;
    }
    if (c.active == 0 && !allow_idle_) {
      event(kEvtActive, fsw::EventType::kError, "idle refused: table allow_idle = false");
      return false;
    }
    if ((c.active == 1) != active_) {
      event(kEvtActive, fsw::EventType::kInfo, "%s", c.active ? "processing resumed (tracking cleared)" : "idle: no frames taken");
    }
    set_active(c.active == 1);
    return true;
  }
  if (fc == kFcLoadTable) {
    LoadTableCmd c;
    std::memcpy(&c, packet, sizeof c);
    c.file[sizeof c.file - 1] = '\0';
    char path[160];
    // Validated into the pending buffer; the base takes it at the next cycle (kAnyCycle).
    if (!table_path(c.file, path, sizeof path) ||
        mutable_table().load(path, ctx_->events, name()) != fsw::TableStatus::kOk) {
      event(kEvtTableLoadFailed, fsw::EventType::kError, "table %s rejected", c.file);
      return false;
    }
    return true;
  }
  return false;
}

void register_messages(fsw::MessageDictionary& dict) {
  (void)fsw::add_tlm<WaypointPkt>(dict, "VISION.WAYPOINT", kWaypointMid, "Vision result per processed frame (valid or with reject reason)");
  (void)fsw::add_tlm<HkPkt>(dict, "VISION.HK", kHkMid, "Vision housekeeping");
  (void)fsw::add_tlm<DiagPkt>(dict, "VISION.DIAG", kDiagMid, "Diagnostic JPEG segment (features by plane, aim point)");
  (void)fsw::add_cmd<SetModeCmd>(dict, "VISION.SET_MODE", kCmdMid, kFcSetMode, "Landing or ingress (clears tracking)");
  (void)fsw::add_cmd<SetActiveCmd>(dict, "VISION.SET_ACTIVE", kCmdMid, kFcSetActive, "Process frames (1) or idle (0); autonomy idles vision outside detection and refinement");
  (void)fsw::add_cmd<LoadTableCmd>(dict, "VISION.LOAD_TABLE", kCmdMid, kFcLoadTable, "Load and validate a vision table; active at the next cycle");
}

std::unique_ptr<fsw::App> make_app() { return std::make_unique<VisionApp>(); }

}  // namespace vision

#include "logger_app.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <ctime>

#include "fsw/frame_pool.hpp"
#include "msg/pose_msgs.hpp"

namespace logger {

void register_messages(fsw::MessageDictionary& dict) {
  fsw::add_tlm<HkPacket>(dict, "LOGGER.HK", kHkMid, "Logger housekeeping: disk use against the cap, write errors");
  fsw::add_cmd<NoArgsCmd>(dict, "LOGGER.START", kCmdMid, kFcStart, "Resume recording");
  fsw::add_cmd<NoArgsCmd>(dict, "LOGGER.STOP", kCmdMid, kFcStop, "Pause recording");
}

void LoggerApp::apply_params(const Params& p, const Params* previous) {
  policy_ = RecordPolicy();
  for (std::uint16_t i = 0; i < p.record_mids_count; ++i) (void)policy_.add(p.record_mids[i], p.record_every[i]);
  policy_.set_frame_every(p.frame_every);
  if (previous == nullptr) return;  // start-up: start() subscribes and opens the store
  for (std::uint16_t i = 0; i < previous->record_mids_count; ++i) {  // ids the new table drops
    bool kept = false;
    for (std::uint16_t j = 0; j < p.record_mids_count && !kept; ++j) kept = p.record_mids[j] == previous->record_mids[i];
    if (!kept) (void)ctx_->sb->unsubscribe(data_pipe_, previous->record_mids[i]);
  }
  for (std::uint16_t i = 0; i < p.record_mids_count; ++i) {
    const fsw::SbStatus st = ctx_->sb->subscribe(data_pipe_, p.record_mids[i], p.pipe_depth);
    if (st != fsw::SbStatus::kOk && st != fsw::SbStatus::kDuplicate) ++pipe_errors_;
  }
  // The operator's START/STOP stands unless the table itself switches recording.
  if (p.enabled != previous->enabled) recording_ = p.enabled && store_.is_open();
  event(kEvtTableActivated, fsw::EventType::kInfo, "new table: %u ids, frames %s, recording %s", p.record_mids_count,
        p.record_frames ? "on" : "off", recording_ ? "on" : "off");
}

fsw::Status LoggerApp::start(fsw::AppContext& ctx) {
  const Params& p = params();
  if (ctx.sb->create_pipe("LOG_DATA", p.pipe_depth, data_pipe_) != fsw::SbStatus::kOk ||
      ctx.sb->create_pipe("LOG_POSE", 1, pose_pipe_) != fsw::SbStatus::kOk ||
      ctx.sb->subscribe_latest(pose_pipe_, pose::kPoseStateMid) != fsw::SbStatus::kOk) {
    return fsw::Status::kError;
  }
  for (std::uint16_t i = 0; i < p.record_mids_count; ++i) {
    if (ctx.sb->subscribe(data_pipe_, p.record_mids[i], p.pipe_depth) != fsw::SbStatus::kOk) return fsw::Status::kError;
  }
  // One folder per boot: wall-clock time (when the board has it) plus pid keeps them apart.
  const std::time_t t = std::time(nullptr);
  std::tm tmv{};
  (void)gmtime_r(&t, &tmv);
  (void)std::snprintf(session_, sizeof session_, "run_%04d%02d%02dT%02d%02d%02d_%d", tmv.tm_year + 1900,
                      tmv.tm_mon + 1, tmv.tm_mday, tmv.tm_hour, tmv.tm_min, tmv.tm_sec, static_cast<int>(getpid()));
  LogStoreConfig sc;
  sc.root_dir = p.root_dir;
  sc.session = session_;
  sc.max_total_bytes = total_bytes_cap();
  sc.tlm_file_bytes = p.tlm_file_kb << 10;
  sc.frames_per_segment = p.frames_per_segment;
  if (!store_.open(sc)) {
    // No storage is not a reason to stop flying: the app runs, reports and records nothing.
    event(kEvtStoreFailed, fsw::EventType::kError, "log store unavailable under %s: %s", params().root_dir,
          store_.error());
  }
  recording_ = params().enabled && store_.is_open();
  event(kEvtInit, fsw::EventType::kInfo, "initialized: %s/%s, cap %llu MiB, %u ids, frames %s", params().root_dir,
        session_, static_cast<unsigned long long>(p.max_total_mb), p.record_mids_count,
        params().record_frames ? "on" : "off");
  return fsw::Status::kOk;
}

void LoggerApp::drain_telemetry() {
  for (std::uint16_t i = 0; i < params().max_packets_per_cycle; ++i) {
    std::size_t len = 0;
    const fsw::SbStatus st = ctx_->sb->receive(data_pipe_, pkt_buf_, sizeof pkt_buf_, len);
    if (st == fsw::SbStatus::kNoMessage) break;
    if (st != fsw::SbStatus::kOk) {
      ++pipe_errors_;
      continue;
    }
    const fsw::MsgId mid = fsw::get_msg_id(pkt_buf_);
    if (!recording_ || !policy_.should_record(mid)) continue;
    (void)store_.write_packet(fsw::get_timestamp_us(pkt_buf_), pkt_buf_, len);  // failures counted in the store
  }
}

void LoggerApp::record_frame() {
  fsw::FramePool* pool = ctx_->frames;
  if (pool == nullptr || !params().record_frames || !recording_) return;
  fsw::FrameHandle h;
  if (!pool->newest(h) || h.sequence == last_frame_seq_) return;
  last_frame_seq_ = h.sequence;
  if (!policy_.should_record_frame()) return;
  if (!pool->retain(h)) {
    ++frames_missed_;
    return;
  }
  fsw::dev::CameraFrameMeta meta{};
  const std::uint8_t* px = pool->pixels(h);
  if (px != nullptr && pool->meta(h, meta)) {
    (void)store_.write_frame(px, pool->width(), pool->height(), meta, have_pose_ ? &pose_ : nullptr);
  }
  pool->release(h);
}

void LoggerApp::step(std::uint64_t) {
  std::size_t len = 0;
  pose::VehicleStatePkt st{};
  if (ctx_->sb->receive(pose_pipe_, &st, sizeof st, len) == fsw::SbStatus::kOk && len == sizeof st) {
    pose_.time_us = st.time_us;
    pose_.frame_number = st.frame_number;
    std::memcpy(pose_.position_m, st.position_m, sizeof pose_.position_m);
    std::memcpy(pose_.quat_wxyz, st.quat_wxyz, sizeof pose_.quat_wxyz);
    have_pose_ = true;
  }
  drain_telemetry();
  record_frame();
  const std::uint32_t errs = store_.counters().write_errors;
  if (errs != last_write_errors_) {
    event(kEvtWriteError, fsw::EventType::kError, "log write errors: %u (%s)", errs, store_.error());
    last_write_errors_ = errs;
  }
}

void LoggerApp::publish_hk(std::uint64_t now_us) {
  fsw::init_tlm(hk_, kHkMid);
  fsw::set_timestamp_us(&hk_, now_us);
  fill_hk_common(hk_.common, table().crc());
  const LogStoreCounters& c = store_.counters();
  hk_.recording = recording_ ? 1 : 0;
  hk_.store_open = store_.is_open() ? 1 : 0;
  hk_.packets_written = c.packets_written;
  hk_.frames_written = c.frames_written;
  hk_.write_errors = c.write_errors;
  hk_.units_deleted = c.units_deleted;
  hk_.rejected_oversize = c.rejected_oversize;
  hk_.frames_missed = frames_missed_;
  hk_.pipe_errors = pipe_errors_;
  hk_.bytes_used = store_.bytes_used();
  hk_.bytes_cap = total_bytes_cap();
  (void)ctx_->sb->publish(&hk_, sizeof hk_);
}

std::size_t LoggerApp::command_length(std::uint8_t fc) const {
  return (fc == kFcStart || fc == kFcStop) ? sizeof(NoArgsCmd) : 0;
}

bool LoggerApp::handle_command(std::uint8_t fc, const void*, std::size_t) {
  if (fc == kFcStart) {
    if (!store_.is_open()) {
      event(kEvtStoreFailed, fsw::EventType::kError, "start refused: no log store");
      return false;
    }
    recording_ = true;
    event(kEvtStarted, fsw::EventType::kInfo, "recording to %s", store_.session_dir());
    return true;
  }
  if (fc == kFcStop) {
    recording_ = false;
    event(kEvtStopped, fsw::EventType::kInfo, "recording paused, %llu bytes used",
          static_cast<unsigned long long>(store_.bytes_used()));
    return true;
  }
  return false;
}

void LoggerApp::on_reset_counters() {
  store_.reset_counters();
  frames_missed_ = 0;
  pipe_errors_ = 0;
  last_write_errors_ = 0;
}

std::unique_ptr<fsw::App> make_app() { return std::make_unique<LoggerApp>(); }

}  // namespace logger

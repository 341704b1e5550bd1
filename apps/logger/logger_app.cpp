#include "logger_app.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <ctime>

#include "fsw/frame_pool.hpp"
#include "pose_msgs.hpp"

namespace logger {

void register_messages(fsw::MessageDictionary& dict) {
  using fsw::FieldDesc;
  using fsw::MsgKind;
  static const FieldDesc kHk[] = {
      FSW_FIELD(HkPacket, common.cmd_count, kU16, "", "commands accepted"),
      FSW_FIELD(HkPacket, common.cmd_error_count, kU16, "", "commands rejected"),
      FSW_FIELD(HkPacket, common.table_crc, kU32, "", "CRC-32 of the active logger table"),
      FSW_FIELD(HkPacket, recording, kU8, "", "1 while recording"),
      FSW_FIELD(HkPacket, store_open, kU8, "", "0 if the log directory could not be opened"),
      FSW_FIELD(HkPacket, packets_written, kU32, "", "telemetry packets recorded"),
      FSW_FIELD(HkPacket, frames_written, kU32, "", "camera frames recorded"),
      FSW_FIELD(HkPacket, write_errors, kU32, "", "failed writes (disk full, I/O error)"),
      FSW_FIELD(HkPacket, units_deleted, kU32, "", "oldest files/segments deleted to respect the cap"),
      FSW_FIELD(HkPacket, rejected_oversize, kU32, "", "records too large for a file"),
      FSW_FIELD(HkPacket, frames_missed, kU32, "", "frames recycled before they could be retained"),
      FSW_FIELD(HkPacket, pipe_errors, kU32, "", "bus receive errors"),
      FSW_FIELD(HkPacket, bytes_used, kU64, "B", "bytes on disk in this session"),
      FSW_FIELD(HkPacket, bytes_cap, kU64, "B", "max_total_mb in bytes"),
  };
  fsw::add_message(dict, "LOGGER.HK", kHkMid, MsgKind::kTelemetry, 0, sizeof(HkPacket),
                   "Logger housekeeping: disk use against the cap, write errors", kHk);
  fsw::add_message(dict, "LOGGER.NOOP", kCmdMid, MsgKind::kCommand, fsw::kFcNoop, sizeof(NoArgsCmd),
                   "No-op: counts and raises an INFO event");
  fsw::add_message(dict, "LOGGER.RESET_COUNTERS", kCmdMid, MsgKind::kCommand, fsw::kFcResetCounters,
                   sizeof(NoArgsCmd), "Reset command and store counters");
  fsw::add_message(dict, "LOGGER.START", kCmdMid, MsgKind::kCommand, kFcStart, sizeof(NoArgsCmd), "Resume recording");
  fsw::add_message(dict, "LOGGER.STOP", kCmdMid, MsgKind::kCommand, kFcStop, sizeof(NoArgsCmd), "Pause recording");
}

LoggerApp::LoggerApp() : fsw::App("logger"), table_(kTableSchema) {}

void LoggerApp::register_messages(fsw::MessageDictionary& dict) const { logger::register_messages(dict); }
void LoggerApp::register_tables(fsw::TableCatalog& cat) const { (void)cat.add(&kTableSchema); }

fsw::Status LoggerApp::init(fsw::AppContext& ctx) {
  set_command_mid(kCmdMid);
  char path[160];
  if (!table_path(kTableSchema.file, path, sizeof path)) return fsw::Status::kError;
  if (table_.load(path, ctx.events, name()) != fsw::TableStatus::kOk) return fsw::Status::kError;
  (void)table_.activate();
  if (!params_from_table(table_.active(), params_)) return fsw::Status::kError;
  for (std::uint16_t i = 0; i < params_.record_count; ++i) {
    (void)policy_.add(params_.record_mids[i], params_.record_every[i]);
  }
  policy_.set_frame_every(params_.frame_every);

  if (ctx.sb->create_pipe("LOG_CMD", 8, cmd_pipe_) != fsw::SbStatus::kOk ||
      ctx.sb->subscribe(cmd_pipe_, kCmdMid, 8) != fsw::SbStatus::kOk ||
      ctx.sb->create_pipe("LOG_DATA", params_.pipe_depth, data_pipe_) != fsw::SbStatus::kOk ||
      ctx.sb->create_pipe("LOG_POSE", 1, pose_pipe_) != fsw::SbStatus::kOk ||
      ctx.sb->subscribe_latest(pose_pipe_, pose::kPoseStateMid) != fsw::SbStatus::kOk) {
    return fsw::Status::kError;
  }
  for (std::uint16_t i = 0; i < params_.record_count; ++i) {
    if (ctx.sb->subscribe(data_pipe_, params_.record_mids[i], params_.pipe_depth) != fsw::SbStatus::kOk) {
      return fsw::Status::kError;
    }
  }
  // One folder per boot: wall-clock time (when the board has it) plus pid keeps them apart.
  const std::time_t t = std::time(nullptr);
  std::tm tmv{};
  (void)gmtime_r(&t, &tmv);
  (void)std::snprintf(session_, sizeof session_, "run_%04d%02d%02dT%02d%02d%02d_%d", tmv.tm_year + 1900,
                      tmv.tm_mon + 1, tmv.tm_mday, tmv.tm_hour, tmv.tm_min, tmv.tm_sec, static_cast<int>(getpid()));
  LogStoreConfig sc;
  sc.root_dir = params_.root_dir;
  sc.session = session_;
  sc.max_total_bytes = params_.max_total_bytes;
  sc.tlm_file_bytes = params_.tlm_file_bytes;
  sc.frames_per_segment = params_.frames_per_segment;
  if (!store_.open(sc)) {
    // No storage is not a reason to stop flying: the app runs, reports and records nothing.
    event(kEvtStoreFailed, fsw::EventType::kError, "log store unavailable under %s: %s", params_.root_dir,
          store_.error());
  }
  recording_ = params_.enabled && store_.is_open();
  event(kEvtInit, fsw::EventType::kInfo, "initialized: %s/%s, cap %llu MiB, %u ids, frames %s", params_.root_dir,
        session_, static_cast<unsigned long long>(params_.max_total_bytes >> 20), params_.record_count,
        params_.record_frames ? "on" : "off");
  return fsw::Status::kOk;
}

void LoggerApp::drain_telemetry() {
  for (std::uint16_t i = 0; i < params_.max_packets_per_cycle; ++i) {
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
  if (pool == nullptr || !params_.record_frames || !recording_) return;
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

namespace {
// Store geometry and the data pipe are set up once (the store is open, the pipe sized).
const char* startup_only_change(const Params& a, const Params& n) {
  if (std::strcmp(a.root_dir, n.root_dir) != 0) return "root_dir";
  if (a.max_total_bytes != n.max_total_bytes) return "max_total_bytes";
  if (a.tlm_file_bytes != n.tlm_file_bytes) return "tlm_file_bytes";
  if (a.frames_per_segment != n.frames_per_segment) return "frames_per_segment";
  if (a.pipe_depth != n.pipe_depth) return "pipe_depth";
  return nullptr;
}
}  // namespace

void LoggerApp::take_ground_table() {
  // The safe point: the start of a cycle, before anything is drained or written. What to
  // record, how often and whether to record at all can change; the store cannot.
  if (!table_.pending()) return;
  Params next;
  const char* fixed = params_from_table(table_.pending_image(), next) ? startup_only_change(params_, next) : "a value";
  if (fixed != nullptr) {
    table_.discard_pending();
    event(kEvtTableRefused, fsw::EventType::kError,
          "ground table refused: %s is fixed at start-up (restart to change it); keeping crc 0x%08X", fixed,
          table_.crc());
    return;
  }
  if (!table_.activate()) return;
  for (std::uint16_t i = 0; i < params_.record_count; ++i) {  // ids the new table drops
    bool kept = false;
    for (std::uint16_t j = 0; j < next.record_count && !kept; ++j) kept = next.record_mids[j] == params_.record_mids[i];
    if (!kept) (void)ctx_->sb->unsubscribe(data_pipe_, params_.record_mids[i]);
  }
  policy_ = RecordPolicy();
  for (std::uint16_t i = 0; i < next.record_count; ++i) {
    (void)policy_.add(next.record_mids[i], next.record_every[i]);
    const fsw::SbStatus st = ctx_->sb->subscribe(data_pipe_, next.record_mids[i], next.pipe_depth);
    if (st != fsw::SbStatus::kOk && st != fsw::SbStatus::kDuplicate) ++pipe_errors_;
  }
  policy_.set_frame_every(next.frame_every);
  // The operator's START/STOP stands unless the table itself switches recording.
  if (next.enabled != params_.enabled) recording_ = next.enabled && store_.is_open();
  params_ = next;
  event(kEvtTableActivated, fsw::EventType::kInfo, "table activated, crc 0x%08X: %u ids, frames %s, recording %s",
        table_.crc(), params_.record_count, params_.record_frames ? "on" : "off", recording_ ? "on" : "off");
}

void LoggerApp::cycle(std::uint64_t now_us) {
  take_ground_table();
  process_commands(cmd_pipe_);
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
  if (now_us >= next_hk_us_) {
    publish_hk(now_us);
    next_hk_us_ = now_us + params_.hk_period_us;
  }
}

void LoggerApp::publish_hk(std::uint64_t now_us) {
  fsw::init_tlm(hk_, kHkMid);
  fsw::set_timestamp_us(&hk_, now_us);
  fill_hk_common(hk_.common, table_.crc());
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
  hk_.bytes_cap = params_.max_total_bytes;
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

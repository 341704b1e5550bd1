// App base class and the context the executive hands every app.
//
// Life cycle: the executive constructs the app (factory), calls register_messages() and
// register_tables() (also used offline by fsw_dict), then init(ctx) once at start-up, where
// the app creates its pipes, subscribes, loads its table and takes all the memory it needs.
// After that, the scheduler calls cycle(now_us) in the app's schedule slots. cycle() must be
// bounded, allocation-free and must not throw.
//
// Commands: an app's cycle() calls process_commands(pipe) which receives at most
// max_cmds_per_cycle packets and hands each to dispatch_command(). dispatch checks, before
// anything else: length >= command header, header length == received length, message id,
// checksum; then fc 0 (no-op) and fc 1 (reset counters) are handled here; other function
// codes go to handle_command() after their expected length is checked against
// command_length(fc). Every rejection bumps the error counter and raises an ERROR event.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/clock.hpp"
#include "fsw/command_ref.hpp"
#include "fsw/devices.hpp"
#include "fsw/event.hpp"
#include "fsw/msg.hpp"
#include "fsw/sb.hpp"
#include "fsw/table.hpp"

namespace fsw {

class FramePool;
class Worker;
class WorkerTask;
struct WorkerConfig;

enum class Status : std::uint8_t { kOk = 0, kError = 1 };

// Device interfaces available in this configuration; null where absent.
struct DeviceSet {
  dev::PoseSource* pose = nullptr;
  dev::ImuSource* imu = nullptr;
  // The state estimator's own reader of the same IMU stream (draining `imu` would starve the
  // touchdown app); null where the platform offers no second reader.
  dev::ImuSource* nav_imu = nullptr;
  dev::RangeSource* range = nullptr;
  dev::BaroSource* baro = nullptr;
  dev::AttitudeSink* attitude = nullptr;
  dev::MotorSwitch* motor = nullptr;
  dev::CameraSource* down_camera = nullptr;
  dev::CameraSource* forward_camera = nullptr;
  dev::DatagramPort* command_uplink = nullptr;      // ci: ground commands in
  dev::DatagramPort* telemetry_downlink = nullptr;  // to: telemetry out
  dev::WorkerFaultSeam* vision_worker_fault = nullptr;  // SIL fault injection only (devices.hpp)
};

// Creates background workers (the executive owns them and steps them in lockstep).
class WorkerHost {
 public:
  virtual ~WorkerHost() = default;
  // Start-up only. Returns nullptr if the host is full. The worker is started by the host.
  virtual Worker* create_worker(WorkerTask& task, const WorkerConfig& cfg) = 0;
};

struct AppContext {
  SoftwareBus* sb = nullptr;
  EventService* events = nullptr;
  Clock* clock = nullptr;
  const char* tables_dir = "tables";  // directory of the TOML tables, no trailing slash
  DeviceSet devices;
  WorkerHost* workers = nullptr;
  FramePool* frames = nullptr;
  MessageDictionary* dict = nullptr;
};

// Common part of every app's housekeeping packet (right after the TlmHeader).
struct AppHkCommon {
  std::uint16_t cmd_count;
  std::uint16_t cmd_error_count;
  std::uint32_t table_crc;  // CRC-32 of the app's active table (0 if none)
};

// An app's housekeeping packet: fsw::TlmHeader hdr, fsw::AppHkCommon common (its three rows
// written here, once, for every app), then the app's own rows (LIST as in fsw/msg.hpp).
#define FSW_HK_COMMON_FIELDS                                                                           \
  FSW_MSG_FIELD_ROW(common.cmd_count, "", "commands accepted", false, 0, 0)                            \
  FSW_MSG_FIELD_ROW(common.cmd_error_count, "", "commands rejected", false, 0, 0)                      \
  FSW_MSG_FIELD_ROW(common.table_crc, "", "CRC-32 of the app's active table", false, 0, 0)
#define FSW_HK_PACKET(NAME, LIST)                                                                  \
  FSW_MSG_PACKET(NAME, ::fsw::TlmHeader hdr; ::fsw::AppHkCommon common;, FSW_HK_COMMON_FIELDS,     \
                 FSW_MSG_HEAD_LAYOUT FSW_MSG_MEMBER_ROW(common, ::fsw::MemberKind::kStruct), LIST)

constexpr std::uint8_t kFcNoop = 0;
constexpr std::uint8_t kFcResetCounters = 1;

// The packet of the two common commands (no arguments).
FSW_CMD_NO_ARGS(CommonCmd);

// Adds "<APP>.NOOP" and "<APP>.RESET_COUNTERS" (APP: app_name in upper case) on cmd_mid, the
// two commands fsw::App answers for every app; reset_description says what the reset zeroes.
// A refusal is counted by the dictionary like any other (the executive then does not start
// the app).
void add_common_commands(MessageDictionary& dict, const char* app_name, MsgId cmd_mid, const char* reset_description);

// Event ids 1..9 are reserved for the base class.
enum BaseEventId : std::uint16_t {
  kEvtNoop = 1,
  kEvtResetCounters = 2,
  kEvtCmdBadLength = 3,
  kEvtCmdBadChecksum = 4,
  kEvtCmdBadFc = 5,
  kEvtCmdBadMid = 6,
  kEvtCmdTruncated = 7,
};

class App {
 public:
  explicit App(const char* name);
  virtual ~App() = default;
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  const char* name() const { return name_; }

  virtual void register_messages(MessageDictionary& dict) const {}
  virtual void register_tables(TableCatalog& cat) const {}
  virtual Status init(AppContext& ctx) = 0;
  virtual void cycle(std::uint64_t now_us) = 0;
  virtual void shutdown() {}

  // Public so tests can drive it directly. While it runs, every ERROR or CRITICAL event the
  // app raises starts with the command's tag (fsw/command_ref.hpp), so the ground can tell
  // the rejection of its own command from any other error.
  bool dispatch_command(const void* packet, std::size_t len);

  std::uint16_t cmd_count() const { return cmd_count_; }
  std::uint16_t cmd_error_count() const { return cmd_err_count_; }

 protected:
  // The app's command message id (set in init). 0 = the app takes no commands.
  void set_command_mid(MsgId mid) { cmd_mid_ = mid; }
  // Expected total packet length of function code fc, or 0 if fc is unknown.
  virtual std::size_t command_length(std::uint8_t fc) const { return 0; }
  // Handle a checked command; return false to count it as an error (raise your own event).
  virtual bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) { return false; }
  // Called after the common reset-counters command zeroes the base counters.
  virtual void on_reset_counters() {}

  // Receive and dispatch at most max packets from pipe. Returns the number processed.
  std::size_t process_commands(PipeId pipe, std::size_t max = 8);
  void fill_hk_common(AppHkCommon& hk, std::uint32_t table_crc = 0) const;
  bool event(std::uint16_t id, EventType t, const char* fmt, ...) __attribute__((format(printf, 4, 5)));
  // Build "<tables_dir>/<file>" into out; false if it does not fit.
  bool table_path(const char* file, char* out, std::size_t cap) const;

  AppContext* ctx_ = nullptr;  // set by the base before init(): valid in init and cycle

 private:
  friend class Executive;
  bool dispatch_checked(const void* packet, std::size_t len);
  char name_[kAppNameMax];
  CommandRef dispatching_{};       // the command dispatch_command() is handling
  bool dispatching_valid_ = false;  // dispatching_ holds a command (inside dispatch_command)
  MsgId cmd_mid_ = 0;
  std::uint16_t cmd_count_ = 0;
  std::uint16_t cmd_err_count_ = 0;
  alignas(8) std::uint8_t cmd_buf_[kMaxPacketSize];

 public:
  void attach(AppContext& ctx) { ctx_ = &ctx; }
};

}  // namespace fsw

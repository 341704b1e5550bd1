// logger app shell: subscribes to the telemetry the table names, takes new frames from the
// frame pool, and writes both through LogStore (bounded disk use). Runs at a low rate in the
// schedule; disk writes are bounded per cycle by max_packets_per_cycle and one frame.
#pragma once

#include <memory>

#include "fsw/standard_app.hpp"
#include "log_store.hpp"
#include "msg/logger_msgs.hpp"
#include "logger_table.hpp"
#include "record_policy.hpp"

namespace logger {

class LoggerApp final : public fsw::ParamApp<Params> {
 public:
  LoggerApp() : ParamApp("logger", {kTableSchema, kCmdMid, "LOG_CMD"}) {}
  void register_app_messages(fsw::MessageDictionary& dict) const override { logger::register_messages(dict); }
  void register_tables(fsw::TableCatalog& cat) const override { (void)cat.add(&kTableSchema); }
  void shutdown() override { store_.close(); }

  const LogStore& store() const { return store_; }
  bool recording() const { return recording_; }

 protected:
  std::size_t command_length(std::uint8_t fc) const override;
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override;
  void on_reset_counters() override;

 private:
  // What to record, how often and whether to record at all can change in flight; the store
  // and the data pipe cannot (their keys are start-up only).
  void apply_params(const Params& p, const Params* previous) override;
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;
  void drain_telemetry();
  void record_frame();
  std::uint64_t total_bytes_cap() const { return static_cast<std::uint64_t>(params().max_total_mb) << 20; }

  RecordPolicy policy_;
  LogStore store_;
  char session_[64] = {0};
  fsw::PipeId data_pipe_ = fsw::kInvalidPipe;
  fsw::PipeId pose_pipe_ = fsw::kInvalidPipe;
  bool recording_ = false;
  bool have_pose_ = false;
  fsw::dev::PoseSample pose_{};
  std::uint32_t last_frame_seq_ = 0;
  std::uint32_t frames_missed_ = 0;
  std::uint32_t pipe_errors_ = 0;
  std::uint32_t last_write_errors_ = 0;
  alignas(8) std::uint8_t pkt_buf_[fsw::kMaxPacketSize];
  HkPacket hk_{};
};

std::unique_ptr<fsw::App> make_app();

}  // namespace logger

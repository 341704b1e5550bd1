// logger app shell: subscribes to the telemetry the table names, takes new frames from the
// frame pool, and writes both through LogStore (bounded disk use). Runs at a low rate in the
// schedule; disk writes are bounded per cycle by max_packets_per_cycle and one frame.
#pragma once

#include <memory>

#include "fsw/app.hpp"
#include "fsw/table.hpp"
#include "log_store.hpp"
#include "logger_msgs.hpp"
#include "logger_table.hpp"
#include "record_policy.hpp"

namespace logger {

class LoggerApp final : public fsw::App {
 public:
  LoggerApp();
  void register_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  fsw::Status init(fsw::AppContext& ctx) override;
  void cycle(std::uint64_t now_us) override;
  void shutdown() override { store_.close(); }

  const LogStore& store() const { return store_; }
  bool recording() const { return recording_; }

 protected:
  std::size_t command_length(std::uint8_t fc) const override;
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override;
  void on_reset_counters() override;

 private:
  void drain_telemetry();
  void record_frame();
  void take_ground_table();  // a ground-activated table, at the start of a cycle
  void publish_hk(std::uint64_t now_us);

  fsw::Table table_;
  Params params_{};
  RecordPolicy policy_;
  LogStore store_;
  char session_[64] = {0};
  fsw::PipeId cmd_pipe_ = fsw::kInvalidPipe;
  fsw::PipeId data_pipe_ = fsw::kInvalidPipe;
  fsw::PipeId pose_pipe_ = fsw::kInvalidPipe;
  bool recording_ = false;
  bool have_pose_ = false;
  fsw::dev::PoseSample pose_{};
  std::uint32_t last_frame_seq_ = 0;
  std::uint32_t frames_missed_ = 0;
  std::uint32_t pipe_errors_ = 0;
  std::uint32_t last_write_errors_ = 0;
  std::uint64_t next_hk_us_ = 0;
  alignas(8) std::uint8_t pkt_buf_[fsw::kMaxPacketSize];
  HkPacket hk_{};
};

std::unique_ptr<fsw::App> make_app();

}  // namespace logger

// Heartbeat app shell: wires HeartbeatLogic to the bus, its table and the schedule.
// Copy this folder to start a new app (see docs/app_guide.md).
#pragma once

#include <memory>

#include "fsw/app.hpp"
#include "fsw/table.hpp"
#include "heartbeat_logic.hpp"
#include "heartbeat_msgs.hpp"

namespace heartbeat {

enum EventId : std::uint16_t {
  kEvtInit = 10,
  kEvtBeat = 11,
  kEvtLate = 12,
  kEvtTableActivated = 13,
  kEvtTableLoadFailed = 14,
  kEvtTableDumped = 15,
  kEvtTableDumpFailed = 16,
  kEvtLabel = 17,
};

class HeartbeatApp final : public fsw::App {
 public:
  HeartbeatApp();
  void register_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  fsw::Status init(fsw::AppContext& ctx) override;
  void cycle(std::uint64_t now_us) override;

  const HeartbeatLogic& logic() const { return logic_; }
  const fsw::Table& table() const { return table_; }

 protected:
  std::size_t command_length(std::uint8_t fc) const override;
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override;
  void on_reset_counters() override { logic_.reset_counters(); }

 private:
  void activate_pending_table();
  void publish_hk(std::uint64_t now_us);
  void publish_beat(std::uint64_t now_us, const StepResult& r);

  HeartbeatLogic logic_;
  fsw::Table table_;
  fsw::PipeId cmd_pipe_ = fsw::kInvalidPipe;
  HkPacket hk_{};
  BeatPacket beat_{};
};

std::unique_ptr<fsw::App> make_app();

}  // namespace heartbeat

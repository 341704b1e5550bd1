// Heartbeat app shell: wires HeartbeatLogic to the bus, its table and the schedule on the
// standard app base. Copy this folder to start a new app (see docs/app_guide.md).
#pragma once

#include <memory>

#include "fsw/standard_app.hpp"
#include "heartbeat_logic.hpp"
#include "msg/heartbeat_msgs.hpp"

namespace heartbeat {

enum EventId : std::uint16_t {
  kEvtInit = 10,
  kEvtBeat = 11,
  kEvtLate = 12,
  kEvtLabel = 17,
};

class HeartbeatApp final : public fsw::ParamApp<Params> {
 public:
  HeartbeatApp() : ParamApp("heartbeat", {kTableSchema, kCmdMid, "HB_CMD"}) {}
  void register_app_messages(fsw::MessageDictionary& dict) const override { heartbeat::register_messages(dict); }
  void register_tables(fsw::TableCatalog& cat) const override { (void)cat.add(&kTableSchema); }
  const HeartbeatLogic& logic() const { return logic_; }

 protected:
  std::size_t command_length(std::uint8_t fc) const override;
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override;
  void on_reset_counters() override { logic_.reset_counters(); }

 private:
  void apply_params(const Params& p, const Params* previous) override;
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;

  HeartbeatLogic logic_;
  HkPacket hk_{};
  BeatPacket beat_{};
};

std::unique_ptr<fsw::App> make_app();

}  // namespace heartbeat

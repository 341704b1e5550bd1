// to app shell: drains its bus pipe, applies the route table and sends the admitted packets
// to the ground over UDP as plain CCSDS (one packet per datagram, as TO_LAB does).
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include <fsw/app.hpp>

#include "msg/to_msgs.hpp"
#include "to_router.hpp"
#include "to_table.hpp"

namespace to {

class ToApp final : public fsw::App {
 public:
  ToApp();
  void register_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  fsw::Status init(fsw::AppContext& ctx) override;
  void cycle(std::uint64_t now_us) override;
  void shutdown() override;

  void use_table_text(const char* toml) { table_text_ = toml; }  // tests, before init()
  const TelemetryRouter& router() const { return router_; }
  const ToHkPkt& last_hk() const { return hk_; }
  // Datagrams handed to the kernel for the ground (tests wait for exactly these to arrive).
  std::uint32_t datagrams_sent() const { return link_ != nullptr ? link_->counters().sent : 0; }

 protected:
  std::size_t command_length(std::uint8_t fc) const override;
  void on_reset_counters() override;

 private:
  bool load_table();
  void build_routes();
  void take_ground_table();  // a ground-activated table, at the start of a cycle
  void forward_packets(std::uint64_t now_us);
  void publish_hk(std::uint64_t now_us);

  fsw::Table table_;
  ToParams params_;
  TelemetryRouter router_;
  std::array<Route, TelemetryRouter::kMaxRoutes> routes_{};
  std::size_t dict_size_seen_ = 0;
  fsw::dev::DatagramPort* link_ = nullptr;  // ctx.devices.telemetry_downlink
  fsw::dev::DatagramAddress ground_{};
  fsw::PipeId cmd_pipe_ = fsw::kInvalidPipe;
  fsw::PipeId tlm_pipe_ = fsw::kInvalidPipe;
  std::uint64_t next_hk_us_ = 0;
  std::uint32_t forwarded_ = 0;
  std::uint32_t send_errors_ = 0;
  std::uint32_t pipe_packets_ = 0;
  const char* table_text_ = nullptr;
  ToHkPkt hk_{};
  alignas(8) std::array<std::uint8_t, fsw::kMaxPacketSize> buf_{};
};

std::unique_ptr<fsw::App> make_to_app();

}  // namespace to

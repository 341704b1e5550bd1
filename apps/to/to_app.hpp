// to app shell: drains its bus pipe, applies the route table and sends the admitted packets
// to the ground over UDP as plain CCSDS (one packet per datagram, as TO_LAB does).
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include <fsw/standard_app.hpp>

#include "msg/to_msgs.hpp"
#include "to_router.hpp"
#include "to_table.hpp"

namespace to {

// On the standard app base (fsw::ParamApp): policy kAnyCycle. A ground table is taken at the
// start of the next cycle, so no packet is routed under half a table: a new ground address,
// port, limits and routes apply at once (routes the new table drops are unsubscribed). Only
// pipe_depth is start-up only (it sizes the bus pipe); a table changing it is refused whole.
// Housekeeping goes out before the cycle's forwarding (AppSpec::hk_before_step), so TO.HK
// itself is downlinked in the cycle it is published.
class ToApp final : public fsw::ParamApp<ToParams> {
 public:
  ToApp();
  void register_app_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  void shutdown() override;

  const TelemetryRouter& router() const { return router_; }
  const ToHkPkt& last_hk() const { return hk_; }
  // Datagrams handed to the kernel for the ground (tests wait for exactly these to arrive).
  std::uint32_t datagrams_sent() const { return link_ != nullptr ? link_->counters().sent : 0; }

 protected:
  void on_reset_counters() override;
  const char* reset_counters_description() const override {
    return "Reset the command counters and to's own counters";
  }

 private:
  bool params_valid(const ToParams& p, char* why, std::size_t cap) const override;
  void apply_params(const ToParams& p, const ToParams* previous) override;
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;
  void build_routes();
  void forward_packets(std::uint64_t now_us);

  TelemetryRouter router_;
  std::array<Route, TelemetryRouter::kMaxRoutes> routes_{};
  std::size_t dict_size_seen_ = 0;
  fsw::dev::DatagramPort* link_ = nullptr;  // ctx.devices.telemetry_downlink
  fsw::dev::DatagramAddress ground_{};
  fsw::PipeId tlm_pipe_ = fsw::kInvalidPipe;
  std::uint32_t forwarded_ = 0;
  std::uint32_t send_errors_ = 0;
  std::uint32_t pipe_packets_ = 0;
  ToHkPkt hk_{};
  alignas(8) std::array<std::uint8_t, fsw::kMaxPacketSize> buf_{};
};

std::unique_ptr<fsw::App> make_to_app();

}  // namespace to

// ci app shell: reads uplink datagrams, runs them through CommandValidator and publishes
// what passes onto the software bus. Nothing malformed reaches another app.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <fsw/standard_app.hpp>

#include "ci_auth.hpp"
#include "msg/ci_msgs.hpp"
#include "ci_table.hpp"
#include "ci_validator.hpp"

namespace ci {

// On the standard app base (fsw::ParamApp): policy kAnyCycle. A ground table that changes a
// start-up-only key (the socket, the keys, the counter file, the authentication rules) is
// refused whole; max_packets_per_cycle, socket_rcvbuf_bytes and hk_period_us are taken at the
// start of the next cycle, before any datagram is read.
class CiApp final : public fsw::ParamApp<CiParams> {
 public:
  CiApp();
  void register_app_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  void shutdown() override;

  // For tests and the ground tool's confirmation logic.
  std::uint16_t bound_port() const { return link_ != nullptr ? link_->local_port() : 0; }
  const IngestCounters& ingest_counters() const { return validator_.counters(); }
  const CiHkPkt& last_hk() const { return hk_; }

 protected:
  void on_reset_counters() override;
  const char* reset_counters_description() const override {
    return "Reset the command counters and ci's rejection counters (not the anti-replay counter)";
  }

 private:
  bool params_valid(const CiParams& p, char* why, std::size_t cap) const override;
  void apply_params(const CiParams& p, const CiParams* previous) override;
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;
  void load_keys();
  void open_socket();
  void refresh_catalog();
  void ingest_datagrams();
  void prepare_batch(std::size_t count);
  void read_queue_drops();  // the link's drop counter, every housekeeping period
  void handle_verdict(const Verdict& v, const std::uint8_t* datagram, std::size_t len);

  CommandCatalog catalog_;
  std::size_t catalog_dict_size_ = 0;
  KeyRing keys_;
  std::unique_ptr<CounterFile> counter_file_;
  CounterPersister persister_;
  CommandValidator validator_;
  fsw::dev::DatagramPort* link_ = nullptr;  // ctx.devices.command_uplink
  std::uint64_t next_socket_retry_us_ = 0;
  std::uint32_t packets_received_ = 0;
  std::uint32_t publish_errors_ = 0;
  std::uint32_t socket_errors_ = 0;
  std::uint32_t budget_hits_ = 0;
  // The link's drop count is cumulative since it opened; reset-counters moves the base.
  std::uint32_t kernel_drops_total_ = 0;
  std::uint32_t kernel_drops_base_ = 0;
  std::uint32_t kernel_drops_reported_ = 0;
  CiHkPkt hk_{};
  // Batch receive: one link call reads up to kRxBatch datagrams, which is what keeps the
  // per-datagram cost low enough to drain a flood inside the slot budget (ci_bench).
  static constexpr std::size_t kRxBatch = 64;
  std::array<std::array<std::uint8_t, fsw::kMaxPacketSize + 1>, kRxBatch> rx_{};
  std::array<fsw::dev::DatagramSlot, kRxBatch> slots_{};
  alignas(8) std::array<std::uint8_t, fsw::kMaxPacketSize> cmd_{};
};

std::unique_ptr<fsw::App> make_ci_app();

}  // namespace ci

// ci app shell: reads uplink datagrams, runs them through CommandValidator and publishes
// what passes onto the software bus. Nothing malformed reaches another app.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <fsw/app.hpp>

#include "ci_auth.hpp"
#include "msg/ci_msgs.hpp"
#include "ci_table.hpp"
#include "ci_validator.hpp"

namespace ci {

class CiApp final : public fsw::App {
 public:
  CiApp();
  void register_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  fsw::Status init(fsw::AppContext& ctx) override;
  void cycle(std::uint64_t now_us) override;
  void shutdown() override;

  // For tests and the ground tool's confirmation logic.
  std::uint16_t bound_port() const { return link_ != nullptr ? link_->local_port() : 0; }
  const IngestCounters& ingest_counters() const { return validator_.counters(); }
  const CiHkPkt& last_hk() const { return hk_; }
  // Loads the table from text instead of tables/ci.toml (tests); call before init().
  void use_table_text(const char* toml) { table_text_ = toml; }

 protected:
  std::size_t command_length(std::uint8_t fc) const override;
  bool handle_command(std::uint8_t fc, const void* packet, std::size_t len) override;
  void on_reset_counters() override;

 private:
  bool load_table();
  void load_keys();
  void open_socket();
  void refresh_catalog();
  void ingest_datagrams();
  void take_ground_table();  // a ground-activated table, at the start of a cycle
  void prepare_batch(std::size_t count);
  void read_queue_drops();  // the link's drop counter, every housekeeping period
  void handle_verdict(const Verdict& v, const std::uint8_t* datagram, std::size_t len);
  void publish_hk(std::uint64_t now_us);

  fsw::Table table_;
  CiParams params_;
  CommandCatalog catalog_;
  std::size_t catalog_dict_size_ = 0;
  KeyRing keys_;
  std::unique_ptr<CounterFile> counter_file_;
  CounterPersister persister_;
  CommandValidator validator_;
  fsw::dev::DatagramPort* link_ = nullptr;  // ctx.devices.command_uplink
  fsw::PipeId pipe_ = fsw::kInvalidPipe;
  std::uint64_t next_hk_us_ = 0;
  std::uint64_t next_socket_retry_us_ = 0;
  std::uint32_t packets_received_ = 0;
  std::uint32_t publish_errors_ = 0;
  std::uint32_t socket_errors_ = 0;
  std::uint32_t budget_hits_ = 0;
  // The link's drop count is cumulative since it opened; reset-counters moves the base.
  std::uint32_t kernel_drops_total_ = 0;
  std::uint32_t kernel_drops_base_ = 0;
  std::uint32_t kernel_drops_reported_ = 0;
  const char* table_text_ = nullptr;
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

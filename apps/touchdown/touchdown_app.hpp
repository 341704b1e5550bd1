// touchdown app shell: 200 Hz. Drains the IMU, runs the detector while autonomy has it
// armed, cuts the motors itself on detection (no round trip through the 20 Hz autonomy).
#pragma once

#include <memory>

#include "fsw/app.hpp"
#include "touchdown_detector.hpp"
#include "touchdown_msgs.hpp"
#include "touchdown_table.hpp"

namespace touchdown {

class TouchdownApp final : public fsw::App {
 public:
  static constexpr std::size_t kImuBatch = 64;  // > 2 kHz / 200 Hz with margin

  TouchdownApp();
  void register_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  fsw::Status init(fsw::AppContext& ctx) override;
  void cycle(std::uint64_t now_us) override;
  const TouchdownDetector& detector() const { return det_; }

 protected:
  void on_reset_counters() override;

 private:
  void read_arming();
  void activate_pending_table();
  void cut_motors();

  fsw::Table table_;
  TouchdownParams params_;
  TouchdownDetector det_;
  fsw::PipeId cmd_pipe_ = fsw::kInvalidPipe;
  fsw::PipeId in_pipe_ = fsw::kInvalidPipe;
  bool arm_request_ = false;
  bool motor_cut_ = false;
  std::uint32_t silent_cycles_ = 0;
  fsw::dev::ImuSample batch_[kImuBatch];
  TouchdownStatusPkt status_{};
  TouchdownHkPkt hk_{};
  std::uint64_t next_hk_us_ = 0;
  alignas(8) std::uint8_t rx_[fsw::kMaxPacketSize];
};

std::unique_ptr<fsw::App> make_touchdown_app();

}  // namespace touchdown

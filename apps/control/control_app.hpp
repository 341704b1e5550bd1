// control app shell: 100 Hz. Latest POSE.STATE + AUTONOMY.STATUS in, attitude/thrust command
// out to the inner loop (fsw::dev::AttitudeSink), motor switch armed/cut per autonomy.
#pragma once

#include <memory>

#include "control_msgs.hpp"
#include "control_table.hpp"
#include "fsw/app.hpp"
#include "position_controller.hpp"

namespace control {

class ControlApp final : public fsw::App {
 public:
  ControlApp();
  void register_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override;
  fsw::Status init(fsw::AppContext& ctx) override;
  void cycle(std::uint64_t now_us) override;

 protected:
  void on_reset_counters() override;

 private:
  void read_inputs(std::uint64_t cycle_us);
  void activate_pending_table();
  void drive_motor_switch(bool enable);
  OutputMode compute(std::uint64_t now_us, fsw::dev::AttitudeCommand& cmd);
  void publish(std::uint64_t now_us, OutputMode mode, const fsw::dev::AttitudeCommand& cmd,
               fsw::dev::DevStatus sink_st);

  fsw::Table table_;
  ControlParams params_;
  PositionController pid_;
  fsw::PipeId cmd_pipe_ = fsw::kInvalidPipe;
  fsw::PipeId in_pipe_ = fsw::kInvalidPipe;
  // Latest inputs.
  bool have_state_ = false, state_valid_ = false;
  ControlInput state_{};
  bool have_sp_ = false;
  std::uint64_t sp_rx_us_ = 0;
  std::uint32_t sp_flags_ = 0;
  Setpoint sp_{};
  bool was_position_ = false;
  bool last_enable_ = false;
  std::uint64_t last_cycle_us_ = 0;
  OutputMode last_mode_ = OutputMode::kOff;
  ControlOutputPkt out_{};
  ControlHkPkt hk_{};
  std::uint64_t next_hk_us_ = 0;
  alignas(8) std::uint8_t rx_[fsw::kMaxPacketSize];
};

std::unique_ptr<fsw::App> make_control_app();

}  // namespace control

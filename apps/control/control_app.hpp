// control app shell: 100 Hz. Latest POSE.STATE + AUTONOMY.STATUS in, attitude/thrust command
// out to the inner loop (fsw::dev::AttitudeSink), motor switch armed/cut per autonomy.
#pragma once

#include <memory>

#include "msg/control_msgs.hpp"
#include "control_table.hpp"
#include "fsw/standard_app.hpp"
#include "blind_descent.hpp"
#include "position_controller.hpp"

namespace control {

class ControlApp final : public fsw::ParamApp<ControlParams> {
 public:
  ControlApp() : ParamApp("control", {kControlTableSchema, kControlCmdMid, "CTL_CMD"}) {}
  void register_app_messages(fsw::MessageDictionary& dict) const override;
  void register_tables(fsw::TableCatalog& cat) const override { (void)cat.add(&kControlTableSchema); }
  const PositionController& controller() const { return pid_; }
  const BlindDescent& blind() const { return blind_; }

 protected:
  void on_reset_counters() override;

 private:
  // New gains bumplessly (PositionController::set_gains rescales the integrator).
  void apply_params(const ControlParams& p, const ControlParams*) override {
    pid_.set_gains(p);
    blind_.configure(blind_config_from(p));
  }
  fsw::Status start(fsw::AppContext& ctx) override;
  void step(std::uint64_t now_us) override;
  void publish_hk(std::uint64_t now_us) override;
  void read_inputs(std::uint64_t cycle_us);
  void drive_motor_switch(bool enable);
  OutputMode compute(std::uint64_t now_us, fsw::dev::AttitudeCommand& cmd);
  // Why there is no usable pose this cycle (kNone: there is one).
  BlindCause pose_problem(std::uint64_t now_us) const;
  OutputMode fly_blind(std::uint64_t now_us, BlindCause cause, fsw::dev::AttitudeCommand& cmd);
  void end_blind(std::uint64_t now_us);
  void check_command_path(OutputMode mode, fsw::dev::DevStatus st);
  void publish(std::uint64_t now_us, OutputMode mode, const fsw::dev::AttitudeCommand& cmd,
               fsw::dev::DevStatus sink_st);

  PositionController pid_;
  BlindDescent blind_;
  fsw::PipeId in_pipe_ = fsw::kInvalidPipe;
  // Latest inputs.
  bool have_state_ = false, state_valid_ = false;
  ControlInput state_{};
  // Control's own pose-age check: the cycle a valid state with a newer time_us last arrived.
  std::uint64_t pose_rx_us_ = 0;
  bool pose_stale_reported_ = false;
  // The blind-descent bound cut the motors: kCut until autonomy turns the motors off.
  bool cut_latched_ = false;
  std::uint32_t sink_errors_in_row_ = 0;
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
  alignas(8) std::uint8_t rx_[fsw::kMaxPacketSize];
};

std::unique_ptr<fsw::App> make_control_app();

}  // namespace control

// PoseMonitor: vehicle state from external pose samples, with plausibility checks.
//
// Pure logic (no bus, no OS): the pose app feeds it every new fsw::dev::PoseSample and calls
// tick() once per cycle so that staleness is detected even when no sample arrives.
#pragma once

#include <cstdint>

#include "fsw/devices.hpp"
#include "pose_params.hpp"

namespace pose {


enum class PoseVerdict : std::uint8_t {
  kAccepted = 0,
  kFirst = 1,         // first sample: state seeded, velocity not yet known
  kRejectedJump = 2,  // implausible step from the last accepted sample
  kRejectedInvalid = 3,
  kReacquired = 4,    // a consistent run of "jumps" is the new truth (e.g. mocap re-lock)
  kDuplicate = 5,     // same time of validity as the last accepted sample: ignored
};

const char* to_string(PoseVerdict v);

struct VehicleState {
  std::uint64_t time_us = 0;
  double position_m[3] = {0, 0, 0};
  double velocity_mps[3] = {0, 0, 0};
  double quat_wxyz[4] = {1, 0, 0, 0};
  double euler_rad[3] = {0, 0, 0};  // roll, pitch, yaw
  std::uint32_t frame_number = 0;
  bool valid = false;            // seeded and not stale
  bool stale = false;
  bool last_jump = false;        // newest sample was rejected as a jump
  bool velocity_valid = false;
};

struct PoseMonitorCounters {
  std::uint32_t accepted = 0;
  std::uint32_t rejected_jump = 0;
  std::uint32_t rejected_invalid = 0;
  std::uint32_t stale_events = 0;
  std::uint32_t reacquisitions = 0;
};

class PoseMonitor {
 public:
  explicit PoseMonitor(const PoseMonitorConfig& cfg = PoseMonitorConfig{}) : cfg_(cfg) {}

  void configure(const PoseMonitorConfig& cfg) { cfg_ = cfg; }
  void reset();

  PoseVerdict update(const fsw::dev::PoseSample& s);
  // Returns true exactly once when the state turns stale (edge, for a single event).
  bool tick(std::uint64_t now_us);

  const VehicleState& state() const { return state_; }
  const PoseMonitorCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = PoseMonitorCounters{}; }

 private:
  bool sample_valid(const fsw::dev::PoseSample& s) const;
  bool is_jump(const double from_pos_m[3], std::uint64_t from_time_us, const double from_quat[4],
               const fsw::dev::PoseSample& to) const;
  void seed(const fsw::dev::PoseSample& s);
  void accept(const fsw::dev::PoseSample& s);

  PoseMonitorConfig cfg_;
  VehicleState state_;
  PoseMonitorCounters counters_;
  bool seeded_ = false;
  std::uint64_t last_accept_us_ = 0;
  // Run of consecutive rejected samples, to tell a mocap re-lock from a glitch.
  fsw::dev::PoseSample jump_prev_{};
  std::uint32_t jump_run_ = 0;
};

// ZYX Euler (roll, pitch, yaw) from a unit quaternion (w, x, y, z).
void quat_to_euler(const double q[4], double euler_rad[3]);
// Smallest rotation angle between two unit quaternions, radians in [0, pi].
double quat_angle_between(const double a[4], const double b[4]);

}  // namespace pose

// Faults injected on a schedule (a scenario's [[faults]] list): what each kind does to the
// simulated devices, when it starts (a time, or the flight software entering an autonomy
// phase) and for how long. Pure logic: World asks active(kind) at each device access and
// calls update() every step; the SIL runner tells it the autonomy phase (note_phase()).
//
// Kinds and their effect while active (docs/safety.md gives the aircraft's response):
//   pose_loss         no motion-capture sample is delivered
//   imu_loss          no IMU sample is delivered (the queue is emptied: the link is gone)
//   link_loss         both (the bench link to the vehicle cut); with camera = true the camera too
//   pose_jump         delivered positions are offset by jump_m along world x
//   camera_stall      the camera delivers no new frame (grab: no data)
//   camera_loss       the camera is gone (grab: not open)
//   frames_late       each frame is held until late_ms after its exposure (newer ones are lost)
//   accel_saturation  accelerometer axes clip at +-saturation_mps2
//   attitude_link_loss the inner loop refuses every attitude command (keeps its last one)
//   vision_hang       each vision pipeline run started while active does not return until
//                     the fault ends (the worker fault seam, fsw/devices.hpp)
//   vision_throw      each vision pipeline run started while active throws
//   table_activation  at its start the SIL runner loads and activates a changed copy of the
//                     run's control or autonomy table (`table`) through EXEC.TABLE_LOAD and
//                     TABLE_ACTIVATE, as the ground would; the app's activation policy decides
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace sim {

enum class FaultKind : std::uint8_t {
  kPoseLoss,
  kImuLoss,
  kLinkLoss,
  kPoseJump,
  kCameraStall,
  kCameraLoss,
  kFramesLate,
  kAccelSaturation,
  kAttitudeLinkLoss,
  kVisionHang,
  kVisionThrow,
  kTableActivation,
};
constexpr std::size_t kFaultKinds = 12;
const char* to_string(FaultKind k);
bool parse_fault_kind(const std::string& s, FaultKind& k);

struct FaultSpec {
  FaultKind kind = FaultKind::kPoseLoss;
  double at_s = -1.0;       // trigger time, s (< 0: triggered by at_phase instead)
  std::string at_phase;     // autonomy phase (mode name) whose first entry triggers it
  double duration_s = 0.0;  // 0 = for ever
  double jump_m = 0.5;            // pose_jump
  double late_ms = 200.0;         // frames_late
  double saturation_mps2 = 12.0;  // accel_saturation
  bool camera = false;            // link_loss: the camera link is cut as well
  std::string table = "control";  // table_activation: "control" or "autonomy"
};

constexpr std::size_t kMaxFaults = 8;

// What the faults did in a run (the SIL report and the fault campaign read it).
struct FaultRecord {
  std::uint32_t triggered = 0;            // faults that started
  std::uint64_t first_start_us = ~0ull;   // start of the first one (~0: none started)
};

class FaultSchedule {
 public:
  // Start-up: the scenario's list (validated: at most kMaxFaults).
  void configure(const std::vector<FaultSpec>& faults);
  // Every world step: time triggers start, durations end.
  void update(std::uint64_t now_us);
  // The flight software entered this autonomy phase (first entry starts its faults).
  void note_phase(const char* phase, std::uint64_t now_us);
  // Read from the vision worker's thread too (the SIL fault seam): the mask is atomic.
  bool active(FaultKind k) const {
    return (active_mask_.load(std::memory_order_relaxed) & (1u << static_cast<unsigned>(k))) != 0;
  }
  // End of the active fault of this kind, mission time (UINT64_MAX: for ever; 0: not active).
  // Thread-safe like active().
  std::uint64_t vision_hang_end_us() const { return vision_hang_end_us_.load(std::memory_order_relaxed); }
  // What reaches the flight software now: the pose, IMU and camera links (a link_loss cuts
  // pose and IMU, and the camera when its spec says camera = true; camera_loss the camera).
  bool pose_link_cut() const { return active(FaultKind::kPoseLoss) || active(FaultKind::kLinkLoss); }
  bool imu_link_cut() const { return active(FaultKind::kImuLoss) || active(FaultKind::kLinkLoss); }
  bool camera_link_cut() const;
  bool any() const { return n_ > 0; }
  // Parameters of the active fault of this kind (the first one listed if several).
  const FaultSpec* active_spec(FaultKind k) const;
  const FaultRecord& record() const { return record_; }
  // The first table_activation fault that has started and not been served yet (null if none);
  // mark_served() records that the runner sent its commands.
  const FaultSpec* table_activation_due() const;
  void mark_table_activation_served();

 private:
  void start(std::size_t i, std::uint64_t now_us);
  void refresh_mask();

  FaultSpec spec_[kMaxFaults];
  bool started_[kMaxFaults] = {};
  bool ended_[kMaxFaults] = {};
  bool served_[kMaxFaults] = {};
  std::uint64_t end_us_[kMaxFaults] = {};
  std::size_t n_ = 0;
  std::atomic<std::uint32_t> active_mask_{0};
  std::atomic<std::uint64_t> vision_hang_end_us_{0};
  FaultRecord record_;
};

}  // namespace sim

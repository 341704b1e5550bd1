// The simulated world: vehicle, contact, wind and sensors, stepped at a fixed 1 kHz.
//
// No bus inside. The flight software reaches it only through the fsw::dev implementations in
// sim_devices.hpp; the SIL harness drives time with advance_to() and reads the truth accessors
// for its run report. Same scenario and seed give the same trajectory bit for bit: every noise
// source has its own seeded stream and nothing depends on wall-clock time or on whether and
// when the camera is grabbed.
//
// All memory is taken in init(); advance_to() and the sensor accessors never allocate.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Dense>

#include "contact.hpp"
#include "faults.hpp"
#include "renderer.hpp"
#include "rng.hpp"
#include "scenario.hpp"
#include "vehicle.hpp"
#include <fsw/devices.hpp>

namespace sim {

constexpr std::uint64_t kStep_us = 1000;  // physics and inner-loop step (1 kHz)
constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();

struct BoxTruth {
  Eigen::Vector3d top_center_w = Eigen::Vector3d::Zero();  // centre of the top face
  double top_height_m = 0.0;
  double yaw_rad = 0.0;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
};

struct OpeningTruth {
  bool exists = false;
  Eigen::Vector3d center_w = Eigen::Vector3d::Zero();
  double width_m = 0.0;
  double height_m = 0.0;
  Eigen::Vector3d normal_w = Eigen::Vector3d::Zero();  // wall normal (-sin yaw, cos yaw, 0)
  double wall_yaw_rad = 0.0;
};

// Ingress and collision record, accumulated over the run.
struct PassageTruth {
  std::uint32_t wall_collisions = 0;      // contact episodes of the body sphere with walls
  std::uint32_t box_side_collisions = 0;  // ... with box sides
  std::uint64_t first_collision_us = kNever;
  bool in_collision = false;
  bool crossed_target_wall = false;       // the centre passed through the target wall's plane
  bool crossed_through_opening = false;   // ... inside the target opening
  std::uint64_t crossing_us = kNever;
  // Minimum over the time the body sphere straddled the target wall plane of (distance from
  // the centre to the nearest solid point of the wall: an opening edge, in 3-D) - body radius;
  // negative is contact; NaN if it never straddled.
  double min_opening_clearance_m = std::numeric_limits<double>::quiet_NaN();
};

class World {
 public:
  static constexpr std::size_t kImuQueue = 2048;  // 2 s at 1 kHz
  static constexpr std::size_t kPoseQueue = 64;

  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // Validates the scenario and takes all memory (textures, frame buffers, queues).
  // render_camera = false skips the renderer (physics-only tests and campaigns).
  bool init(const Scenario& sc, std::string* err, bool render_camera = true);
  bool ready() const { return ready_; }
  const Scenario& scenario() const { return sc_; }

  // Steps at 1 kHz until now_us() is the last step boundary <= t_us. Never goes back.
  void advance_to(std::uint64_t t_us);
  std::uint64_t now_us() const { return now_us_; }

  // --- actuators (used by SimAttitudeSink / SimMotorSwitch) ---
  fsw::dev::DevStatus command_attitude(const fsw::dev::AttitudeCommand& cmd);
  fsw::dev::DevStatus arm();
  fsw::dev::DevStatus cut();
  bool armed() const { return armed_; }
  std::uint32_t rejected_commands() const { return rejected_cmds_; }
  std::uint32_t clamped_commands() const { return clamped_cmds_; }

  // --- sensors (used by the device shells) ---
  fsw::dev::DevStatus poll_pose(fsw::dev::PoseSample& out);
  std::size_t drain_imu(fsw::dev::ImuSample* out, std::size_t capacity);
  std::uint32_t imu_dropped() const { return imu_.dropped; }
  // The estimator's reader of the same IMU stream: its own queue, so neither reader starves
  // the other (same samples, same faults).
  std::size_t drain_nav_imu(fsw::dev::ImuSample* out, std::size_t capacity);
  std::uint32_t nav_imu_dropped() const { return nav_imu_.dropped; }
  fsw::dev::DevStatus poll_range(fsw::dev::RangeSample& out);
  fsw::dev::DevStatus poll_baro(fsw::dev::BaroSample& out);
  std::uint32_t range_dropped() const { return range_dropped_; }
  std::uint32_t baro_dropped() const { return baro_dropped_; }
  fsw::dev::DevStatus grab_frame(std::uint8_t* pixels, std::size_t capacity, fsw::dev::CameraFrameMeta& meta);
  bool camera_present() const { return sc_.camera.present && render_; }
  std::uint16_t camera_width() const { return static_cast<std::uint16_t>(sc_.camera.width_px); }
  std::uint16_t camera_height() const { return static_cast<std::uint16_t>(sc_.camera.height_px); }
  // Overrides the scenario's exposure schedule from now on (0 = back to the schedule).
  void set_exposure_override_us(double exposure_us) { exposure_override_us_ = exposure_us; }
  double exposure_us_at(std::uint64_t t_us) const;
  std::uint32_t frames_dropped() const { return frames_dropped_; }

  // --- truth (SIL run report; never visible to flight code) ---
  const VehicleState& truth() const { return vehicle_.state(); }
  const Vehicle& vehicle() const { return vehicle_; }
  const FootContact& foot(int i) const { return contact_.foot(i); }
  int feet_in_contact() const;
  // First foot contact after the vehicle has been fully airborne for 0.5 s (kNever if none).
  std::uint64_t first_touchdown_us() const { return first_touchdown_us_; }
  std::uint64_t first_box_contact_us() const { return first_box_contact_us_; }
  // Resting: at least three feet on the same box top (or the floor), nearly still.
  bool resting_on_box(int* box_index) const;
  bool resting_on_floor() const;
  const PassageTruth& passage() const { return passage_; }
  BoxTruth box_truth(int box_index) const;
  // Height of the feet (vehicle level) above the floor or box top under the vehicle, m.
  double feet_clearance_m() const;
  // Distance from origin_w along the unit vector dir_w to the first floor or box surface;
  // false if the ray meets none (pointing up, or off the floor's edge).
  bool ray_cast_m(const Eigen::Vector3d& origin_w, const Eigen::Vector3d& dir_w, double& distance_m) const;
  // What a perfect range sensor would read now (the beam along -z body from the sensor);
  // false if it meets no surface.
  bool range_truth_m(double& distance_m) const;
  // Motor cuts of an armed vehicle: how many, and the largest feet clearance at one (NaN: none).
  std::uint32_t armed_cuts() const { return armed_cuts_; }
  double max_cut_clearance_m() const { return max_cut_clearance_m_; }

  // --- faults on a schedule (the scenario's [[faults]]) ---
  // The flight software entered this autonomy phase (the SIL runner, from AUTONOMY.STATUS).
  void note_phase(const char* phase) { faults_.note_phase(phase, now_us_); }
  const FaultSchedule& faults() const { return faults_; }
  // The SIL runner served a table_activation fault (faults.hpp).
  void mark_table_activation_served() { faults_.mark_table_activation_served(); }
  BoxTruth target_box_truth() const;   // the mission's target box
  OpeningTruth opening_truth() const;  // the mission's target opening (exists=false if none)
  const BodyContact& body_contact() const { return contact_.body(); }
  Eigen::Vector3d wind_w() const { return wind_w_; }
  Renderer* renderer() { return render_ ? &renderer_ : nullptr; }

 private:
  void step();
  void update_wind(double dt);
  void sample_pose();
  void sample_imu();
  void sample_camera();
  void sample_range();
  void sample_baro();
  void update_truth();
  InnerSetpoint setpoint_from(const fsw::dev::AttitudeCommand& c, bool& clamped) const;

  bool ready_ = false;
  bool render_ = true;
  Scenario sc_;
  Vehicle vehicle_;
  ContactModel contact_;
  Renderer renderer_;
  std::uint64_t now_us_ = 0;
  std::uint64_t step_count_ = 0;

  // Actuators.
  bool armed_ = false;
  InnerSetpoint setpoint_;
  std::uint32_t rejected_cmds_ = 0;
  std::uint32_t clamped_cmds_ = 0;

  // Wind.
  Rng wind_rng_;
  Eigen::Vector3d gust_w_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_w_ = Eigen::Vector3d::Zero();

  // Pose source.
  struct PendingPose {
    std::uint64_t deliver_us;
    fsw::dev::PoseSample s;
    bool dropped;
  };
  Rng pose_rng_;
  std::array<PendingPose, kPoseQueue> pose_q_{};
  std::size_t pose_head_ = 0, pose_count_ = 0;
  std::uint64_t next_pose_us_ = 0;
  std::uint64_t pose_k_ = 0;
  std::uint32_t pose_frame_ = 0;
  std::uint32_t last_pose_frame_out_ = 0;
  bool pose_out_any_ = false;
  fsw::dev::PoseSample latest_pose_{};
  bool latest_pose_new_ = false;

  // IMU.
  // One reader's queue of IMU samples; a full queue loses its oldest sample and counts it.
  struct ImuRing {
    std::array<fsw::dev::ImuSample, kImuQueue> q{};
    std::size_t head = 0, count = 0;
    std::uint32_t dropped = 0;
    void clear() { head = count = 0; dropped = 0; }
    void push(const fsw::dev::ImuSample& s);
    std::size_t drain(fsw::dev::ImuSample* out, std::size_t capacity);
  };
  std::size_t drain_ring(ImuRing& ring, fsw::dev::ImuSample* out, std::size_t capacity);
  Rng imu_rng_;
  ImuRing imu_;
  ImuRing nav_imu_;
  std::uint64_t imu_every_steps_ = 1;
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  double rotor_phase_[4] = {0, 0, 0, 0};
  Eigen::Vector3d vib_dir_[4];
  Eigen::Vector3d a_step_w_ = Eigen::Vector3d::Zero();  // mean acceleration over the last step

  // Camera.
  Rng cam_rng_;
  std::uint64_t cam_k_ = 0;
  std::uint64_t next_frame_us_ = 0;
  std::uint32_t cam_seq_ = 0;
  std::uint32_t frames_dropped_ = 0;
  bool frame_pending_ = false;
  std::uint64_t pending_mid_us_ = 0;
  std::uint32_t pending_seq_ = 0;
  double pending_exposure_us_ = 0.0;
  Eigen::Matrix3d pending_R_wb_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pending_p_wb_ = Eigen::Vector3d::Zero();
  double exposure_override_us_ = 0.0;

  // Range sensor and barometer (own streams: they never change another source's numbers).
  Rng range_rng_;
  std::uint64_t range_k_ = 0;
  std::uint64_t next_range_us_ = 0;
  fsw::dev::RangeSample latest_range_{};
  bool latest_range_new_ = false;
  std::uint32_t range_dropped_ = 0;
  Rng baro_rng_;
  std::uint64_t baro_k_ = 0;
  std::uint64_t next_baro_us_ = 0;
  std::uint64_t last_baro_us_ = 0;
  double baro_drift_m_ = 0.0;
  fsw::dev::BaroSample latest_baro_{};
  bool latest_baro_new_ = false;
  std::uint32_t baro_dropped_ = 0;

  FaultSchedule faults_;
  std::uint32_t armed_cuts_ = 0;
  double max_cut_clearance_m_ = std::numeric_limits<double>::quiet_NaN();

  // Truth bookkeeping.
  std::uint64_t airborne_since_us_ = kNever;
  bool was_airborne_long_ = false;
  std::uint64_t first_touchdown_us_ = kNever;
  std::uint64_t first_box_contact_us_ = kNever;
  PassageTruth passage_;
  double last_target_side_ = 0.0;
  int target_wall_ = -1;
};

}  // namespace sim

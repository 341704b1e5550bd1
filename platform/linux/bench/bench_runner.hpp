// The bench simulator's side of the hardware-in-the-loop links (build/bin/bench_sim).
//
// BenchRunner steps a BenchWorld in real time and joins it to the flight software process
// over the same links the aircraft uses (tables/hil/bench.toml):
//   world pose     -> 84-byte pose packets over UDP        -> fsw UdpPoseSource
//   world IMU      -> IMU_GYRO/IMU_ACCEL CAN frames         -> fsw CanBus (ImuSource)
//   world ESCs     -> ESC_STATUS CAN frames at 20 Hz
//   world camera   -> chunked frames over UDP               -> fsw UdpCameraSource
//   fsw ATT_CMD    -> world inner loop (AttitudeSink)
//   fsw ESC_KILL   -> world motors cut; ESC_ARM -> world motors armed
// Real time, not lockstep: the runner sleeps to absolute deadlines and counts overruns.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fsw/devices.hpp"
#include "plat/camera_udp.hpp"
#include "plat/can_channel.hpp"
#include "plat/clock.hpp"
#include "plat/udp_socket.hpp"
#include "stall_monitor.hpp"

namespace plat {

// What the runner needs from a simulated world (the sim engineer's world behind an adapter,
// or a test double).
class BenchWorld {
 public:
  virtual ~BenchWorld() = default;
  virtual void advance_to(std::uint64_t t_us) = 0;
  virtual fsw::dev::PoseSource& pose() = 0;
  virtual fsw::dev::ImuSource& imu() = 0;
  virtual fsw::dev::CameraSource* camera() = 0;  // null: no camera link
  virtual fsw::dev::AttitudeSink& attitude() = 0;
  virtual fsw::dev::MotorSwitch& motor() = 0;
  // True when the run is over (landed and settled, crashed, left the arena...).
  virtual bool finished(std::uint64_t t_us) = 0;
};

struct BenchLinkConfig {
  Endpoint fsw_pose{0x7F000001u, 47100};
  Endpoint fsw_can{0x7F000001u, 47110};
  std::uint16_t bench_can_port = 47111;
  bool socketcan = false;              // true: raw CAN on can_interface (vcan0) instead of UDP
  std::string can_interface = "vcan0";
  Endpoint fsw_camera{0x7F000001u, 47120};
  std::uint32_t step_us = 1000;          // world step and link service period
  std::uint32_t esc_status_period_us = 50000;
  std::uint64_t max_duration_us = 120000000;
  // A step later than this is a pose deadline miss: the flight side's pose gap then exceeds
  // two 100 Hz periods, well on the way to its 50 ms stale bound, because of the bench.
  std::uint32_t pose_deadline_us = 20000;
  // After a late step the runner sleeps at least this long (never runs back to back at FIFO).
  std::uint32_t min_sleep_after_overrun_us = 200;
};

// Which of the bench's links to the flight software are cut (a cable pulled: the scenario's
// [[faults]] on the bench). A cut link sends nothing; the world's samples are still taken and
// dropped, so a restored link carries only samples newer than the restore.
struct BenchLinkCut {
  bool pose = false;
  bool imu = false;     // the IMU frames on the CAN bus (ESC status and fsw's frames go on)
  bool camera = false;
  bool any() const { return pose || imu || camera; }
};

struct BenchCounters {
  std::uint64_t steps = 0;
  std::uint32_t overruns = 0;          // a step that started after its deadline
  std::uint32_t pose_deadline_misses = 0;  // steps later than pose_deadline_us (machine too loaded)
  std::uint64_t max_late_us = 0;           // the latest any step started after its deadline
  std::uint32_t pose_sent = 0;
  std::uint32_t imu_frames_sent = 0;
  std::uint32_t camera_frames_sent = 0;
  std::uint32_t att_cmds = 0;
  std::uint32_t kills = 0;
  std::uint32_t arms = 0;
  std::uint32_t malformed_from_fsw = 0;
  std::uint32_t send_errors = 0;
  std::uint32_t pose_withheld = 0;         // samples the world made while the pose link was cut
  std::uint32_t imu_samples_withheld = 0;  // the same for the IMU
  std::uint32_t camera_frames_withheld = 0;
  std::uint32_t link_cuts = 0;             // cut edges (any link going from up to cut)
  std::uint32_t link_restores = 0;         // restore edges (every link up again)
  std::uint64_t first_att_cmd_us = 0;
  std::uint64_t last_att_cmd_us = 0;
};

class BenchRunner {
 public:
  BenchRunner(BenchWorld& world, const BenchLinkConfig& cfg);
  bool open();  // binds the sockets and allocates the camera buffer
  // One step at time t_us (world advance, then every link). Public for tests.
  void step(std::uint64_t t_us);
  // Cuts or restores links from the next step on (counted at each edge).
  void set_link_cut(const BenchLinkCut& cut);
  const BenchLinkCut& link_cut() const { return cut_; }
  // Called after every step; returning true ends the run (the bench's ground script).
  using StepHook = bool (*)(void* user, std::uint64_t t_us);
  // Real-time loop until the world is finished, the hook says so, max_duration_us, or stop.
  void run(const std::atomic<bool>* stop, StepHook hook = nullptr, void* user = nullptr);
  const BenchCounters& counters() const { return counters_; }
  // Lateness histogram, per-stage maxima and the worst stalls with their kernel accounting.
  const StallMonitor& stalls() const { return stalls_; }
  bool sched_accounting() const { return probe_ok_; }  // schedstat readable: causes are known

 private:
  void send_pose();
  void send_imu();
  void send_camera(std::uint64_t t_us);
  void service_fsw_frames(std::uint64_t t_us);

  BenchWorld& world_;
  BenchLinkConfig cfg_;
  UdpSocket pose_sock_;
  std::unique_ptr<CanChannel> can_;
  UdpCameraSender cam_tx_;
  std::vector<std::uint8_t> frame_;
  fsw::dev::ImuSample imu_buf_[64];
  std::uint8_t imu_counter_ = 0;
  std::uint8_t esc_counter_ = 0;
  std::uint64_t next_esc_us_ = 0;
  std::uint64_t last_t_us_ = 0;
  BenchCounters counters_{};
  BenchLinkCut cut_{};
  // Wall time of each stage of the current step (filled by step(), read by run()).
  std::uint64_t stage_us_[static_cast<int>(LoopStage::kCount)] = {};
  StallMonitor stalls_;
  ThreadProbe probe_;
  bool probe_ok_ = false;
};

}  // namespace plat

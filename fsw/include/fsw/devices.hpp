// Device interfaces: the only way flight apps reach sensors and actuators.
//
// The simulated world (platform/sim), the bench links (platform/linux over UDP/CAN) and the
// real drivers (platform/linux) all implement these, so the same apps run in simulation, on
// the bench and in flight. Frames and units are fixed in docs/conventions.md.
//
// Rules for every implementation: no exceptions escape, no heap allocation after open(),
// no blocking longer than the call's documented bound; failures are returned as DevStatus.
#pragma once

#include <cstddef>
#include <cstdint>

namespace fsw::dev {

enum class DevStatus : std::uint8_t {
  kOk = 0,       // a new sample/frame was produced or the command was accepted
  kNoData = 1,   // nothing new since the last call (not an error)
  kStale = 2,    // data present but older than the source's staleness bound
  kError = 3,    // device reported an error (bad frame, bus-off, I/O error)
  kNotOpen = 4,  // device missing or not initialised
};

const char* to_string(DevStatus s);

// Motion-capture (or other external) pose. World frame, z up, metres.
struct PoseSample {
  std::uint64_t time_us = 0;       // time of validity on the mission clock
  std::uint32_t frame_number = 0;  // source's own sequence number (detects loss/reorder)
  double position_m[3] = {0, 0, 0};
  double quat_wxyz[4] = {1, 0, 0, 0};  // body-to-world rotation, unit quaternion
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  // Newest sample since the last call (kNoData if none). Never blocks.
  virtual DevStatus poll(PoseSample& out) = 0;
};

// Accelerometer (and optional gyro), body frame FLU. Specific force: at rest on the ground
// the accelerometer reads +9.81 m/s^2 on body z.
struct ImuSample {
  std::uint64_t time_us = 0;
  float specific_force_mps2[3] = {0, 0, 0};
  float angular_rate_radps[3] = {0, 0, 0};
  bool has_gyro = false;
};

class ImuSource {
 public:
  virtual ~ImuSource() = default;
  // Copies every sample produced since the last call, oldest first, up to capacity.
  // Returns the number copied; samples beyond capacity are dropped and counted by the source.
  virtual std::size_t drain(ImuSample* out, std::size_t capacity) = 0;
  virtual std::uint32_t dropped_count() const = 0;
};

// Downward range sensor (time-of-flight or lidar altimeter): distance along the body's down
// axis (-z body) from the sensor to the first surface the beam meets. The surface may be the
// floor, a box top or anything else below; the reading jumps when the beam crosses an edge.
struct RangeSample {
  std::uint64_t time_us = 0;     // time of validity on the mission clock
  float range_m = 0;             // metres along the beam; meaningful only when in_range
  bool in_range = false;         // false: nothing within the sensor's window (too far or too near)
};

class RangeSource {
 public:
  virtual ~RangeSource() = default;
  // Newest sample since the last call (kNoData if none). Never blocks.
  virtual DevStatus poll(RangeSample& out) = 0;
};

// Barometric altimeter: altitude from static pressure, metres, with an unknown offset and a
// slow drift (weather, temperature); only its changes over minutes are trustworthy.
struct BaroSample {
  std::uint64_t time_us = 0;
  float altitude_m = 0;
};

class BaroSource {
 public:
  virtual ~BaroSource() = default;
  // Newest sample since the last call (kNoData if none). Never blocks.
  virtual DevStatus poll(BaroSample& out) = 0;
};

// Setpoint for the aircraft's inner attitude loop (the low-level autopilot).
struct AttitudeCommand {
  std::uint64_t time_us = 0;
  float roll_rad = 0;
  float pitch_rad = 0;
  float yaw_rad = 0;                // used when yaw_rate_mode is false
  float yaw_rate_radps = 0;         // used when yaw_rate_mode is true
  bool yaw_rate_mode = false;
  float collective_thrust_n = 0;    // total thrust of the four rotors, newtons
};

class AttitudeSink {
 public:
  virtual ~AttitudeSink() = default;
  virtual DevStatus send(const AttitudeCommand& cmd) = 0;
};

// Motor enable/kill line (GPIO on the aircraft, simulated in SIL). cut() must always work
// and is latched until arm() is called again from a safe state.
class MotorSwitch {
 public:
  virtual ~MotorSwitch() = default;
  virtual DevStatus arm() = 0;
  virtual DevStatus cut() = 0;
  virtual bool armed() const = 0;
};

struct CameraFrameMeta {
  std::uint64_t exposure_mid_us = 0;  // mid-exposure time on the mission clock
  std::uint32_t exposure_us = 0;
  std::uint32_t sequence = 0;         // source's frame counter (detects drops)
  std::uint16_t width = 0;
  std::uint16_t height = 0;
};

// 8-bit monochrome camera. grab() fills a caller-owned buffer (a frame-pool slot).
class CameraSource {
 public:
  virtual ~CameraSource() = default;
  virtual std::uint16_t width() const = 0;
  virtual std::uint16_t height() const = 0;
  // Copies the newest frame into pixels (row stride = width bytes). kNoData if no new frame.
  virtual DevStatus grab(std::uint8_t* pixels, std::size_t capacity_bytes, CameraFrameMeta& meta) = 0;
};

// IPv4 address and UDP port, both in host byte order (0x7F000001 is 127.0.0.1).
struct DatagramAddress {
  std::uint32_t ipv4 = 0;
  std::uint16_t port = 0;
  bool operator==(const DatagramAddress& o) const { return ipv4 == o.ipv4 && port == o.port; }
  bool operator!=(const DatagramAddress& o) const { return !(*this == o); }
};

// Parses dotted-quad text ("127.0.0.1") into out with the given port. False (out untouched)
// for anything else: missing or extra parts, a part above 255, signs, spaces, empty text.
bool parse_ipv4(const char* dotted_quad, std::uint16_t port, DatagramAddress& out);

// One datagram slot of a batch receive. The caller owns data (capacity bytes).
struct DatagramSlot {
  std::uint8_t* data = nullptr;
  std::size_t capacity = 0;
  std::size_t length = 0;      // bytes stored (<= capacity)
  bool truncated = false;      // the datagram was longer than capacity; the excess is lost
  DatagramAddress from{};
};

// Counters every implementation keeps from open() on (reset_counters() zeroes them).
struct DatagramCounters {
  std::uint32_t sent = 0;          // datagrams handed to the network
  std::uint32_t send_errors = 0;   // send() calls that failed (buffer full counts here too)
  std::uint32_t received = 0;      // datagrams delivered by receive()
  std::uint32_t receive_errors = 0;
  std::uint32_t truncated = 0;
};

// A datagram port: the ground command uplink (ci) and the telemetry downlink (to). Linux
// implements it with a non-blocking UDP socket (platform/linux/udp_socket.hpp); tests use a
// fake that queues datagrams in memory. Never blocks.
class DatagramPort {
 public:
  virtual ~DatagramPort() = default;
  // Binds the port (port 0: any free port, see local_port()). shared = true lets another
  // process bind the same address; a command port is opened exclusive so nobody can steal
  // its datagrams. Reopening closes the old binding first. kError: last_error() says why.
  virtual DevStatus open(const DatagramAddress& bind_to, bool shared) = 0;
  virtual void close() = 0;
  virtual bool is_open() const = 0;
  virtual std::uint16_t local_port() const = 0;
  virtual int last_error() const = 0;  // errno-style code of the last failure, 0 if none
  // Size of the receive queue in bytes (bursts between cycles). kError if refused.
  virtual DevStatus set_receive_queue(std::uint32_t bytes) = 0;
  // Fills up to count slots with queued datagrams, oldest first, and sets received to how
  // many. kOk with received >= 1, kNoData when the queue is empty, kError, kNotOpen.
  virtual DevStatus receive(DatagramSlot* slots, std::size_t count, std::size_t& received) = 0;
  virtual DevStatus send(const DatagramAddress& to, const void* data, std::size_t length) = 0;
  // Datagrams the receive queue dropped because it was full, counted since open(), read
  // from the network stack at the time of the call (no datagram needs to arrive for it).
  // kError if this system cannot say.
  virtual DevStatus queue_drops(std::uint32_t& total) = 0;
  virtual const DatagramCounters& counters() const = 0;
  virtual void reset_counters() = 0;
};

// A fault seam at a background worker's boundary (the vision pipeline): what the task is to
// do at the start of one run. Compiled into every build and inert unless a device set
// provides one: only the SIL wires it, to a scenario's [[faults]] (vision_hang, vision_throw);
// flight and bench device sets leave it null. Called on the worker's thread.
enum class WorkerFault : std::uint8_t {
  kNone = 0,
  kHang = 1,   // the run does not return until hang_until_us (mission time)
  kThrow = 2,  // the run throws an exception
};

class WorkerFaultSeam {
 public:
  virtual ~WorkerFaultSeam() = default;
  // hang_until_us is set for kHang (UINT64_MAX: for ever).
  virtual WorkerFault at_run(std::uint64_t now_us, std::uint64_t& hang_until_us) = 0;
};

}  // namespace fsw::dev

// Motion-capture pose over UDP (packet layout: docs/operations.md, "Pose packet").
//
// 84-byte little-endian datagram, one per mocap frame:
//   off size field
//    0   4  magic 'Q','P','S','E'
//    4   2  version (1)
//    6   2  flags: bit0 tracking valid
//    8   4  frame_number (mocap's own counter, +1 per frame)
//   12   4  reserved, 0
//   16   8  source_time_us (mocap clock, time of validity)
//   24  24  position_m x, y, z (float64, world frame z up)
//   48  32  quaternion w, x, y, z (float64, body-to-world)
//   80   4  CRC-32 (IEEE 802.3, as zlib's crc32) of bytes 0..79
//
// UdpPoseSource implements fsw::dev::PoseSource: it drains the socket each poll (bounded),
// rejects malformed packets by reason, drops reordered/duplicate frames, counts lost frames
// from frame-number gaps, maps source time onto the mission clock, and reports kStale when the
// newest pose is older than stale_after_us.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fsw/devices.hpp"
#include "plat/clock.hpp"
#include "plat/udp_socket.hpp"

namespace plat {

constexpr std::size_t kPosePacketBytes = 84;
constexpr std::uint16_t kPosePacketVersion = 1;

struct PosePacket {
  std::uint32_t frame_number = 0;
  std::uint64_t source_time_us = 0;
  bool tracking_valid = true;
  double position_m[3] = {0, 0, 0};
  double quat_wxyz[4] = {1, 0, 0, 0};
};

enum class PoseDecode : std::uint8_t { kOk = 0, kBadSize, kBadMagic, kBadVersion, kBadCrc, kBadValue, kNotTracking };
const char* to_string(PoseDecode d);

std::uint32_t crc32_ieee(const std::uint8_t* data, std::size_t len);
void encode_pose_packet(const PosePacket& p, std::uint8_t* out /* kPosePacketBytes */);
// Also normalises the quaternion (rejects |q| outside [0.9, 1.1]: not a rotation).
PoseDecode decode_pose_packet(const std::uint8_t* in, std::size_t len, PosePacket& p);

struct PoseUdpConfig {
  std::uint16_t port = 0;             // 0 = ephemeral (tests); see local_port()
  std::uint32_t stale_after_us = 50000;
  std::uint32_t restart_jump_frames = 1000;  // backwards jump larger than this = source restart
  std::uint16_t max_packets_per_poll = 32;
};

struct PoseUdpCounters {
  std::uint32_t accepted = 0;
  std::uint32_t lost = 0;          // frame-number gaps
  std::uint32_t reordered = 0;     // older than the newest accepted: discarded
  std::uint32_t duplicates = 0;
  std::uint32_t stale_events = 0;  // transitions into stale
  std::uint32_t restarts = 0;
  std::uint32_t not_tracking = 0;
  std::uint32_t rejected_size = 0;
  std::uint32_t rejected_magic = 0;  // magic or version
  std::uint32_t rejected_crc = 0;
  std::uint32_t rejected_value = 0;
  std::uint32_t socket_errors = 0;
};

// The pose filter without the socket: feed it datagrams, ask it for the newest pose.
class PoseStreamTracker {
 public:
  PoseStreamTracker(const TimeSource& clock, const PoseUdpConfig& cfg) : clock_(clock), cfg_(cfg) {}
  // Handles one datagram received at rx_us (mission clock).
  void on_datagram(const std::uint8_t* data, std::size_t len, std::uint64_t rx_us);
  // kOk: a new pose since the last call. kStale: out holds the last pose, older than the bound.
  fsw::dev::DevStatus take(fsw::dev::PoseSample& out);
  const PoseUdpCounters& counters() const { return counters_; }
  PoseUdpCounters& mutable_counters() { return counters_; }
  void reset_counters() { counters_ = PoseUdpCounters{}; }
  // Mission time minus source time, learned as the smallest one-way delay seen.
  std::int64_t clock_offset_us() const { return offset_us_; }

 private:
  void accept(const PosePacket& p, std::uint64_t rx_us);

  const TimeSource& clock_;
  PoseUdpConfig cfg_;
  PoseUdpCounters counters_{};
  bool have_any_ = false;
  bool fresh_ = false;
  bool stale_reported_ = false;
  std::uint32_t last_frame_ = 0;
  std::int64_t offset_us_ = 0;
  fsw::dev::PoseSample last_{};
};

class UdpPoseSource final : public fsw::dev::PoseSource {
 public:
  UdpPoseSource(const TimeSource& clock, const PoseUdpConfig& cfg);
  NetStatus open();
  std::uint16_t local_port() const { return sock_.local_port(); }
  fsw::dev::DevStatus poll(fsw::dev::PoseSample& out) override;
  const PoseUdpCounters& counters() const { return tracker_.counters(); }
  void reset_counters() { tracker_.reset_counters(); }
  const PoseStreamTracker& tracker() const { return tracker_; }

 private:
  const TimeSource& clock_;
  PoseUdpConfig cfg_;
  UdpSocket sock_;
  PoseStreamTracker tracker_;
};

}  // namespace plat

// Camera frames over UDP for the bench (bench_sim renders, the flight software grabs).
//
// One 8-bit mono frame is split into chunks, one datagram each, little-endian header:
//   off size field
//    0   4  magic 'Q','C','A','M'
//    4   2  version (1)
//    6   2  chunk_index
//    8   2  chunk_count
//   10   2  width
//   12   2  height
//   14   2  payload_bytes (<= kCameraChunkPayload)
//   16   4  sequence (frame counter)
//   20   4  exposure_us
//   24   8  exposure_mid_us (sender's clock)
//   32   8  send_time_us   (sender's clock, used to learn the clock offset)
//   40   -  payload: bytes [chunk_index * kCameraChunkPayload, + payload_bytes) of the frame
// Both times must be below 2^62 us, or the datagram is counted bad. A frame is delivered only
// when every chunk arrived; a frame missing chunks when the next
// sequence starts is dropped and counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fsw/devices.hpp"
#include "plat/clock.hpp"
#include "plat/udp_socket.hpp"

namespace plat {

constexpr std::size_t kCameraChunkHeader = 40;
constexpr std::size_t kCameraChunkPayload = 1400;
constexpr std::uint16_t kCameraMaxChunks = 1024;

struct UdpCameraConfig {
  std::uint16_t port = 0;
  std::uint16_t width = 320;
  std::uint16_t height = 240;
  std::uint16_t max_datagrams_per_grab = 1024;
};

struct UdpCameraCounters {
  std::uint32_t frames_completed = 0;
  std::uint32_t frames_delivered = 0;
  std::uint32_t frames_incomplete = 0;  // chunks lost: dropped
  std::uint32_t frames_overwritten = 0;  // completed but never grabbed
  std::uint32_t bad_datagrams = 0;       // magic/size/geometry wrong
  std::uint32_t socket_errors = 0;
};

class UdpCameraSource final : public fsw::dev::CameraSource {
 public:
  UdpCameraSource(const TimeSource& clock, const UdpCameraConfig& cfg);
  NetStatus open();  // allocates the two frame buffers and binds
  std::uint16_t local_port() const { return sock_.local_port(); }
  std::uint16_t width() const override { return cfg_.width; }
  std::uint16_t height() const override { return cfg_.height; }
  fsw::dev::DevStatus grab(std::uint8_t* pixels, std::size_t capacity_bytes,
                           fsw::dev::CameraFrameMeta& meta) override;
  const UdpCameraCounters& counters() const { return counters_; }
  // What grab() does with each datagram it receives (checks, counts, reassembles; rx_us is the
  // receive time on the flight clock). Public so the reassembly can be driven without a socket
  // (the camera_udp fuzzer); a frame it completes is delivered by the next grab().
  void on_datagram(const std::uint8_t* d, std::size_t n, std::uint64_t rx_us);

 private:
  void start_frame(std::uint32_t seq, std::uint16_t chunks);

  const TimeSource& clock_;
  UdpCameraConfig cfg_;
  UdpSocket sock_;
  std::vector<std::uint8_t> assembling_;
  std::vector<std::uint8_t> ready_;
  std::vector<std::uint8_t> got_chunk_;
  std::vector<std::uint8_t> rx_buf_;
  bool assembling_active_ = false;
  std::uint32_t asm_seq_ = 0;
  std::uint16_t asm_chunks_ = 0;
  std::uint16_t asm_received_ = 0;
  fsw::dev::CameraFrameMeta asm_meta_{};
  bool ready_valid_ = false;
  fsw::dev::CameraFrameMeta ready_meta_{};
  bool have_offset_ = false;
  std::int64_t offset_us_ = 0;
  UdpCameraCounters counters_{};
};

class UdpCameraSender {
 public:
  NetStatus open(const Endpoint& local, const Endpoint& dest);
  // Sends all chunks of one frame. kWouldBlock/kError if any chunk failed (the frame is lost).
  NetStatus send_frame(const std::uint8_t* pixels, std::uint16_t width, std::uint16_t height,
                       const fsw::dev::CameraFrameMeta& meta, std::uint64_t send_time_us);

 private:
  UdpSocket sock_;
  Endpoint dest_{};
  std::uint8_t buf_[kCameraChunkHeader + kCameraChunkPayload] = {};
};

}  // namespace plat

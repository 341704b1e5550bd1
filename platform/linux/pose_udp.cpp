#include "plat/pose_udp.hpp"

#include <cmath>
#include <cstring>

#include "fsw/byte_order.hpp"

namespace plat {

using fsw::dev::DevStatus;

namespace {
constexpr std::uint8_t kMagic[4] = {'Q', 'P', 'S', 'E'};
}  // namespace

const char* to_string(PoseDecode d) {
  switch (d) {
    case PoseDecode::kOk: return "ok";
    case PoseDecode::kBadSize: return "bad_size";
    case PoseDecode::kBadMagic: return "bad_magic";
    case PoseDecode::kBadVersion: return "bad_version";
    case PoseDecode::kBadCrc: return "bad_crc";
    case PoseDecode::kBadValue: return "bad_value";
    case PoseDecode::kNotTracking: return "not_tracking";
  }
  return "unknown";
}

std::uint32_t crc32_ieee(const std::uint8_t* data, std::size_t len) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < len; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

void encode_pose_packet(const PosePacket& p, std::uint8_t* out) {
  std::memcpy(out, kMagic, 4);
  fsw::store_le16(out + 4, kPosePacketVersion);
  fsw::store_le16(out + 6, p.tracking_valid ? 1u : 0u);
  fsw::store_le32(out + 8, p.frame_number);
  fsw::store_le32(out + 12, 0);
  fsw::store_le64(out + 16, p.source_time_us);
  for (int i = 0; i < 3; ++i) fsw::store_le_f64(out + 24 + 8 * i, p.position_m[i]);
  for (int i = 0; i < 4; ++i) fsw::store_le_f64(out + 48 + 8 * i, p.quat_wxyz[i]);
  fsw::store_le32(out + 80, crc32_ieee(out, 80));
}

PoseDecode decode_pose_packet(const std::uint8_t* in, std::size_t len, PosePacket& p) {
  if (in == nullptr || len != kPosePacketBytes) return PoseDecode::kBadSize;
  if (std::memcmp(in, kMagic, 4) != 0) return PoseDecode::kBadMagic;
  if (fsw::load_le16(in + 4) != kPosePacketVersion) return PoseDecode::kBadVersion;
  if (fsw::load_le32(in + 80) != crc32_ieee(in, 80)) return PoseDecode::kBadCrc;
  PosePacket q;
  q.tracking_valid = (fsw::load_le16(in + 6) & 1u) != 0;
  q.frame_number = fsw::load_le32(in + 8);
  q.source_time_us = fsw::load_le64(in + 16);
  double n2 = 0;
  for (int i = 0; i < 3; ++i) {
    q.position_m[i] = fsw::load_le_f64(in + 24 + 8 * i);
    if (!std::isfinite(q.position_m[i]) || std::fabs(q.position_m[i]) > 1e4) return PoseDecode::kBadValue;
  }
  for (int i = 0; i < 4; ++i) {
    q.quat_wxyz[i] = fsw::load_le_f64(in + 48 + 8 * i);
    if (!std::isfinite(q.quat_wxyz[i])) return PoseDecode::kBadValue;
    n2 += q.quat_wxyz[i] * q.quat_wxyz[i];
  }
  const double n = std::sqrt(n2);
  if (n < 0.9 || n > 1.1) return PoseDecode::kBadValue;
  for (double& c : q.quat_wxyz) c /= n;
  if (!q.tracking_valid) {
    p = q;
    return PoseDecode::kNotTracking;
  }
  p = q;
  return PoseDecode::kOk;
}

void PoseStreamTracker::on_datagram(const std::uint8_t* data, std::size_t len, std::uint64_t rx_us) {
  PosePacket p;
  switch (decode_pose_packet(data, len, p)) {
    case PoseDecode::kOk: break;
    case PoseDecode::kBadSize: ++counters_.rejected_size; return;
    case PoseDecode::kBadMagic:
    case PoseDecode::kBadVersion: ++counters_.rejected_magic; return;
    case PoseDecode::kBadCrc: ++counters_.rejected_crc; return;
    case PoseDecode::kBadValue: ++counters_.rejected_value; return;
    case PoseDecode::kNotTracking: ++counters_.not_tracking; return;  // mocap lost the body
  }
  if (have_any_) {
    const std::uint32_t last = last_frame_;
    if (p.frame_number == last) {
      ++counters_.duplicates;
      return;
    }
    if (p.frame_number < last) {
      if (last - p.frame_number <= cfg_.restart_jump_frames) {
        ++counters_.reordered;
        return;
      }
      ++counters_.restarts;  // mocap restarted its counter: start over, relearn the clock
      have_any_ = false;
    } else {
      counters_.lost += p.frame_number - last - 1u;
    }
  }
  accept(p, rx_us);
}

void PoseStreamTracker::accept(const PosePacket& p, std::uint64_t rx_us) {
  const std::int64_t off = static_cast<std::int64_t>(rx_us) - static_cast<std::int64_t>(p.source_time_us);
  // The smallest delay seen is the best estimate of the clock offset (network jitter only
  // ever adds delay). Re-learned from scratch after a restart.
  if (!have_any_ || off < offset_us_) offset_us_ = off;
  have_any_ = true;
  last_frame_ = p.frame_number;
  const std::int64_t t = static_cast<std::int64_t>(p.source_time_us) + offset_us_;
  last_.time_us = t > 0 ? static_cast<std::uint64_t>(t) : 0u;
  last_.frame_number = p.frame_number;
  std::memcpy(last_.position_m, p.position_m, sizeof last_.position_m);
  std::memcpy(last_.quat_wxyz, p.quat_wxyz, sizeof last_.quat_wxyz);
  fresh_ = true;
  stale_reported_ = false;
  ++counters_.accepted;
}

DevStatus PoseStreamTracker::take(fsw::dev::PoseSample& out) {
  if (!have_any_) return DevStatus::kNoData;
  const std::uint64_t now = clock_.now_us();
  const bool stale = now > last_.time_us && (now - last_.time_us) > cfg_.stale_after_us;
  if (stale) {
    if (!stale_reported_) ++counters_.stale_events;
    stale_reported_ = true;
    fresh_ = false;
    out = last_;
    return DevStatus::kStale;
  }
  if (!fresh_) return DevStatus::kNoData;
  fresh_ = false;
  out = last_;
  return DevStatus::kOk;
}

UdpPoseSource::UdpPoseSource(const TimeSource& clock, const PoseUdpConfig& cfg)
    : clock_(clock), cfg_(cfg), tracker_(clock, cfg) {}

NetStatus UdpPoseSource::open() { return sock_.open(Endpoint::any(cfg_.port)); }

DevStatus UdpPoseSource::poll(fsw::dev::PoseSample& out) {
  if (!sock_.is_open()) return DevStatus::kNotOpen;
  std::uint8_t buf[kPosePacketBytes + 1];  // +1 so an oversize datagram shows as truncated
  for (std::uint16_t i = 0; i < cfg_.max_packets_per_poll; ++i) {
    std::size_t n = 0;
    const NetStatus st = sock_.recv_from(buf, sizeof buf, n, nullptr);
    if (st == NetStatus::kWouldBlock) break;
    if (st == NetStatus::kTruncated) {
      ++tracker_.mutable_counters().rejected_size;
      continue;
    }
    if (st != NetStatus::kOk) {
      ++tracker_.mutable_counters().socket_errors;
      break;
    }
    tracker_.on_datagram(buf, n, clock_.now_us());
  }
  return tracker_.take(out);
}

}  // namespace plat

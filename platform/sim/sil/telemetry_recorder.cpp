#include "telemetry_recorder.hpp"

namespace sil {

TelemetryRecorder::TelemetryRecorder() {
  // sodium_init is idempotent (returns 1 if already done); -1 means the library is unusable.
  sodium_ok_ = sodium_init() >= 0;
  crypto_hash_sha256_init(&st_);
}

TelemetryRecorder::~TelemetryRecorder() = default;

bool TelemetryRecorder::attach(fsw::SoftwareBus& sb, const fsw::MsgId* mids, std::size_t n, std::uint16_t depth) {
  sb_ = &sb;
  if (sb.create_pipe("SIL_REC", depth, pipe_) != fsw::SbStatus::kOk) return false;
  for (std::size_t i = 0; i < n && i < kMaxMids; ++i) {
    if (sb.subscribe(pipe_, mids[i], depth) != fsw::SbStatus::kOk) return false;
  }
  return true;
}

bool TelemetryRecorder::open_file(const char* path) {
  recording_ = file_.open(path, nullptr);
  return recording_;
}

std::size_t TelemetryRecorder::drain(PacketFn on_packet, void* user, std::uint64_t now_us) {
  if (sb_ == nullptr) return 0;
  std::size_t n = 0;
  std::size_t len = 0;
  // Bounded by the pipe depth: receive() returns kEmpty when the pipe is drained.
  for (std::size_t k = 0; k < 4096 && sb_->receive(pipe_, buf_, sizeof buf_, len) == fsw::SbStatus::kOk; ++k) {
    crypto_hash_sha256_update(&st_, buf_, len);
    if (recording_ && !file_.write(now_us, buf_, len)) {
      file_.close();
      recording_ = false;  // stop recording to file; the hash continues
    }
    if (on_packet != nullptr) on_packet(user, buf_, len);
    ++packets_;
    bytes_ += len;
    ++n;
  }
  return n;
}

void TelemetryRecorder::finish(char hex[65]) {
  unsigned char h[crypto_hash_sha256_BYTES];
  crypto_hash_sha256_final(&st_, h);
  static const char* kHex = "0123456789abcdef";
  for (std::size_t i = 0; i < crypto_hash_sha256_BYTES; ++i) {
    hex[2 * i] = kHex[h[i] >> 4];
    hex[2 * i + 1] = kHex[h[i] & 15];
  }
  hex[64] = '\0';
  if (!sodium_ok_) std::snprintf(hex, 65, "sodium_init_failed");
  finished_ = true;
  file_.close();
  recording_ = false;
}

std::uint32_t TelemetryRecorder::pipe_drops(const fsw::SoftwareBus& sb) const {
  fsw::PipeStats ps;
  return sb.pipe_stats(pipe_, ps) ? ps.drops : 0;
}

}  // namespace sil

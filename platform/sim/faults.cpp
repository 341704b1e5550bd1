#include "faults.hpp"

#include <cmath>
#include <cstring>

namespace sim {

namespace {
struct KindName {
  FaultKind kind;
  const char* name;
};
constexpr KindName kKindNames[kFaultKinds] = {
    {FaultKind::kPoseLoss, "pose_loss"},       {FaultKind::kImuLoss, "imu_loss"},
    {FaultKind::kLinkLoss, "link_loss"},       {FaultKind::kPoseJump, "pose_jump"},
    {FaultKind::kCameraStall, "camera_stall"}, {FaultKind::kCameraLoss, "camera_loss"},
    {FaultKind::kFramesLate, "frames_late"},   {FaultKind::kAccelSaturation, "accel_saturation"},
    {FaultKind::kAttitudeLinkLoss, "attitude_link_loss"}, {FaultKind::kVisionHang, "vision_hang"},
    {FaultKind::kVisionThrow, "vision_throw"},     {FaultKind::kTableActivation, "table_activation"},
};
}  // namespace

const char* to_string(FaultKind k) {
  for (const KindName& n : kKindNames) {
    if (n.kind == k) return n.name;
  }
  return "?";
}

bool parse_fault_kind(const std::string& s, FaultKind& k) {
  for (const KindName& n : kKindNames) {
    if (s == n.name) {
      k = n.kind;
      return true;
    }
  }
  return false;
}

void FaultSchedule::configure(const std::vector<FaultSpec>& faults) {
  n_ = faults.size() < kMaxFaults ? faults.size() : kMaxFaults;
  for (std::size_t i = 0; i < n_; ++i) {
    spec_[i] = faults[i];
    started_[i] = ended_[i] = served_[i] = false;
    end_us_[i] = 0;
  }
  active_mask_.store(0);
  vision_hang_end_us_.store(0);
  record_ = FaultRecord{};
}

void FaultSchedule::start(std::size_t i, std::uint64_t now_us) {
  started_[i] = true;
  const double d_us = spec_[i].duration_s * 1e6;
  end_us_[i] = spec_[i].duration_s > 0 ? now_us + static_cast<std::uint64_t>(std::llround(d_us)) : ~0ull;
  ++record_.triggered;
  if (now_us < record_.first_start_us) record_.first_start_us = now_us;
}

void FaultSchedule::refresh_mask() {
  std::uint32_t m = 0;
  std::uint64_t hang_end_us = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    if (started_[i] && !ended_[i]) {
      m |= 1u << static_cast<unsigned>(spec_[i].kind);
      if (spec_[i].kind == FaultKind::kVisionHang && end_us_[i] > hang_end_us) hang_end_us = end_us_[i];
    }
  }
  vision_hang_end_us_.store(hang_end_us, std::memory_order_relaxed);
  active_mask_.store(m, std::memory_order_relaxed);
}

void FaultSchedule::update(std::uint64_t now_us) {
  if (n_ == 0) return;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!started_[i] && spec_[i].at_s >= 0 && static_cast<double>(now_us) >= spec_[i].at_s * 1e6) start(i, now_us);
    if (started_[i] && !ended_[i] && now_us >= end_us_[i]) ended_[i] = true;
  }
  refresh_mask();
}

void FaultSchedule::note_phase(const char* phase, std::uint64_t now_us) {
  if (n_ == 0 || phase == nullptr) return;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!started_[i] && spec_[i].at_s < 0 && spec_[i].at_phase == phase) start(i, now_us);
  }
  refresh_mask();
}

bool FaultSchedule::camera_link_cut() const {
  if (active(FaultKind::kCameraLoss)) return true;
  for (std::size_t i = 0; i < n_; ++i) {
    if (spec_[i].kind == FaultKind::kLinkLoss && spec_[i].camera && started_[i] && !ended_[i]) return true;
  }
  return false;
}

const FaultSpec* FaultSchedule::table_activation_due() const {
  for (std::size_t i = 0; i < n_; ++i) {
    if (spec_[i].kind == FaultKind::kTableActivation && started_[i] && !served_[i]) return &spec_[i];
  }
  return nullptr;
}

void FaultSchedule::mark_table_activation_served() {
  for (std::size_t i = 0; i < n_; ++i) {
    if (spec_[i].kind == FaultKind::kTableActivation && started_[i] && !served_[i]) {
      served_[i] = true;
      return;
    }
  }
}

const FaultSpec* FaultSchedule::active_spec(FaultKind k) const {
  for (std::size_t i = 0; i < n_; ++i) {
    if (spec_[i].kind == k && started_[i] && !ended_[i]) return &spec_[i];
  }
  return nullptr;
}

}  // namespace sim

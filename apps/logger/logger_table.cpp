#include "logger_table.hpp"

#include <cstdio>
#include <iterator>

namespace logger {
namespace {

const fsw::ParamDesc kParams[] = {
    {"enabled", fsw::ParamType::kBool, "", 0, 0, true, "record from start-up (commands START/STOP change it)"},
    {"root_dir", fsw::ParamType::kString, "", 1, fsw::kTableMaxString - 1, true,
     "directory that holds one run_<time>_<pid>/ folder per boot"},
    {"max_total_mb", fsw::ParamType::kInt, "MiB", 1, 65536, true,
     "hard cap on all files this app writes; oldest files/segments are deleted first"},
    {"tlm_file_kb", fsw::ParamType::kInt, "KiB", 4, 262144, true, "telemetry files rotate at this size"},
    {"frames_per_segment", fsw::ParamType::kInt, "frames", 1, 10000, true,
     "frames per frames_NNNNNN/ folder (the unit of deletion)"},
    {"record_frames", fsw::ParamType::kBool, "", 0, 0, true, "record camera frames from the frame pool"},
    {"frame_every", fsw::ParamType::kInt, "frames", 1, 1000, true, "record every Nth new camera frame"},
    {"record_mids", fsw::ParamType::kIntArray, "", 0x0800, 0x08FF, true,
     "telemetry message ids to record", 0, "", 1, RecordPolicy::kMaxIds},
    {"record_every", fsw::ParamType::kIntArray, "packets", 1, 100000, true,
     "per id in record_mids: record every Nth packet", 0, "", 1, RecordPolicy::kMaxIds},
    {"pipe_depth", fsw::ParamType::kInt, "packets", 4, 256, true, "depth of the logger's input pipe"},
    {"max_packets_per_cycle", fsw::ParamType::kInt, "packets", 1, 1024, true,
     "bound on packets written per cycle"},
    {"hk_period_us", fsw::ParamType::kInt, "us", 100000, 60000000, true, "housekeeping period"},
};

bool rule_arrays_match(const fsw::TableImage& t, char* msg, std::size_t cap) {
  double a[RecordPolicy::kMaxIds];
  double b[RecordPolicy::kMaxIds];
  const std::size_t na = t.get_array("record_mids", a, RecordPolicy::kMaxIds);
  const std::size_t nb = t.get_array("record_every", b, RecordPolicy::kMaxIds);
  if (na == nb) return true;
  std::snprintf(msg, cap, "record_mids has %zu entries, record_every %zu", na, nb);
  return false;
}

bool rule_file_fits_cap(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const std::int64_t file_kb = t.get_int("tlm_file_kb");
  const std::int64_t total_mb = t.get_int("max_total_mb");
  // Two live units (one telemetry file, one frame segment) must fit under the cap.
  if (file_kb * 2 <= total_mb * 1024) return true;
  std::snprintf(msg, cap, "tlm_file_kb %lld is more than half of max_total_mb", static_cast<long long>(file_kb));
  return false;
}

const fsw::CrossRule kRules[] = {
    {"arrays_match", "record_mids and record_every have the same length", rule_arrays_match},
    {"file_fits_cap", "2 * tlm_file_kb <= max_total_mb * 1024", rule_file_fits_cap},
};

}  // namespace

const fsw::TableSchema kTableSchema = {
    "logger", "logger.toml", "On-board recording: disk cap, file rotation, what to record.",
    kParams, std::size(kParams), kRules, std::size(kRules)};

bool params_from_table(const fsw::TableImage& t, Params& out) {
  if (t.index_of("root_dir") < 0 || t.index_of("record_mids") < 0) return false;
  out.enabled = t.get_bool("enabled", out.enabled);
  std::snprintf(out.root_dir, sizeof out.root_dir, "%s", t.get_string("root_dir"));
  out.max_total_bytes = static_cast<std::uint64_t>(t.get_int("max_total_mb", 256)) << 20;
  out.tlm_file_bytes = static_cast<std::uint32_t>(t.get_int("tlm_file_kb", 4096)) << 10;
  out.frames_per_segment = static_cast<std::uint32_t>(t.get_int("frames_per_segment", 100));
  out.record_frames = t.get_bool("record_frames", out.record_frames);
  out.frame_every = static_cast<std::uint32_t>(t.get_int("frame_every", 3));
  double mids[RecordPolicy::kMaxIds];
  double every[RecordPolicy::kMaxIds];
  const std::size_t n = t.get_array("record_mids", mids, RecordPolicy::kMaxIds);
  const std::size_t m = t.get_array("record_every", every, RecordPolicy::kMaxIds);
  out.record_count = static_cast<std::uint16_t>(n < m ? n : m);
  for (std::size_t i = 0; i < out.record_count; ++i) {
    out.record_mids[i] = static_cast<std::uint16_t>(mids[i]);
    out.record_every[i] = static_cast<std::uint32_t>(every[i]);
  }
  out.pipe_depth = static_cast<std::uint16_t>(t.get_int("pipe_depth", 64));
  out.max_packets_per_cycle = static_cast<std::uint16_t>(t.get_int("max_packets_per_cycle", 64));
  out.hk_period_us = static_cast<std::uint32_t>(t.get_int("hk_period_us", 1000000));
  return true;
}

}  // namespace logger

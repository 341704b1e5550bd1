#include "logger_table.hpp"

#include <cstdio>
#include <iterator>

namespace logger {
namespace {

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(LOGGER_PARAMS)};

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
    kParams, std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kAnyCycle};

FSW_PARAM_READER(Params, LOGGER_PARAMS)

}  // namespace logger

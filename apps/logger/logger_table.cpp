#include "logger_table.hpp"

#include <cstdio>
#include <iterator>

namespace logger {
namespace {

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(LOGGER_PARAMS)};

bool arrays_match(const Params& p, char* msg, std::size_t cap) {
  if (p.record_mids_count == p.record_every_count) return true;
  std::snprintf(msg, cap, "record_mids has %u entries, record_every %u", p.record_mids_count, p.record_every_count);
  return false;
}

bool file_fits_cap(const Params& p, char* msg, std::size_t cap) {
  // Two live units (one telemetry file, one frame segment) must fit under the cap.
  if (static_cast<std::uint64_t>(p.tlm_file_kb) * 2 <= static_cast<std::uint64_t>(p.max_total_mb) * 1024) return true;
  std::snprintf(msg, cap, "tlm_file_kb %u is more than half of max_total_mb", p.tlm_file_kb);
  return false;
}

const fsw::CrossRule kRules[] = {
    {"arrays_match", "record_mids and record_every have the same length", fsw::typed_rule<Params, &arrays_match>},
    {"file_fits_cap", "2 * tlm_file_kb <= max_total_mb * 1024", fsw::typed_rule<Params, &file_fits_cap>},
};

}  // namespace

const fsw::TableSchema kTableSchema = {
    "logger", "logger.toml", "On-board recording: disk cap, file rotation, what to record.",
    kParams, std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kAnyCycle};

FSW_PARAM_READER(Params, LOGGER_PARAMS)

}  // namespace logger

#include "heartbeat_table.hpp"

#include <iterator>

namespace heartbeat {
namespace {

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(HEARTBEAT_PARAMS)};

bool rule_hk_not_slower_than_beats(const fsw::TableImage& t, char* msg, std::size_t cap) {
  const std::int64_t beat = t.get_int("beat_divisor");
  const std::int64_t hk = t.get_int("hk_divisor");
  if (hk <= beat) return true;
  std::snprintf(msg, cap, "hk_divisor %lld > beat_divisor %lld", static_cast<long long>(hk), static_cast<long long>(beat));
  return false;
}

const fsw::CrossRule kRules[] = {
    {"hk_not_slower_than_beats", "hk_divisor <= beat_divisor, so every beat is covered by a housekeeping packet",
     rule_hk_not_slower_than_beats},
};

}  // namespace

const fsw::TableSchema kTableSchema = {
    "heartbeat", "heartbeat.toml", "Heartbeat example app: beat rate, lateness check and label.",
    kParams, std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kAnyCycle};

FSW_PARAM_READER(Params, HEARTBEAT_PARAMS)

}  // namespace heartbeat

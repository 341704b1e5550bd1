#include "heartbeat_table.hpp"

#include <iterator>

namespace heartbeat {
namespace {

const fsw::ParamDesc kParams[] = {FSW_PARAM_DESCS(HEARTBEAT_PARAMS)};

bool hk_not_slower_than_beats(const Params& p, char* msg, std::size_t cap) {
  if (p.hk_divisor <= p.beat_divisor) return true;
  std::snprintf(msg, cap, "hk_divisor %lld > beat_divisor %lld", static_cast<long long>(p.hk_divisor),
                static_cast<long long>(p.beat_divisor));
  return false;
}

const fsw::CrossRule kRules[] = {
    {"hk_not_slower_than_beats", "hk_divisor <= beat_divisor, so every beat is covered by a housekeeping packet",
     fsw::typed_rule<Params, &hk_not_slower_than_beats>},
};

}  // namespace

const fsw::TableSchema kTableSchema = {
    "heartbeat", "heartbeat.toml", "Heartbeat example app: beat rate, lateness check and label.",
    kParams, std::size(kParams), kRules, std::size(kRules), fsw::TableActivation::kAnyCycle};

FSW_PARAM_READER(Params, HEARTBEAT_PARAMS)

}  // namespace heartbeat

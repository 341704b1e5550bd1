#include "heartbeat_table.hpp"

#include <cstdio>
#include <cstring>
#include <iterator>

namespace heartbeat {
namespace {

const fsw::ParamDesc kParams[] = {
    {"nominal_rate_hz", fsw::ParamType::kFloat, "Hz", 0.1, 200.0, true,
     "rate at which the schedule runs the app; sets the expected cycle interval"},
    {"late_tolerance", fsw::ParamType::kFloat, "", 0.0, 1.0, true,
     "a cycle later than (1 + tolerance) / rate after the previous one counts as late"},
    {"beat_divisor", fsw::ParamType::kInt, "cycles", 1, 1000, true, "publish a beat every N cycles"},
    {"hk_divisor", fsw::ParamType::kInt, "cycles", 1, 1000, true, "publish housekeeping every N cycles"},
    {"label", fsw::ParamType::kString, "", 1, kLabelMax - 1, true, "text carried in every beat"},
    {"beat_events", fsw::ParamType::kBool, "", 0, 0, false, "raise an INFO event on every beat", 1.0},
};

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
    kParams, std::size(kParams), kRules, std::size(kRules)};

bool params_from_table(const fsw::TableImage& t, Params& out) {
  if (t.index_of("nominal_rate_hz") < 0 || t.index_of("label") < 0) return false;
  out.nominal_rate_hz = t.get_float("nominal_rate_hz", out.nominal_rate_hz);
  out.late_tolerance = t.get_float("late_tolerance", out.late_tolerance);
  out.beat_divisor = t.get_int("beat_divisor", out.beat_divisor);
  out.hk_divisor = t.get_int("hk_divisor", out.hk_divisor);
  std::snprintf(out.label, sizeof out.label, "%s", t.get_string("label"));
  out.beat_events = t.get_bool("beat_events", out.beat_events);
  return true;
}

}  // namespace heartbeat

// Statistics the campaign summaries share (summary.json, the envelope bins): one definition of
// a percentile and of a JSON number.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace campaign {

// Linear interpolation between the order statistics (p in [0, 1]); NaN for an empty set.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(idx)), hi = static_cast<std::size_t>(std::ceil(idx));
  return v[lo] + (v[hi] - v[lo]) * (idx - lo);
}

// JSON has no NaN: null for statistics of empty sets, else 5 decimals.
inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.5f", v);
  return b;
}

}  // namespace campaign

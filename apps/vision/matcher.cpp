#include "matcher.hpp"

#include <algorithm>
#include <cstdlib>

namespace vision {

bool Matcher::init(int max_features, const MatcherParams& p) {
  if (max_features < 1 || p.max_hamming < 1 || p.max_hamming > 256 || p.ratio <= 0.f || p.ratio > 1.f) return false;
  p_ = p;
  max_ = max_features;
  const auto n = static_cast<std::size_t>(max_features);
  best_a_.assign(n, 0);
  best_a_idx_.assign(n, -1);
  second_a_.assign(n, 0);
  best_b_.assign(n, 0);
  best_b_idx_.assign(n, -1);
  return true;
}

int Matcher::match(const Feature* fa, int na, const Feature* fb, int nb, float radius_px, Match* out, int capacity) {
  if (fa == nullptr || fb == nullptr || out == nullptr || na < 0 || nb < 0) return 0;
  na = std::min(na, max_);
  nb = std::min(nb, max_);
  constexpr std::int32_t kBig = 1 << 20;
  for (int j = 0; j < nb; ++j) { best_b_[j] = kBig; best_b_idx_[j] = -1; }
  const float r2 = radius_px * radius_px;
  const bool gate = radius_px > 0.f;
  for (int i = 0; i < na; ++i) {
    std::int32_t b1 = kBig, b2 = kBig, bi = -1;
    const Feature& a = fa[i];
    for (int j = 0; j < nb; ++j) {
      const Feature& b = fb[j];
      if (a.sign != b.sign) continue;
      if (std::abs(static_cast<int>(a.level) - static_cast<int>(b.level)) > p_.max_scale_diff) continue;
      if (gate) {
        const float dx = a.x - b.x, dy = a.y - b.y;
        if (dx * dx + dy * dy > r2) continue;
      }
      const std::int32_t d = hamming(a, b);
      if (d < b1) { b2 = b1; b1 = d; bi = j; } else if (d < b2) { b2 = d; }
      if (d < best_b_[j]) { best_b_[j] = d; best_b_idx_[j] = i; }
    }
    best_a_[i] = b1;
    second_a_[i] = b2;
    best_a_idx_[i] = bi;
  }
  int n = 0;
  for (int i = 0; i < na && n < capacity; ++i) {
    const int j = best_a_idx_[i];
    if (j < 0 || best_a_[i] > p_.max_hamming) continue;
    if (second_a_[i] < kBig && static_cast<float>(best_a_[i]) > p_.ratio * static_cast<float>(second_a_[i])) continue;
    if (p_.mutual && best_b_idx_[j] != i) continue;
    out[n++] = Match{i, j, best_a_[i]};
  }
  return n;
}

}  // namespace vision

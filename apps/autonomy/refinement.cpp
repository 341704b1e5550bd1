#include "refinement.hpp"

#include <cmath>

namespace autonomy {

std::uint64_t Rng::next_u64() {
  std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform01() {
  // 53 random bits, shifted off zero so log() is finite.
  return (static_cast<double>(next_u64() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double Rng::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  const double u1 = uniform01();
  const double u2 = uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * M_PI * u2);
  have_spare_ = true;
  return r * std::cos(2.0 * M_PI * u2);
}

void WaypointStats::reset() { *this = WaypointStats{}; }

bool WaypointStats::add(const double p[3], const RefineConfig& cfg) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p[i])) {
      ++rejected_;
      return false;
    }
  }
  if (n_ >= cfg.gate_min_n) {
    const double dx = p[0] - mean_[0], dy = p[1] - mean_[1];
    if (std::sqrt(dx * dx + dy * dy) > cfg.gate_m) {
      ++rejected_;
      return false;
    }
  }
  for (int i = 0; i < 3; ++i) prev_mean_[i] = mean_[i];
  ++n_;
  double d_old[3];
  for (int i = 0; i < 3; ++i) {
    d_old[i] = p[i] - mean_[i];
    mean_[i] += d_old[i] / n_;
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m2_[r][c] += d_old[r] * (p[c] - mean_[c]);
  }
  return true;
}

double WaypointStats::cov(int r, int c) const { return n_ < 2 ? 0.0 : m2_[r][c] / (n_ - 1); }

bool WaypointStats::converged(const RefineConfig& cfg) const {
  if (n_ < cfg.n_min || n_ < 2) return false;
  const double dx = mean_[0] - prev_mean_[0], dy = mean_[1] - prev_mean_[1];
  const double dz = mean_[2] - prev_mean_[2];
  return std::sqrt(dx * dx + dy * dy) <= cfg.eps_horz_m && std::fabs(dz) <= cfg.eps_vert_m;
}

std::uint32_t draw_vantage_xy(const WaypointStats& st, const RefineConfig& cfg, Rng& rng, double out[2]) {
  const double floor2 = cfg.min_sigma_m * cfg.min_sigma_m;
  const double cap2 = cfg.max_sigma_m * cfg.max_sigma_m;
  double a = st.cov(0, 0) + floor2, b = st.cov(0, 1), d = st.cov(1, 1) + floor2;
  a = a > cap2 ? cap2 : a;
  d = d > cap2 ? cap2 : d;
  // Keep the clamped matrix positive definite: |b| < sqrt(a d).
  const double bmax = 0.99 * std::sqrt(a * d);
  b = b > bmax ? bmax : (b < -bmax ? -bmax : b);
  // Cholesky of [[a b][b d]].
  const double l11 = std::sqrt(a);
  const double l21 = b / l11;
  const double l22 = std::sqrt(d - l21 * l21);
  std::uint32_t discarded = 0;
  for (std::uint32_t k = 0; k < cfg.max_draws; ++k) {
    const double z1 = rng.normal(), z2 = rng.normal();
    const double ox = l11 * z1, oy = l21 * z1 + l22 * z2;
    if (std::sqrt(ox * ox + oy * oy) <= cfg.cutoff_m) {
      out[0] = st.mean()[0] + ox;
      out[1] = st.mean()[1] + oy;
      return discarded;
    }
    ++discarded;
  }
  out[0] = st.mean()[0];
  out[1] = st.mean()[1];
  return discarded;
}

double draw_vantage_along(double variance_m2, const RefineConfig& cfg, Rng& rng, std::uint32_t* discarded) {
  double v = variance_m2 + cfg.min_sigma_m * cfg.min_sigma_m;
  const double cap2 = cfg.max_sigma_m * cfg.max_sigma_m;
  v = v > cap2 ? cap2 : v;
  const double s = std::sqrt(v);
  std::uint32_t disc = 0;
  for (std::uint32_t k = 0; k < cfg.max_draws; ++k) {
    const double o = s * rng.normal();
    if (std::fabs(o) <= cfg.cutoff_m) {
      if (discarded) *discarded = disc;
      return o;
    }
    ++disc;
  }
  if (discarded) *discarded = disc;
  return 0.0;
}

bool step_toward(double sp_m[3], const double target_m[3], double step_m) {
  double d[3], d2 = 0;
  for (int i = 0; i < 3; ++i) {
    d[i] = target_m[i] - sp_m[i];
    d2 += d[i] * d[i];
  }
  const double dist = std::sqrt(d2);
  if (!std::isfinite(dist)) return false;
  if (dist <= step_m) {
    for (int i = 0; i < 3; ++i) sp_m[i] = target_m[i];
    return true;
  }
  if (!(step_m > 0)) return false;
  const double k = step_m / dist;
  for (int i = 0; i < 3; ++i) sp_m[i] += k * d[i];
  return false;
}

}  // namespace autonomy

// Waypoint statistics and refinement sampling (paper section 3.4.1, eq. 7-9).
//
// Pure logic: running mean and covariance of the vision waypoints (Welford, numerically
// stable), the stopping rule, and the draw of the next vantage point from the bivariate
// normal N(mu, Sigma) with a cutoff. The RNG is a seeded counter-based generator with its own
// Box-Muller transform so the draws are the same on every standard library.
#pragma once

#include <cstdint>

#include "autonomy_params.hpp"  // RefineConfig

namespace autonomy {

// SplitMix64: tiny, seedable, identical everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : s_(seed) {}
  void seed(std::uint64_t s) { s_ = s; have_spare_ = false; }
  std::uint64_t next_u64();
  double uniform01();  // (0, 1)
  double normal();     // standard normal

 private:
  std::uint64_t s_;
  bool have_spare_ = false;
  double spare_ = 0;
};

class WaypointStats {
 public:
  void reset();
  // Adds a waypoint; returns false if it was gated out as an outlier.
  bool add(const double p_m[3], const RefineConfig& cfg);
  std::uint32_t n() const { return n_; }
  std::uint32_t rejected() const { return rejected_; }
  const double* mean() const { return mean_; }
  const double* prev_mean() const { return prev_mean_; }
  // Covariance (sample, n-1 denominator), row-major 3x3; zero for n < 2.
  double cov(int r, int c) const;
  // Stopping rule eq. 7-9 evaluated on the last two means.
  bool converged(const RefineConfig& cfg) const;

 private:
  std::uint32_t n_ = 0;
  std::uint32_t rejected_ = 0;
  double mean_[3] = {0, 0, 0};
  double prev_mean_[3] = {0, 0, 0};
  double m2_[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
};

// Scalar running mean (opening width / height).
class ScalarMean {
 public:
  void reset() { n_ = 0; mean_ = 0; }
  void add(double v) { ++n_; mean_ += (v - mean_) / n_; }
  std::uint32_t n() const { return n_; }
  double mean() const { return mean_; }

 private:
  std::uint32_t n_ = 0;
  double mean_ = 0;
};

// Draws a horizontal point from N(mean_xy, Sigma_xy + min_sigma^2 I) (spread clamped to
// max_sigma), discarding draws past the cutoff; falls back to the mean if every draw in the
// bounded budget was discarded. Returns the number of discarded draws.
std::uint32_t draw_vantage_xy(const WaypointStats& st, const RefineConfig& cfg, Rng& rng, double out_xy[2]);

// One-dimensional version along a unit direction (ingress: along the wall).
double draw_vantage_along(double variance_m2, const RefineConfig& cfg, Rng& rng, std::uint32_t* discarded);

// Moves sp_m towards target_m by at most step_m (a setpoint flown at a set speed); true when
// sp_m is then at the target. A non-finite or negative step leaves sp_m where it is.
bool step_toward(double sp_m[3], const double target_m[3], double step_m);

}  // namespace autonomy

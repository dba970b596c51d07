#pragma once
// Overlapping Allan deviation of a rate signal and the IEEE Std 952 read-offs.
//
// Model. Samples y_k (k = 0..n-1, e.g. a gyro axis in rad/s) at a uniform interval dt. With the
// integrated signal theta_j = dt * sum_{k<j} y_k and tau = m dt, the fully overlapping estimator is
//   sigma^2(tau) = 1 / (2 tau^2 (n - 2m + 1)) * sum_{j=0}^{n-2m} (theta_{j+2m} - 2 theta_{j+m} + theta_j)^2
// (IEEE Std 952-1997 annex C; Riley, NIST SP 1065, eq. 12). One tau costs O(n) given theta.
// For the noise terms of a MEMS sensor the expected deviation is
//   white noise of density N (units/sqrt(Hz)):        sigma = N / sqrt(tau)          slope -1/2
//   bias instability B (flicker floor):               sigma = B * sqrt(2 ln 2 / pi)  slope 0
//   rate random walk K (units/sqrt(s), i.e. /s^0.5):  sigma = K * sqrt(tau / 3)      slope +1/2
// so N is the -1/2 line at tau = 1 s, K the +1/2 line at tau = 3 s, and B = min sigma / 0.664.

#include <cstddef>
#include <span>
#include <vector>

namespace imubench::eval {

struct AllanPoint {
  double tau_s = 0.0;         ///< cluster time tau = m dt (s)
  double adev = 0.0;          ///< Allan deviation at tau (units of the rate signal)
  std::size_t clusters = 0;   ///< overlapping difference terms averaged, n - 2m + 1
};

/// Overlapping Allan deviation of `rate` sampled every dt_s, at cluster sizes m = 1 .. (n-1)/2
/// spaced about points_per_decade per decade of tau (distinct integers, increasing). The mean is
/// removed first (the deviation does not depend on it), which keeps the cumulative sums exact.
/// Empty for fewer than 3 samples. Requires dt_s > 0 and points_per_decade >= 1.
std::vector<AllanPoint> overlappingAllanDeviation(std::span<const double> rate, double dt_s,
                                                  int points_per_decade = 10);

/// Noise terms read off an Allan deviation curve. A term whose slope does not appear on the
/// curve (fewer than two points follow it) is NaN.
struct AllanReadOff {
  /// N: the slope -1/2 line at tau = 1 s (units/sqrt(Hz), equal to units*sqrt(s))
  double white_noise_density = 0.0;
  /// B: minimum deviation / sqrt(2 ln 2 / pi) (units)
  double bias_instability = 0.0;
  /// tau of the minimum deviation (s)
  double tau_at_min_s = 0.0;
  /// K: the slope +1/2 line at tau = 3 s (units/sqrt(s))
  double rate_random_walk = 0.0;
  /// false if the minimum is at an end of the curve: then B is only a bound, not a floor
  bool minimum_is_interior = false;
  std::size_t white_noise_points = 0;   ///< curve points in the -1/2 fit
  std::size_t random_walk_points = 0;   ///< curve points in the +1/2 fit
};

/// IEEE Std 952 read-offs. A line of slope s is fitted (slope fixed) through the points whose
/// local log-log slope is within kSlopeTolerance of s, each weighted by its equivalent degrees of
/// freedom (about clusters / m), so the well-averaged short-tau points dominate.
AllanReadOff readOffAllan(std::span<const AllanPoint> curve);

/// Half-width of the local-slope window that assigns a curve point to a -1/2 or +1/2 fit.
inline constexpr double kSlopeTolerance = 0.1;

}  // namespace imubench::eval

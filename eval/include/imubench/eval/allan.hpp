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
//
// First-order Gauss-Markov bias (std sigma, correlation time T_c; autocovariance
// R(t) = sigma^2 exp(-|t| / T_c)). With D(u) = E[(theta(t + u) - theta(t))^2] = 2 int_0^u (u - s) R(s) ds
// = 2 sigma^2 (T_c u - T_c^2 (1 - e^(-u / T_c))), the two adjacent increments A, B of length tau
// give E[(A - B)^2] = 4 D(tau) - D(2 tau), so with x = tau / T_c
//   sigma_A^2(tau) = (4 D(tau) - D(2 tau)) / (2 tau^2) = sigma^2 (2x - 3 + 4 e^-x - e^-2x) / x^2.
// Limits: x << 1, sigma_A = sigma sqrt(2 / T_c) sqrt(tau / 3) (a rate random walk of
// K = sigma sqrt(2 / T_c)); x >> 1, sigma_A = sigma sqrt(2 T_c) / sqrt(tau) (white noise of
// N = sigma sqrt(2 T_c)). In between a hump: the maximum of f(x) = (2x - 3 + 4e^-x - e^-2x) / x^2
// is at x* = 1.8926 (f'(x*) = 0, solved numerically), sigma_A,max = 0.6174 sigma. The sampled
// process (AR(1), dt << T_c, clusters of m samples) follows this to O(dt / T_c), except that at
// tau << T_c it is a sampled random walk, 1 + 1 / (2 m^2) times the variance. White noise adds
// N^2 / tau to sigma_A^2.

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
  /// Gauss-Markov sigma from the hump: sqrt(peak^2 - N^2 / tau_peak) / kGaussMarkovPeakAdevRatio
  /// (units); NaN if the curve has no interior local maximum (no hump above the white noise)
  double gauss_markov_sigma = 0.0;
  /// Gauss-Markov correlation time tau_peak / kGaussMarkovPeakTauRatio (s); NaN as above
  double gauss_markov_correlation_time_s = 0.0;
};

/// Where the Allan deviation of a Gauss-Markov process peaks, tau / T_c (x* above).
inline constexpr double kGaussMarkovPeakTauRatio = 1.8926;
/// Its peak Allan deviation relative to the process std, sqrt(f(x*)).
inline constexpr double kGaussMarkovPeakAdevRatio = 0.61736;

/// Allan deviation at cluster time tau_s of a first-order Gauss-Markov process of std sigma and
/// correlation time correlation_time_s (the closed form above). Requires both times > 0.
double gaussMarkovAllanDeviation(double sigma, double correlation_time_s, double tau_s);

/// IEEE Std 952 read-offs. A line of slope s is fitted (slope fixed) through the points whose
/// local log-log slope is within kSlopeTolerance of s, each weighted by its equivalent degrees of
/// freedom (about clusters / m), so the well-averaged short-tau points dominate. The Gauss-Markov
/// hump is the highest interior local maximum of the curve; its peak (tau, sigma_A^2 - N^2 / tau)
/// is refined by a parabola in log-log through it and its two neighbours.
AllanReadOff readOffAllan(std::span<const AllanPoint> curve);

/// Half-width of the local-slope window that assigns a curve point to a -1/2 or +1/2 fit.
inline constexpr double kSlopeTolerance = 0.1;

}  // namespace imubench::eval

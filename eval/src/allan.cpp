#include "imubench/eval/allan.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace imubench::eval {
namespace {

/// sqrt(2 ln 2 / pi): the flicker floor of the Allan deviation relative to B (IEEE Std 952).
const double kFlickerFloor = std::sqrt(2.0 * std::numbers::ln2 / std::numbers::pi);

/// Local log-log slopes come from a least-squares line over this half-width (decades of tau).
constexpr double kSlopeHalfWindowDecades = 0.25;

/// A term is read off only if at least this many curve points follow its slope.
constexpr std::size_t kMinFitPoints = 2;

/// Distinct cluster sizes 1 .. m_max, about points_per_decade per decade.
std::vector<std::size_t> clusterSizes(std::size_t m_max, int points_per_decade) {
  std::vector<std::size_t> sizes;
  for (int k = 0;; ++k) {
    const double m = std::round(std::pow(10.0, static_cast<double>(k) / points_per_decade));
    if (m > static_cast<double>(m_max)) break;
    const auto size = static_cast<std::size_t>(m);
    if (sizes.empty() || size != sizes.back()) sizes.push_back(size);
  }
  return sizes;
}

/// Slope of log10(adev) against log10(tau) by least squares over the points within
/// kSlopeHalfWindowDecades of point i (at least its two nearest neighbours).
double localSlope(std::span<const double> log_tau, std::span<const double> log_adev, std::size_t i) {
  std::size_t lo = i, hi = i;
  while (lo > 0 && log_tau[i] - log_tau[lo - 1] <= kSlopeHalfWindowDecades) --lo;
  while (hi + 1 < log_tau.size() && log_tau[hi + 1] - log_tau[i] <= kSlopeHalfWindowDecades) ++hi;
  if (hi == lo) {
    if (lo > 0) --lo;
    if (hi + 1 < log_tau.size()) ++hi;
  }
  const auto count = static_cast<double>(hi - lo + 1);
  double mean_x = 0.0, mean_y = 0.0;
  for (std::size_t k = lo; k <= hi; ++k) {
    mean_x += log_tau[k];
    mean_y += log_adev[k];
  }
  mean_x /= count;
  mean_y /= count;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = lo; k <= hi; ++k) {
    sxx += (log_tau[k] - mean_x) * (log_tau[k] - mean_x);
    sxy += (log_tau[k] - mean_x) * (log_adev[k] - mean_y);
  }
  return sxx > 0.0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

/// A line of fixed slope through the selected points: the weighted mean of
/// log10(adev) - slope * log10(tau), i.e. log10 of the line's value at tau = 1 s.
struct LineFit {
  double log_value_at_1s = std::numeric_limits<double>::quiet_NaN();
  std::size_t points = 0;
};

/// The Gauss-Markov read-off of readOffAllan (allan.hpp), given its usable points and N.
void readOffGaussMarkov(std::span<const double> log_tau, std::span<const double> log_adev, AllanReadOff& r) {
  std::size_t peak = 0;
  for (std::size_t i = 1; i + 1 < log_adev.size(); ++i) {
    const bool local_max = log_adev[i] >= log_adev[i - 1] && log_adev[i] >= log_adev[i + 1];
    if (local_max && (peak == 0 || log_adev[i] > log_adev[peak])) peak = i;
  }
  if (peak == 0) return;
  // log10 of sigma_A^2 without the white noise at the three points around the hump
  const double white2 = std::isfinite(r.white_noise_density) ? r.white_noise_density * r.white_noise_density : 0.0;
  double x[3], y[3];
  for (int k = 0; k < 3; ++k) {
    const std::size_t i = peak - 1 + static_cast<std::size_t>(k);
    const double gm2 = std::pow(10.0, 2.0 * log_adev[i]) - white2 / std::pow(10.0, log_tau[i]);
    if (!(gm2 > 0.0)) return;
    x[k] = log_tau[i];
    y[k] = std::log10(gm2);
  }
  // vertex of the parabola through the three points (Newton's divided differences)
  const double d01 = (y[1] - y[0]) / (x[1] - x[0]), d12 = (y[2] - y[1]) / (x[2] - x[1]);
  const double a = (d12 - d01) / (x[2] - x[0]);
  double x_peak = x[1], y_peak = y[1];
  if (a < 0.0) {
    x_peak = std::clamp(0.5 * (x[0] + x[1]) - d01 / (2.0 * a), x[0], x[2]);
    y_peak = y[0] + d01 * (x_peak - x[0]) + a * (x_peak - x[0]) * (x_peak - x[1]);
  }
  r.gauss_markov_sigma = std::sqrt(std::pow(10.0, y_peak)) / kGaussMarkovPeakAdevRatio;
  r.gauss_markov_correlation_time_s = std::pow(10.0, x_peak) / kGaussMarkovPeakTauRatio;
}

}  // namespace

std::vector<AllanPoint> overlappingAllanDeviation(std::span<const double> rate, double dt_s, int points_per_decade) {
  assert(dt_s > 0.0 && points_per_decade >= 1);
  const std::size_t n = rate.size();
  if (n < 3) return {};

  // integrated signal theta_j (in units of dt), mean removed so the sums stay small
  double mean = 0.0;
  for (double y : rate) mean += y;
  mean /= static_cast<double>(n);
  std::vector<double> theta(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) theta[k + 1] = theta[k] + (rate[k] - mean);

  std::vector<AllanPoint> curve;
  for (std::size_t m : clusterSizes((n - 1) / 2, points_per_decade)) {
    const std::size_t terms = n - 2 * m + 1;
    double sum = 0.0;
    for (std::size_t j = 0; j < terms; ++j) {
      const double d = theta[j + 2 * m] - 2.0 * theta[j + m] + theta[j];
      sum += d * d;
    }
    // theta is in units of dt, so tau^2 = m^2 dt^2 becomes m^2
    const double md = static_cast<double>(m);
    const double avar = sum / (2.0 * md * md * static_cast<double>(terms));
    curve.push_back({md * dt_s, std::sqrt(avar), terms});
  }
  return curve;
}

AllanReadOff readOffAllan(std::span<const AllanPoint> curve) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  AllanReadOff r{kNaN, kNaN, kNaN, kNaN, false, 0, 0, kNaN, kNaN};
  // the usable points, each weighted by its equivalent degrees of freedom, about clusters / tau
  // (the constant dt of clusters / m cancels in a weighted mean)
  std::vector<double> log_tau, log_adev, weight;
  for (const AllanPoint& p : curve) {
    if (!(p.tau_s > 0.0) || !(p.adev > 0.0) || !std::isfinite(p.adev)) continue;
    log_tau.push_back(std::log10(p.tau_s));
    log_adev.push_back(std::log10(p.adev));
    weight.push_back(static_cast<double>(p.clusters) / p.tau_s);
  }
  if (log_tau.size() < 2) return r;

  const auto min_it = std::min_element(log_adev.begin(), log_adev.end());
  const auto i_min = static_cast<std::size_t>(min_it - log_adev.begin());
  r.bias_instability = std::pow(10.0, *min_it) / kFlickerFloor;
  r.tau_at_min_s = std::pow(10.0, log_tau[i_min]);
  r.minimum_is_interior = i_min > 0 && i_min + 1 < log_tau.size();

  // -1/2 points lie before the minimum, +1/2 points after it: noise in the sparse tail cannot
  // pass for a random walk on a curve that never turns up
  auto fit = [&](double slope, std::size_t from, std::size_t to) {
    LineFit f;
    double sum_w = 0.0, sum = 0.0;
    for (std::size_t i = from; i < to; ++i) {
      if (!(std::abs(localSlope(log_tau, log_adev, i) - slope) <= kSlopeTolerance)) continue;
      sum_w += weight[i];
      sum += weight[i] * (log_adev[i] - slope * log_tau[i]);
      ++f.points;
    }
    // one point on a slope is what the noisy, sparse tail of a white-noise curve often shows
    if (f.points >= kMinFitPoints) f.log_value_at_1s = sum / sum_w;
    return f;
  };
  const LineFit white = fit(-0.5, 0, i_min + 1);
  const LineFit walk = fit(0.5, i_min, log_tau.size());
  r.white_noise_points = white.points;
  r.random_walk_points = walk.points;
  // N = sigma(1 s) on the -1/2 line; K = sigma(3 s) on the +1/2 line, sigma = K sqrt(tau / 3)
  if (white.points >= kMinFitPoints) r.white_noise_density = std::pow(10.0, white.log_value_at_1s);
  if (walk.points >= kMinFitPoints) r.rate_random_walk = std::pow(10.0, walk.log_value_at_1s) * std::sqrt(3.0);
  readOffGaussMarkov(log_tau, log_adev, r);
  return r;
}

double gaussMarkovAllanDeviation(double sigma, double correlation_time_s, double tau_s) {
  assert(correlation_time_s > 0.0 && tau_s > 0.0);
  const double x = tau_s / correlation_time_s;
  // for small x the closed form cancels to 2x / 3 - x^2 / 2 + 7 x^3 / 30 - ...: use the series there
  const double f = x < 1e-3 ? 2.0 * x / 3.0 - x * x / 2.0 + 7.0 * x * x * x / 30.0
                            : (2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x)) / (x * x);
  return sigma * std::sqrt(f);
}

}  // namespace imubench::eval

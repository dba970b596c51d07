#include "imubench/core/format.hpp"
#include "imubench/sim/sensor_timing.hpp"

#include <algorithm>
#include <cmath>

namespace imubench::sim {
namespace {

/// Tolerance (in mag periods) for a latch instant that lands on a sample time up to rounding.
constexpr double kLatchTolerance = 1e-6;

}  // namespace

std::vector<std::string> timingProblems(const TimingParams& p, double nominal_dt_s, double min_dt_s,
                                        const std::string& path) {
  std::vector<std::string> problems;
  const double sample_rate_hz = 1.0 / nominal_dt_s;
  if (p.mag_rate_hz > sample_rate_hz * (1.0 + 1e-9)) {
    problems.push_back(path + ".mag_rate_hz = " + formatExact(p.mag_rate_hz) +
                       ": must be 0 (every sample) or <= the sample rate " + formatExact(sample_rate_hz) +
                       " Hz (simulation.sample_rate_hz)");
  }
  const double max_jitter_s = kMaxJitterSigmaFraction * kMaxJitterFraction * min_dt_s;
  if (p.timestamp_jitter_s > max_jitter_s) {
    problems.push_back(path + ".timestamp_jitter_s = " + formatExact(p.timestamp_jitter_s) +
                       ": must be <= " + formatNumber("%.6g", max_jitter_s) +
                       " s (the stamps stay increasing only with errors below " +
                       formatExact(kMaxJitterFraction) + " sample intervals, here " +
                       formatNumber("%.6g", kMaxJitterFraction * min_dt_s) + " s, a 3-sigma bound)");
  }
  return problems;
}

bool MagLatch::next(double t_s) {
  if (mag_rate_hz_ == 0.0) return true;
  // the latest reading j with t_0 + j / f_m <= t_k: reading j goes to the first sample at or
  // after its instant
  const double reading = std::floor((t_s - t_first_s_) * mag_rate_hz_ + kLatchTolerance);
  const bool latch = !started_ || reading != reading_;
  reading_ = reading;
  started_ = true;
  return latch;
}

double timestampError(double sigma_s, double bound_s, Rng& rng) {
  double e = 0.0;
  do {
    e = sigma_s * rng.gaussian();
  } while (std::abs(e) > bound_s);
  return e;
}

bool keepSample(double drop_probability, Rng& rng) { return !(rng.uniform01() < drop_probability); }

}  // namespace imubench::sim

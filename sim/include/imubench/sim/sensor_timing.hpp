#pragma once
// Timing of the sensor stream: the magnetometer's own rate and latency, timestamp jitter and
// dropped samples (sensor_model.hpp applies them to the readings).
//
// Let t_k be the truth times (k = 0..n-1, spacing dt_k = t_k+1 - t_k, smallest dt_min).
//   mag rate       reading j is latched at the first sample k_j with t_k >= t_0 + j / f_m
//                  (the host polls on the gyro/accel grid) and held, the same bits, until the
//                  next; f_m = 0 latches at every sample. f_m must not exceed the sample rate.
//   mag latency    the reading latched at k_j is the field (and hard iron) at t_k_j - L, linearly
//                  interpolated between the two truth samples around it (held at t_0 before the
//                  start); L = 0 takes the sample itself, no interpolation.
//   jitter         the stamp is t_k + e_k, e_k ~ N(0, sigma_j^2) truncated to |e_k| <= 0.49 dt_min
//                  (a draw beyond is redrawn), so stamps stay strictly increasing; the readings
//                  are those of the true instant t_k. The truncation keeps the std within 1.3 %
//                  of sigma_j as long as sigma_j <= 0.49 dt_min / 3, the largest value accepted.
//   drops          sample k is absent from the output with probability p, independently per
//                  sample (one uniform draw per truth sample); kept samples keep their order.
// The sample rate is not part of SensorParams, so the rules that depend on it (f_m <= the sample
// rate, the jitter limit) are checked against the stream by measure() (timingProblems()), which
// throws std::invalid_argument naming the key; a reader that knows simulation.sample_rate_hz can
// call timingProblems() to report them before anything runs.
// Every term is off at its default (0) and draws nothing when off; jitter and drops each draw
// from their own stream, one draw (or redraw) per truth sample, so the one does not shift the
// other and the dropped samples do not shift the stamps of the kept ones.

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/core/streams.hpp"
#include "imubench/sim/rng.hpp"

namespace imubench::sim {

/// Largest |stamp error| as a fraction of the smallest sample spacing (keeps stamps increasing).
inline constexpr double kMaxJitterFraction = 0.49;
/// Largest accepted jitter std as a fraction of the truncation bound (truncation at 3 sigma).
inline constexpr double kMaxJitterSigmaFraction = 1.0 / 3.0;

struct TimingParams {
  /// magnetometer sample rate f_m (Hz), held between its samples; 0 = every sample
  double mag_rate_hz = 0.0;
  /// fixed magnetometer latency L (s): a reading shows the field of L ago; 0 = off
  double mag_latency_s = 0.0;
  /// std of the timestamp error of every sample (s); 0 = off
  double timestamp_jitter_s = 0.0;
  /// probability that a sample is absent from the stream, per sample (-); 0 = off
  double drop_probability = 0.0;

  template <class V>
  void visit(V& v) {
    v.value({"mag_rate_hz", "Hz", 1.0, Range::atLeast(0),
             "magnetometer rate, held between its samples; 0 = every sample, at most "
             "simulation.sample_rate_hz"},
            mag_rate_hz);
    v.value({"mag_latency_s", "s", 1.0, Range::atLeast(0),
             "magnetometer latency: a reading shows the field of this long ago (interpolated)"},
            mag_latency_s);
    v.value({"timestamp_jitter_s", "s", 1.0, Range::atLeast(0),
             "std of the timestamp error, truncated at 0.49 sample intervals; at most 0.163 / "
             "sample_rate_hz"},
            timestamp_jitter_s);
    v.value({"drop_probability", "-", 1.0, Range{0.0, 1.0, false, true},
             "probability that a sample is absent from the stream, per sample"},
            drop_probability);
  }
};

/// Problems of timing parameters on a stream with the given nominal and smallest sample
/// spacing (s), e.g. a magnetometer rate above the sample rate; path names the group
/// ("sensor.timing"). Empty if the timing is possible. measure() throws on any of them.
std::vector<std::string> timingProblems(const TimingParams& p, double nominal_dt_s, double min_dt_s,
                                        const std::string& path);

/// Which samples latch a new magnetometer reading, told one sample at a time: always the first;
/// every sample if mag_rate_hz is 0.
class MagLatch {
 public:
  /// t_first_s: the time of the stream's first sample (the mag's readings count from it).
  MagLatch(double t_first_s, double mag_rate_hz) : t_first_s_(t_first_s), mag_rate_hz_(mag_rate_hz) {}
  /// True if the next sample, at t_s, latches a new reading.
  bool next(double t_s);

 private:
  double t_first_s_, mag_rate_hz_;
  double reading_ = 0.0;  ///< index of the latest reading, at the previous sample
  bool started_ = false;
};

/// A member of the truth at time t_s, linearly interpolated between the samples around it and
/// held at the first/last sample of `samples` outside them. Samples: a random-access container of
/// TruthSample in time order (a whole stream, or the recent part of one that holds the sample
/// strictly before t_s).
template <class Samples>
Eigen::Vector3d interpolateSamples(const Samples& samples, Eigen::Vector3d TruthSample::*member, double t_s) {
  if (!(t_s > samples.front().t_s)) return samples.front().*member;
  if (!(t_s < samples.back().t_s)) return samples.back().*member;
  // first sample strictly after t_s; the one before it is at or before t_s
  const auto after = std::upper_bound(samples.begin(), samples.end(), t_s,
                                      [](double t, const TruthSample& s) { return t < s.t_s; });
  const TruthSample& b = *after;
  const TruthSample& a = *(after - 1);
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  return (1.0 - w) * (a.*member) + w * (b.*member);
}

/// One stamp error e ~ N(0, sigma^2) truncated to |e| <= bound_s (redraws beyond the bound).
double timestampError(double sigma_s, double bound_s, Rng& rng);

/// Whether a sample is kept when each is dropped with probability p (one draw).
bool keepSample(double drop_probability, Rng& rng);

/// The elements at the given indices, in their order.
template <class T>
std::vector<T> selectSamples(const std::vector<T>& v, const std::vector<std::size_t>& index) {
  std::vector<T> out;
  out.reserve(index.size());
  for (const std::size_t k : index) out.push_back(v[k]);
  return out;
}

}  // namespace imubench::sim

#pragma once
// The sensor model (sensor_model.hpp) applied chunk by chunk: a truth stream that is never whole in
// memory gives, chunk after chunk, the bits that measure() gives for the whole stream. Every term's
// state crosses the chunk boundaries (bias walks and Gauss-Markov states, the mag's held reading
// and latch, the recent field for its latency, the drops' fresh bits); each term draws from its own
// random stream in the same order as measure(). The memory held is bounded: besides constants, the
// samples of the last mag_latency_s and one more.
//
// One exception to bit identity, beyond any real configuration: a latency below half an ulp of
// t (t - L == t) makes measure() weigh the next sample by 0, which can only turn a -0 field
// component into +0; here the sample itself is taken.

#include <cstdint>
#include <memory>

#include "imubench/core/streams.hpp"
#include "imubench/sim/sensor_model.hpp"
#include "imubench/sim/stream_shape.hpp"

namespace imubench::sim {

/// The output of one chunk: its kept (not dropped) samples.
struct MeasuredChunk {
  ImuStream imu;      ///< as measure() gives them
  TruthStream truth;  ///< the truth samples of imu (what keptTruth() gives)
  /// only the per-sample series, for imu: gyro_bias_B, accel_bias_series_B, saturated,
  /// temperature_degC, hard_iron_V_series_uT, truth_index (indices into the whole truth stream);
  /// the constant members are left default (SensorModel::constants())
  SensorTruth series;
};

class SensorModel {
 public:
  /// Draws the run's constants. Throws std::invalid_argument exactly as measure() does on a stream
  /// of this shape: fewer than 2 samples, timing impossible for it, fewer than 2 samples surviving
  /// the drops (known here: the drops draw from their own stream).
  SensorModel(const SensorParams& params, std::uint64_t seed, const StreamShape& shape);
  ~SensorModel();
  SensorModel(SensorModel&&) noexcept;
  SensorModel& operator=(SensorModel&&) noexcept;

  /// The next chunk of the truth stream (chunks in order, shape.samples in all): out cleared, then
  /// filled with its kept samples. Throws std::invalid_argument on a chunk past shape.samples.
  void next(const TruthStream& chunk, MeasuredChunk& out);
  /// As next(chunk, out), without copying the kept truth (series.truth_index names it).
  void next(const TruthStream& chunk, ImuStream& imu, SensorTruth& series);

  /// The run's constant members of SensorTruth (turn-on biases, W, R_mis, M_g, M_a, and
  /// hard_iron_V_uT, the V of the first kept sample: set once a next() has kept a sample); the
  /// series empty.
  SensorTruth constants() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Appends the per-sample series of a chunk (MeasuredChunk::series) to those of whole (moved
/// where whole has none yet); the constant members of whole are left as they are.
void appendSeries(SensorTruth& whole, SensorTruth&& chunk);

}  // namespace imubench::sim

#pragma once
// The shape of a truth stream: what a consumer must know before its first sample (the sensor
// model's nominal dt and timing checks), so that a stream made and measured chunk by chunk gives
// the bits of the whole one.

#include <cstddef>

#include "imubench/core/streams.hpp"

namespace imubench::sim {

struct StreamShape {
  std::size_t samples = 0;
  double t_first_s = 0.0, t_last_s = 0.0;  ///< times of the first and last sample (s)
  double min_spacing_s = 0.0;              ///< smallest spacing of consecutive times (s)

  /// Nominal sample interval (s), (t_last - t_first) / (samples - 1); at least 2 samples.
  double nominalDt_s() const { return (t_last_s - t_first_s) / static_cast<double>(samples - 1); }
};

/// Throws std::invalid_argument, as measure() does, if a stream has fewer than 2 samples.
void requireTwoSamples(std::size_t samples);

/// The shape of a whole stream. Throws std::invalid_argument, as measure() does, if it has fewer
/// than 2 samples or times that are not finite and strictly increasing.
StreamShape shapeOf(const TruthStream& truth);

}  // namespace imubench::sim

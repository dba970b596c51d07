#pragma once
// The optical reference's own orientation noise, read where the device lies still (the IMU's rest
// segments): what any estimator's error against that reference contains however good it is.
//
// Per rest segment, over its rows with a reference orientation: the mean orientation (the
// normalised sum of the sign-aligned quaternions, the chordal mean) and the angle 2 acos|w| of each
// row's orientation from it (docs/metrics.md's total error). spread: the RMS of those angles over
// every rest row (uncertainty: the spread of the segments' RMS / sqrt(segments)). step: the RMS
// angle between consecutive rows / sqrt(2), the white part of the noise (a slow wander of the
// reference shows in spread, not in step). An error e_true independent of the reference's noise
// n is scored as sqrt(e_true^2 + n^2): spread is a floor under any total RMSE at rest.

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "imubench/twin/figure.hpp"
#include "imubench/twin/rest_segments.hpp"

namespace imubench::twin {

struct ReferenceNoise {
  Figure spread_rad;  ///< RMS angle from the segment's mean orientation
  Figure step_rad;    ///< RMS angle between consecutive rows / sqrt(2)
  std::size_t segments = 0;
};

/// The chordal mean of orientations: their sum, each sign-aligned to the first, normalised
/// (q and -q are the same rotation). Identity for none.
Eigen::Quaterniond chordalMean(std::span<const Eigen::Quaterniond> q);

/// Over the rows of rests where q_WM is finite; spread unknown (NaN) with no such row.
ReferenceNoise referenceNoiseAtRest(std::span<const Eigen::Quaterniond> q_WM, const std::vector<RowRange>& rests);

}  // namespace imubench::twin

#pragma once
// Attitude error inside and outside the free-acceleration phases (evaluation.md, "Under free
// acceleration"): there the accelerometer reads f = a - g, not -g, so the inclination suffers first.

#include <Eigen/Geometry>
#include <span>

#include "imubench/core/streams.hpp"
#include "imubench/eval/attitude_error.hpp"

namespace imubench::eval {

struct FreeAccelerationSplit {
  AttitudeMetrics inside;   ///< scored samples (t >= warmup_s) labelled Phase::kFreeAcceleration
  AttitudeMetrics outside;  ///< scored samples (t >= warmup_s) with any other label
};

/// q_est_WB[i] is the estimate at truth[i].t_s (the shorter stream rules). warmup_s counts from the
/// first truth sample, as in scoringMask(). inside.samples_scored == 0 when the run has no
/// free-acceleration sample after the warm-up (its figures are then NaN).
FreeAccelerationSplit splitByFreeAcceleration(const TruthStream& truth,
                                              std::span<const Eigen::Quaterniond> q_est_WB, double warmup_s);

}  // namespace imubench::eval

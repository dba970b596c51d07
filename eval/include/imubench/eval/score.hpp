#pragma once
// One call that scores an estimator's run against a simulated truth stream: attitude RMSE after
// the warm-up, and the heading deviation at stops (evaluation.md).

#include <Eigen/Geometry>
#include <span>

#include "imubench/core/streams.hpp"
#include "imubench/eval/attitude_error.hpp"
#include "imubench/eval/stop_deviation.hpp"

namespace imubench::eval {

struct EstimatorScore {
  AttitudeMetrics attitude;  ///< over the samples at or after params.warmup_s
  StopDeviation stops;       ///< stops from the truth's phase labels
};

/// q_est_WB[i] is the estimate at truth[i].t_s (the streams are sample-aligned; the shorter rules).
EstimatorScore scoreRun(const TruthStream& truth, std::span<const Eigen::Quaterniond> q_est_WB,
                        const EvalParams& params);

}  // namespace imubench::eval

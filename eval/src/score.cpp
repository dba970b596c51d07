#include "imubench/eval/score.hpp"

#include <algorithm>
#include <vector>

#include "imubench/eval/phase_split.hpp"

namespace imubench::eval {

EstimatorScore scoreRun(const TruthStream& truth, std::span<const Eigen::Quaterniond> q_est_WB,
                        const EvalParams& params) {
  const std::size_t n = std::min(truth.size(), q_est_WB.size());
  std::vector<double> t_s(n);
  std::vector<Phase> phase(n);
  for (std::size_t i = 0; i < n; ++i) {
    t_s[i] = truth[i].t_s;
    phase[i] = truth[i].phase;
  }
  const RunAttitudeScore attitude = scoreRunAttitude(truth, q_est_WB, params.warmup_s);
  EstimatorScore score;
  score.attitude = attitude.all;
  score.stops = stopDeviation(t_s, phase, attitude.heading_signed_rad, params);
  return score;
}

}  // namespace imubench::eval

#include "imubench/eval/score.hpp"

#include <algorithm>
#include <vector>

namespace imubench::eval {

EstimatorScore scoreRun(const TruthStream& truth, std::span<const Eigen::Quaterniond> q_est_WB,
                        const EvalParams& params) {
  const std::size_t n = std::min(truth.size(), q_est_WB.size());
  std::vector<double> t_s(n);
  std::vector<Phase> phase(n);
  std::vector<Eigen::Quaterniond> q_true(n);
  for (std::size_t i = 0; i < n; ++i) {
    t_s[i] = truth[i].t_s;
    phase[i] = truth[i].phase;
    q_true[i] = truth[i].q_WB;
  }
  const auto q_est = q_est_WB.first(n);
  EstimatorScore score;
  score.attitude = scoreAttitude(q_est, q_true, scoringMask(t_s, params.warmup_s));
  score.stops = stopDeviation(t_s, phase, signedHeadingErrors(q_est, q_true), params);
  return score;
}

}  // namespace imubench::eval

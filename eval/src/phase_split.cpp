#include "imubench/eval/phase_split.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace imubench::eval {

RunAttitudeScore scoreRunAttitude(const TruthStream& truth, std::span<const Eigen::Quaterniond> q_est_WB,
                                  double warmup_s) {
  const std::size_t n = std::min(truth.size(), q_est_WB.size());
  RunAttitudeScore score;
  score.heading_signed_rad.resize(n);
  AttitudeAccumulator all, inside, outside;
  for (std::size_t i = 0; i < n; ++i) {
    const ScoredSample sample = scoredSample(q_est_WB[i], truth[i].q_WB);
    score.heading_signed_rad[i] = sample.error.heading_signed_rad;
    if (!(truth[i].t_s - truth.front().t_s >= warmup_s)) continue;  // scoringMask()'s rule
    all.add(sample);
    (truth[i].phase == Phase::kFreeAcceleration ? inside : outside).add(sample);
  }
  score.all = all.result();
  score.free_accel = {inside.result(), outside.result()};
  return score;
}

std::vector<LabelledMetrics> scoreByLabel(std::span<const Eigen::Quaterniond> q_est,
                                          std::span<const Eigen::Quaterniond> q_true,
                                          std::span<const std::string> labels, std::span<const std::uint8_t> mask) {
  const std::size_t n = std::min({q_est.size(), q_true.size(), labels.size()});
  std::vector<std::string> distinct;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::find(distinct.begin(), distinct.end(), labels[i]) == distinct.end()) distinct.push_back(labels[i]);
  }
  std::vector<LabelledMetrics> out;
  std::vector<std::uint8_t> selected(n);
  for (const std::string& label : distinct) {
    for (std::size_t i = 0; i < n; ++i) {
      selected[i] = static_cast<std::uint8_t>(labels[i] == label && (mask.empty() || (i < mask.size() && mask[i] != 0)));
    }
    out.push_back({label, scoreAttitude(q_est.first(n), q_true.first(n), selected)});
  }
  return out;
}

}  // namespace imubench::eval

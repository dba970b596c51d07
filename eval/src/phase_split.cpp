#include "imubench/eval/phase_split.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace imubench::eval {

AttitudeError RunAttitudeScorer::add(double t_s, Phase phase, const Eigen::Quaterniond& q_true_WB,
                                     const Eigen::Quaterniond& q_est_WB) {
  const ScoredSample sample = scoredSample(q_est_WB, q_true_WB);
  heading_signed_rad_.push_back(sample.error.heading_signed_rad);
  if (t_s - t_first_s_ >= warmup_s_) {  // scoringMask()'s rule
    all_.add(sample);
    (phase == Phase::kFreeAcceleration ? inside_ : outside_).add(sample);
  }
  return sample.error;
}

RunAttitudeScore RunAttitudeScorer::result() {
  RunAttitudeScore score;
  score.all = all_.result();
  score.free_accel = {inside_.result(), outside_.result()};
  score.heading_signed_rad = std::move(heading_signed_rad_);
  return score;
}

RunAttitudeScore scoreRunAttitude(const TruthStream& truth, std::span<const Eigen::Quaterniond> q_est_WB,
                                  double warmup_s) {
  const std::size_t n = std::min(truth.size(), q_est_WB.size());
  RunAttitudeScorer scorer(n > 0 ? truth.front().t_s : 0.0, warmup_s, n);
  for (std::size_t i = 0; i < n; ++i) scorer.add(truth[i].t_s, truth[i].phase, truth[i].q_WB, q_est_WB[i]);
  return scorer.result();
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

#include "imubench/eval/phase_split.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace imubench::eval {

FreeAccelerationSplit splitByFreeAcceleration(const TruthStream& truth,
                                              std::span<const Eigen::Quaterniond> q_est_WB, double warmup_s) {
  const std::size_t n = std::min(truth.size(), q_est_WB.size());
  std::vector<double> t_s(n);
  std::vector<Eigen::Quaterniond> q_true(n);
  for (std::size_t i = 0; i < n; ++i) {
    t_s[i] = truth[i].t_s;
    q_true[i] = truth[i].q_WB;
  }
  std::vector<std::uint8_t> inside = scoringMask(t_s, warmup_s);
  std::vector<std::uint8_t> outside = inside;
  for (std::size_t i = 0; i < n; ++i) {
    const bool free = truth[i].phase == Phase::kFreeAcceleration;
    inside[i] = static_cast<std::uint8_t>(inside[i] != 0 && free);
    outside[i] = static_cast<std::uint8_t>(outside[i] != 0 && !free);
  }
  const auto q_est = q_est_WB.first(n);
  // an all-zero mask scores nothing; scoreAttitude scores every sample only for an empty mask
  return {scoreAttitude(q_est, q_true, inside), scoreAttitude(q_est, q_true, outside)};
}

}  // namespace imubench::eval

#include "imubench/twin/still_at_rest.hpp"

#include "imubench/twin/reference_noise.hpp"

namespace imubench::twin {

sim::RecordedPoses stillAtRest(sim::RecordedPoses poses, const std::vector<RowRange>& rests) {
  for (const RowRange& rest : rests) {
    std::vector<Eigen::Quaterniond> q;
    Eigen::Vector3d p_sum = Eigen::Vector3d::Zero();
    std::vector<std::size_t> rows;
    for (std::size_t k = rest.first; k <= rest.last && k < poses.t_s.size(); ++k) {
      if (!poses.q_WM[k].coeffs().allFinite() || !poses.p_W[k].allFinite()) continue;
      q.push_back(poses.q_WM[k].normalized());
      p_sum += poses.p_W[k];
      rows.push_back(k);
    }
    if (rows.empty()) continue;
    const Eigen::Quaterniond q_mean = chordalMean(q);
    const Eigen::Vector3d p_mean = p_sum / static_cast<double>(rows.size());
    for (const std::size_t k : rows) {
      poses.q_WM[k] = q_mean;
      poses.p_W[k] = p_mean;
    }
  }
  return poses;
}

}  // namespace imubench::twin

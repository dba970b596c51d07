#include "imubench/twin/reference_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imubench::twin {
namespace {

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return 2.0 * std::acos(std::min(1.0, std::abs((a.conjugate() * b).w())));
}

}  // namespace

Eigen::Quaterniond chordalMean(std::span<const Eigen::Quaterniond> q) {
  if (q.empty()) return Eigen::Quaterniond::Identity();
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (const auto& x : q) sum += (x.coeffs().dot(q.front().coeffs()) < 0.0 ? -1.0 : 1.0) * x.coeffs();
  Eigen::Quaterniond mean;
  mean.coeffs() = sum.normalized();
  return mean;
}

ReferenceNoise referenceNoiseAtRest(std::span<const Eigen::Quaterniond> q_WM, const std::vector<RowRange>& rests) {
  ReferenceNoise out;
  double spread_sum = 0.0, step_sum = 0.0;
  std::size_t spread_n = 0, step_n = 0;
  std::vector<double> segment_rms;
  for (const RowRange& rest : rests) {
    std::vector<Eigen::Quaterniond> q;
    for (std::size_t k = rest.first; k <= rest.last && k < q_WM.size(); ++k) {
      if (q_WM[k].coeffs().allFinite()) q.push_back(q_WM[k].normalized());
    }
    if (q.empty()) continue;
    const Eigen::Quaterniond mean = chordalMean(q);
    double segment = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      segment += std::pow(angleBetween(mean, q[i]), 2);
      if (i > 0) {
        step_sum += std::pow(angleBetween(q[i - 1], q[i]), 2);
        ++step_n;
      }
    }
    spread_sum += segment;
    spread_n += q.size();
    segment_rms.push_back(std::sqrt(segment / static_cast<double>(q.size())));
  }
  out.segments = segment_rms.size();
  if (spread_n == 0) return out;
  const double spread = std::sqrt(spread_sum / static_cast<double>(spread_n));
  double var = 0.0;
  for (double s : segment_rms) var += std::pow(s - spread, 2);
  const auto m = static_cast<double>(segment_rms.size());
  out.spread_rad = {spread, m > 1.0 ? std::sqrt(var / (m - 1.0) / m) : std::numeric_limits<double>::quiet_NaN(), spread_n};
  if (step_n > 0) out.step_rad = {std::sqrt(step_sum / static_cast<double>(step_n) / 2.0), 0.0, step_n};
  return out;
}

}  // namespace imubench::twin

#include "imubench/eval/attitude_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "imubench/core/params.hpp"
#include "imubench/estimator/quaternion.hpp"

namespace imubench::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool hasNaN(const Eigen::Quaterniond& q) { return q.coeffs().array().isNaN().any(); }

/// q_e = q_est q_true^-1 (both normalised), or nothing for an invalid estimate or a NaN truth.
std::optional<Eigen::Quaterniond> errorQuaternion(const Eigen::Quaterniond& q_est_WB,
                                                  const Eigen::Quaterniond& q_true_WB) {
  if (!isValidEstimate(q_est_WB) || hasNaN(q_true_WB)) return std::nullopt;
  return q_est_WB.normalized() * q_true_WB.normalized().conjugate();
}

}  // namespace

bool isValidEstimate(const Eigen::Quaterniond& q_est_WB) {
  // written so that NaN and infinity fail the test
  return q_est_WB.coeffs().allFinite() && std::abs(q_est_WB.norm() - 1.0) <= kUnitNormTolerance;
}

AttitudeError attitudeError(const Eigen::Quaterniond& q_est_WB, const Eigen::Quaterniond& q_true_WB) {
  const std::optional<Eigen::Quaterniond> error = errorQuaternion(q_est_WB, q_true_WB);
  if (!error) return {kNaN, kNaN, kNaN, kNaN};
  const Eigen::Quaterniond& q_e = *error;
  const double w = std::abs(q_e.w()), z = std::abs(q_e.z());
  AttitudeError e;
  e.total_rad = 2.0 * std::acos(std::min(1.0, w));
  // atan2 keeps w = 0 (a half turn) finite; |z/w| is the tangent of half the heading angle
  e.heading_rad = 2.0 * std::atan2(z, w);
  e.inclination_rad = 2.0 * std::acos(std::min(1.0, std::sqrt(w * w + z * z)));
  e.heading_signed_rad = headingRad(q_e);
  return e;
}

ScoredSample scoredSample(const Eigen::Quaterniond& q_est_WB, const Eigen::Quaterniond& q_true_WB) {
  return {attitudeError(q_est_WB, q_true_WB), hasNaN(q_true_WB), isValidEstimate(q_est_WB)};
}

void AttitudeAccumulator::add(const ScoredSample& sample) {
  if (sample.truth_nan) {
    ++m_.samples_skipped_nan;
    return;
  }
  if (!sample.estimate_valid) ++m_.samples_invalid;
  // std::max would drop a NaN estimate; this keeps it visible
  auto peak = [](double& acc, double v) { acc = (std::isnan(v) || std::isnan(acc)) ? kNaN : std::max(acc, v); };
  const AttitudeError& e = sample.error;
  sum_total_ += e.total_rad * e.total_rad;
  sum_heading_ += e.heading_rad * e.heading_rad;
  sum_inclination_ += e.inclination_rad * e.inclination_rad;
  peak(m_.total_max_deg, e.total_rad * kRadToDeg);
  peak(m_.heading_max_deg, e.heading_rad * kRadToDeg);
  peak(m_.inclination_max_deg, e.inclination_rad * kRadToDeg);
  ++m_.samples_scored;
}

AttitudeMetrics AttitudeAccumulator::result() const {
  AttitudeMetrics m = m_;
  if (m.samples_scored == 0) {
    m.total_rmse_deg = m.heading_rmse_deg = m.inclination_rmse_deg = kNaN;
    m.total_max_deg = m.heading_max_deg = m.inclination_max_deg = kNaN;
    return m;
  }
  const double count = static_cast<double>(m.samples_scored);
  m.total_rmse_deg = std::sqrt(sum_total_ / count) * kRadToDeg;
  m.heading_rmse_deg = std::sqrt(sum_heading_ / count) * kRadToDeg;
  m.inclination_rmse_deg = std::sqrt(sum_inclination_ / count) * kRadToDeg;
  return m;
}

AttitudeMetrics scoreAttitude(std::span<const Eigen::Quaterniond> q_est,
                              std::span<const Eigen::Quaterniond> q_true,
                              std::span<const std::uint8_t> mask) {
  std::size_t n = std::min(q_est.size(), q_true.size());
  if (!mask.empty()) n = std::min(n, mask.size());
  AttitudeAccumulator acc;
  for (std::size_t i = 0; i < n; ++i) {
    if (mask.empty() || mask[i] != 0) acc.add(scoredSample(q_est[i], q_true[i]));
  }
  return acc.result();
}

double headingComponentRad(const Eigen::Quaterniond& q_e) {
  if (hasNaN(q_e)) return kNaN;
  const double sign = q_e.w() < 0.0 ? -1.0 : 1.0;
  return wrapPi(2.0 * std::atan2(sign * q_e.z(), sign * q_e.w()));
}

HeadingOffsetRemoved scoreAttitudeHeadingOffsetRemoved(std::span<const Eigen::Quaterniond> q_est,
                                                       std::span<const Eigen::Quaterniond> q_true,
                                                       std::span<const std::uint8_t> mask) {
  std::size_t n = std::min(q_est.size(), q_true.size());
  if (!mask.empty()) n = std::min(n, mask.size());
  std::vector<double> psi;
  bool invalid = false;  // a zero quaternion normalises to itself: its heading would be 0, an offset that looks fine
  for (std::size_t i = 0; i < n; ++i) {
    if ((!mask.empty() && mask[i] == 0) || hasNaN(q_true[i])) continue;
    invalid = invalid || !isValidEstimate(q_est[i]);
    psi.push_back(headingComponentRad(q_est[i].normalized() * q_true[i].normalized().conjugate()));
  }
  double sin_sum = 0.0, cos_sum = 0.0;
  for (double a : psi) {
    sin_sum += std::sin(a);
    cos_sum += std::cos(a);
  }
  const double circular_mean = std::atan2(sin_sum, cos_sum);
  double residual_sum = 0.0;
  for (double a : psi) residual_sum += wrapPi(a - circular_mean);
  HeadingOffsetRemoved out;
  const double offset = psi.empty() || invalid ? kNaN : wrapPi(circular_mean + residual_sum / static_cast<double>(psi.size()));
  out.heading_offset_deg = offset * kRadToDeg;
  const Eigen::Quaterniond unshift(Eigen::AngleAxisd(-offset, Eigen::Vector3d::UnitZ()));
  std::vector<Eigen::Quaterniond> shifted(n);
  for (std::size_t i = 0; i < n; ++i) shifted[i] = unshift * q_est[i];
  out.attitude = scoreAttitude(shifted, q_true.first(n), mask.empty() ? mask : mask.first(n));
  return out;
}

InvalidEstimates countInvalidEstimates(std::span<const Eigen::Quaterniond> q_est) {
  InvalidEstimates invalid;
  for (std::size_t i = 0; i < q_est.size(); ++i) {
    if (isValidEstimate(q_est[i])) continue;
    if (invalid.samples++ == 0) invalid.first = i;
  }
  return invalid;
}

std::vector<std::uint8_t> scoringMask(std::span<const double> t_s, double warmup_s,
                                      std::span<const std::uint8_t> movement) {
  std::vector<std::uint8_t> mask(t_s.size(), 0);
  if (t_s.empty()) return mask;
  const double t_first = t_s.front();
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const bool moving = movement.empty() || (i < movement.size() && movement[i] != 0);
    mask[i] = (t_s[i] - t_first >= warmup_s && moving) ? 1 : 0;
  }
  return mask;
}

Eigen::Vector3d eulerZyxRad(const Eigen::Quaterniond& q_WB) {
  const Eigen::Quaterniond q = q_WB.normalized();
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  return {wrapPi(roll), pitch, headingRad(q)};
}

}  // namespace imubench::eval

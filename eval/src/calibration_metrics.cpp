#include "imubench/eval/calibration_metrics.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <utility>

#include "imubench/eval/stop_deviation.hpp"

namespace imubench::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;

/// Angle between two vectors by atan2(|a x b|, a . b): accurate near 0 and pi, unlike acos.
double angleRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (!a.allFinite() || !b.allFinite() || a.isZero(0.0) || b.isZero(0.0)) return kNaN;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// M / cbrt(det M); NaN when det M = 0.
Eigen::Matrix3d unitDeterminant(const Eigen::Matrix3d& M) {
  const double det = M.determinant();
  if (det == 0.0) return Eigen::Matrix3d::Constant(kNaN);
  return M / std::cbrt(det);
}

/// sphericity() of the finite vectors vector(k), k < n, read twice (for the mean, then the
/// spread) rather than held: a day of readings would hold 8 bytes a sample for each set.
template <class VectorAt>
Sphericity sphericityOf(std::size_t n, const VectorAt& vector) {
  Sphericity s;
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d h = vector(k);
    if (!h.allFinite()) continue;
    sum += h.norm();
    ++s.count;
  }
  if (s.count == 0) return s;
  s.mean_norm_uT = sum / static_cast<double>(s.count);
  double sum_sq = 0.0, max_dev = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d h = vector(k);
    if (!h.allFinite()) continue;
    const double d = h.norm() - s.mean_norm_uT;
    sum_sq += d * d;
    max_dev = std::max(max_dev, std::abs(d));
  }
  s.std_rel = std::sqrt(sum_sq / static_cast<double>(s.count)) / s.mean_norm_uT;
  s.max_rel = max_dev / s.mean_norm_uT;
  return s;
}

}  // namespace

CalibrationRows::CalibrationRows(std::span<const double> rows, std::size_t row_size,
                                 const std::array<std::size_t, 12>& columns)
    : rows_(rows), row_size_(row_size), size_(row_size == 0 ? 0 : rows.size() / row_size), columns_(columns) {}

MagCalibration CalibrationRows::operator[](std::size_t k) const {
  const double* row = rows_.data() + k * row_size_;
  MagCalibration c;
  for (Eigen::Index i = 0; i < 3; ++i) {
    const auto axis = static_cast<std::size_t>(i);
    c.V_uT(i) = row[columns_[axis]];
    for (Eigen::Index j = 0; j < 3; ++j) c.W(i, j) = row[columns_[3 + 3 * axis + static_cast<std::size_t>(j)]];
  }
  return c;
}

double fieldDirectionErrorRad(const MagCalibration& estimate, const MagCalibration& truth, const Eigen::Vector3d& h_B) {
  const Eigen::Vector3d m_uT = truth.W * h_B + truth.V_uT;
  const auto lu = estimate.W.partialPivLu();
  if (!std::isfinite(lu.determinant()) || lu.determinant() == 0.0) return kNaN;
  return angleRad(lu.solve(m_uT - estimate.V_uT), h_B);
}

double fieldDirectionErrorDeg(const MagCalibration& estimate, const MagCalibration& truth, const Eigen::Vector3d& h_B) {
  return fieldDirectionErrorRad(estimate, truth, h_B) * kRadToDeg;
}

namespace {

/// fieldDirectionErrorsDeg() of estimates held as MagCalibrations or read from rows.
template <class Estimates>
std::vector<double> directionErrorsDeg(const Estimates& estimates, std::span<const MagCalibration> truth,
                                       std::span<const Eigen::Vector3d> h_B) {
  std::size_t n = h_B.size();
  if (estimates.size() != 1) n = std::min(n, estimates.size());
  if (truth.size() != 1) n = std::min(n, truth.size());
  std::vector<double> error_deg(n);
  for (std::size_t k = 0; k < n; ++k) {
    const MagCalibration& e = estimates.size() == 1 ? estimates[0] : estimates[k];
    const MagCalibration& w = truth.size() == 1 ? truth[0] : truth[k];
    error_deg[k] = fieldDirectionErrorDeg(e, w, h_B[k]);
  }
  return error_deg;
}

}  // namespace

std::vector<double> fieldDirectionErrorsDeg(std::span<const MagCalibration> estimates, const MagCalibration& truth,
                                            std::span<const Eigen::Vector3d> h_B) {
  return fieldDirectionErrorsDeg(estimates, std::span(&truth, 1), h_B);
}

std::vector<double> fieldDirectionErrorsDeg(std::span<const MagCalibration> estimates,
                                            std::span<const MagCalibration> truth, std::span<const Eigen::Vector3d> h_B) {
  return directionErrorsDeg(estimates, truth, h_B);
}

std::vector<double> fieldDirectionErrorsDeg(const CalibrationRows& estimates, std::span<const MagCalibration> truth,
                                            std::span<const Eigen::Vector3d> h_B) {
  return directionErrorsDeg(estimates, truth, h_B);
}

double rmsOverMask(std::span<const double> values, std::span<const std::uint8_t> mask) {
  const std::size_t n = mask.empty() ? values.size() : std::min(values.size(), mask.size());
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!mask.empty() && mask[k] == 0) continue;
    sum += values[k] * values[k];
    ++count;
  }
  return count == 0 ? kNaN : std::sqrt(sum / static_cast<double>(count));
}

double hardIronErrorUt(const Eigen::Vector3d& V_hat_uT, const Eigen::Vector3d& V_uT) { return (V_hat_uT - V_uT).norm(); }

double softIronErrorScaleFree(const Eigen::Matrix3d& W_hat, const Eigen::Matrix3d& W) {
  return (unitDeterminant(W_hat) - unitDeterminant(W)).norm();
}

double softIronShapeError(const Eigen::Matrix3d& W_hat, const Eigen::Matrix3d& W) {
  return softIronErrorScaleFree(W_hat * W_hat.transpose(), W * W.transpose());
}

Sphericity sphericity(std::span<const Eigen::Vector3d> h_uT) {
  return sphericityOf(h_uT.size(), [&](std::size_t k) { return h_uT[k]; });
}

PaperConvergence paperConvergence(std::span<const Eigen::Vector3d> m_uT, const MagCalibration& final_estimate,
                                  std::span<const double> field_norm_uT, std::size_t start, std::size_t hold_samples) {
  PaperConvergence c;
  c.start = start;
  const auto lu = final_estimate.W.partialPivLu();
  const Sphericity s =
      sphericityOf(m_uT.size(), [&](std::size_t k) -> Eigen::Vector3d { return lu.solve(m_uT[k] - final_estimate.V_uT); });
  if (s.count == 0) return c;
  c.mean_norm_uT = s.mean_norm_uT;
  c.std_norm_uT = s.std_rel * s.mean_norm_uT;
  c.level_uT = c.mean_norm_uT + c.std_norm_uT;
  const auto value = [&](std::size_t k) {
    const double r = field_norm_uT[k];
    return std::isfinite(r) && r > 0.0;
  };
  // +1: above the level, -1: below, 0: on it
  const auto side = [&](std::size_t k) { return field_norm_uT[k] > c.level_uT ? 1 : (field_norm_uT[k] < c.level_uT ? -1 : 0); };
  const std::size_t n = field_norm_uT.size();
  int start_side = 0;
  for (std::size_t k = start; k < n; ++k) {
    if (!value(k)) continue;
    if (start_side == 0) {
      start_side = side(k);
      if (start_side != 0) continue;
      c.samples = static_cast<double>(k - start + 1);  // a first value on the level has reached it
      return c;
    }
    if (side(k) == start_side) continue;
    // reached at k: does the mean over the hold window stay off the starting side?
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t j = k; j < std::min(n, k + std::max<std::size_t>(hold_samples, 1)); ++j) {
      if (!value(j)) continue;
      sum += field_norm_uT[j];
      ++count;
    }
    const double mean = sum / static_cast<double>(count);
    if (start_side > 0 ? mean <= c.level_uT : mean >= c.level_uT) {
      c.samples = static_cast<double>(k - start + 1);
      return c;
    }
  }
  return c;
}

Convergence convergenceBelow(std::span<const double> t_s, std::span<const double> values, double threshold) {
  const std::size_t n = std::min(t_s.size(), values.size());
  std::size_t k = n;  // the stay below starts at k; n means it never starts
  while (k > 0 && values[k - 1] < threshold) --k;
  Convergence c;
  if (k == n) return c;
  c.samples = static_cast<double>(k);
  c.time_s = t_s[k] - t_s[0];
  return c;
}

HardIronStep hardIronStepRecovery(std::span<const double> t_s, std::span<const MagCalibration> truth,
                                  std::span<const double> direction_error_deg,
                                  std::span<const double> heading_error_signed_rad) {
  HardIronStep step;
  const std::size_t n = std::min({t_s.size(), truth.size(), direction_error_deg.size()});
  std::size_t k = 1;
  while (k < n && truth[k].V_uT == truth[k - 1].V_uT) ++k;
  if (k >= n) return step;
  step.index = k;
  step.time_s = t_s[k];
  step.step_uT = (truth[k].V_uT - truth[k - 1].V_uT).norm();
  const auto after_t = t_s.subspan(k, n - k);
  const auto after_e = direction_error_deg.subspan(k, n - k);
  step.below_2deg = convergenceBelow(after_t, after_e, 2.0);
  step.below_5deg = convergenceBelow(after_t, after_e, 5.0);
  if (heading_error_signed_rad.size() < n) return step;
  // the heading error before the step is the baseline: the deviation is what the step adds
  std::vector<double> before;
  for (std::size_t j = k; j-- > 0 && t_s[j] >= t_s[k] - 1.0;) before.push_back(heading_error_signed_rad[j]);
  const double baseline = circularMeanRad(before);
  const std::size_t end = std::isnan(step.below_2deg.samples) ? n : k + static_cast<std::size_t>(step.below_2deg.samples) + 1;
  double max_dev = 0.0;
  for (std::size_t j = k; j < std::min(end, n); ++j) {
    const double d = std::remainder(heading_error_signed_rad[j] - baseline, 2.0 * kPi);
    max_dev = std::max(max_dev, std::abs(d));
  }
  step.heading_deviation_max_deg = std::isfinite(baseline) ? max_dev * kRadToDeg : kNaN;
  return step;
}

namespace {

/// scoreCalibration() of estimates held as MagCalibrations or read from rows.
template <class Estimates>
CalibrationScore scoreCalibrationOf(std::span<const double> t_s, const Estimates& estimates,
                                    std::span<const MagCalibration> truth, std::span<const Eigen::Vector3d> h_B,
                                    std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                    const CalibrationScoring& scoring) {
  if (estimates.empty() || truth.empty()) return {};
  return scoreCalibration(t_s, directionErrorsDeg(estimates, truth, h_B), estimates.back(), truth, m_uT,
                          field_norm_uT, scoring);
}

}  // namespace

CalibrationScore scoreCalibration(std::span<const double> t_s, std::span<const MagCalibration> estimates,
                                  std::span<const MagCalibration> truth, std::span<const Eigen::Vector3d> h_B,
                                  std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                  const CalibrationScoring& scoring) {
  return scoreCalibrationOf(t_s, estimates, truth, h_B, m_uT, field_norm_uT, scoring);
}

CalibrationScore scoreCalibration(std::span<const double> t_s, const CalibrationRows& estimates,
                                  std::span<const MagCalibration> truth, std::span<const Eigen::Vector3d> h_B,
                                  std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                  const CalibrationScoring& scoring) {
  return scoreCalibrationOf(t_s, estimates, truth, h_B, m_uT, field_norm_uT, scoring);
}

CalibrationScore scoreCalibration(std::span<const double> t_s, std::vector<double> direction_error_deg,
                                  const MagCalibration& final_estimate, std::span<const MagCalibration> truth,
                                  std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                  const CalibrationScoring& scoring) {
  CalibrationScore s;
  if (truth.empty()) return s;
  const MagCalibration& final_truth = truth.back();
  const auto mask = scoring.mask;
  s.direction_error_deg = std::move(direction_error_deg);
  s.direction_error_rmse_deg = rmsOverMask(s.direction_error_deg, mask);
  s.hard_iron_error_uT = hardIronErrorUt(final_estimate.V_uT, final_truth.V_uT);
  s.soft_iron_error_scale_free = softIronErrorScaleFree(final_estimate.W, final_truth.W);
  s.soft_iron_shape_error = softIronShapeError(final_estimate.W, final_truth.W);
  // the readings over the mask, raw and through the final estimate (a masked one counts as not finite)
  const auto masked = [&mask](std::size_t k) { return !mask.empty() && (k >= mask.size() || mask[k] == 0); };
  const Eigen::Vector3d skip = Eigen::Vector3d::Constant(kNaN);
  const auto lu = final_estimate.W.partialPivLu();
  s.raw = sphericityOf(m_uT.size(), [&](std::size_t k) -> Eigen::Vector3d { return masked(k) ? skip : m_uT[k]; });
  s.calibrated = sphericityOf(m_uT.size(), [&](std::size_t k) -> Eigen::Vector3d {
    return masked(k) ? skip : Eigen::Vector3d(lu.solve(m_uT[k] - final_estimate.V_uT));
  });
  if (!field_norm_uT.empty()) {
    s.paper_convergence =
        paperConvergence(m_uT, final_estimate, field_norm_uT, scoring.calibration_start, scoring.paper_hold_samples);
  }
  s.below_1deg = convergenceBelow(t_s, s.direction_error_deg, 1.0);
  s.below_2deg = convergenceBelow(t_s, s.direction_error_deg, 2.0);
  s.below_5deg = convergenceBelow(t_s, s.direction_error_deg, 5.0);
  if (truth.size() > 1) {
    s.hard_iron_step = hardIronStepRecovery(t_s, truth, s.direction_error_deg, scoring.heading_error_signed_rad);
  }
  return s;
}

CalibrationScore scoreCalibration(std::span<const double> t_s, std::span<const MagCalibration> estimates,
                                  const MagCalibration& truth, std::span<const Eigen::Vector3d> h_B,
                                  std::span<const Eigen::Vector3d> m_uT, std::span<const double> field_norm_uT,
                                  std::span<const std::uint8_t> mask) {
  CalibrationScoring scoring;
  scoring.mask = mask;
  return scoreCalibration(t_s, estimates, std::span(&truth, 1), h_B, m_uT, field_norm_uT, scoring);
}

}  // namespace imubench::eval

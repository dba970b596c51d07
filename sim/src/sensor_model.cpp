#include "imubench/core/format.hpp"
#include "imubench/sim/sensor_model.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "imubench/sim/sensor_stream.hpp"

namespace imubench::sim {
namespace {

std::string matrixText(const Eigen::Matrix3d& m) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r) {
    s += r ? ", [" : "[";
    for (int c = 0; c < 3; ++c) s += (c ? ", " : "") + formatExact(m(r, c));
    s += "]";
  }
  return s + "]";
}

std::string element(const std::string& path, const char* key, int i) {
  return path + "." + key + "[" + std::to_string(i) + "]";
}

/// "a.b[r][c] = x: must be a finite number" for each non-finite entry; true if all are finite.
bool checkFinite(const std::string& path, const char* key, const Eigen::Matrix3d& m,
                 std::vector<std::string>& errors) {
  bool finite = true;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (std::isfinite(m(r, c))) continue;
      finite = false;
      errors.push_back(element(path, key, r) + "[" + std::to_string(c) + "] = " + formatExact(m(r, c)) +
                       ": must be a finite number");
    }
  }
  return finite;
}

/// "det = x, condition number = y" if A is not safely invertible, else empty.
std::string invertibilityProblem(const Eigen::Matrix3d& A) {
  const double det = A.determinant();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(A).singularValues();
  const double cond = sv(2) > 0.0 ? sv(0) / sv(2) : std::numeric_limits<double>::infinity();
  if (std::abs(det) >= kMinAbsDet && cond <= kMaxCondition) return {};
  return "det = " + formatNumber("%.6g", det) + ", condition number = " + formatNumber("%.6g", cond);
}

std::string invertibleLimits() {
  return "|det| >= " + formatExact(kMinAbsDet) + " and condition number <= " + formatExact(kMaxCondition);
}

/// I + M must be safely invertible, so that a calibration (I + M)^-1 y exists.
void checkScaleMisalignment(const std::string& path, const Eigen::Matrix3d& M,
                            std::vector<std::string>& errors) {
  if (!checkFinite(path, "scale_misalignment", M, errors)) return;
  const std::string problem = invertibilityProblem(Eigen::Matrix3d::Identity() + M);
  if (problem.empty()) return;
  errors.push_back(path + ".scale_misalignment = " + matrixText(M) + ": I + M has " + problem +
                   "; I + M must be invertible with " + invertibleLimits());
}

/// tau > 0 per axis (infinity allowed); NaN is rejected too.
void checkCorrelationTime(const std::string& path, const Eigen::Vector3d& tau_s,
                          std::vector<std::string>& errors) {
  for (int i = 0; i < 3; ++i) {
    if (tau_s(i) > 0.0) continue;
    errors.push_back(element(path, "bias_correlation_time_s", i) + " = " + formatExact(tau_s(i)) +
                     ": must be > 0 (s); a very large tau gives a random walk, and "
                     "bias_instability = 0 turns the term off");
  }
}

/// A range below one LSB would read nothing but clamped values: range >= lsb where both are on.
/// to_yaml converts to the unit of the keys for the message.
void checkRangeAndLsb(const std::string& path, const char* lsb_key, const char* range_key,
                      double to_yaml, const Eigen::Vector3d& lsb, const Eigen::Vector3d& range,
                      std::vector<std::string>& errors) {
  for (int i = 0; i < 3; ++i) {
    if (!(lsb(i) > 0.0) || !(range(i) > 0.0) || range(i) >= lsb(i)) continue;
    errors.push_back(element(path, range_key, i) + " = " + formatNumber("%.6g", to_yaml * range(i)) +
                     ": must be 0 (off) or >= " + lsb_key + "[" + std::to_string(i) +
                     "] = " + formatNumber("%.6g", to_yaml * lsb(i)));
  }
}

}  // namespace

void GyroParams::validate(const std::string& path, std::vector<std::string>& errors) const {
  checkCorrelationTime(path, bias_correlation_time, errors);
  checkScaleMisalignment(path, scale_misalignment, errors);
  checkRangeAndLsb(path, "lsb_dps", "range_dps", kRadToDeg, lsb, range, errors);
}

void AccelParams::validate(const std::string& path, std::vector<std::string>& errors) const {
  checkCorrelationTime(path, bias_correlation_time, errors);
  checkScaleMisalignment(path, scale_misalignment, errors);
  checkRangeAndLsb(path, "lsb_mps2", "range_mps2", 1.0, lsb, range, errors);
}

void MagParams::validate(const std::string& path, std::vector<std::string>& errors) const {
  const bool finite = checkFinite(path, "soft_iron", soft_iron, errors);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(hard_iron(i))) {
      errors.push_back(element(path, "hard_iron_uT", i) + " = " + formatExact(hard_iron(i)) +
                       ": must be a finite number");
    }
  }
  checkRangeAndLsb(path, "lsb_uT", "range_uT", 1.0, lsb, range, errors);
  if (hard_iron_step_end_time_s > 0.0 && !(hard_iron_step_end_time_s > hard_iron_step_time_s)) {
    errors.push_back(path + ".hard_iron_step_end_time_s = " + formatExact(hard_iron_step_end_time_s) +
                     ": must be > " + path + ".hard_iron_step_time_s = " + formatExact(hard_iron_step_time_s) +
                     " (s), or 0 (the step stays on)");
  }
  if (!finite) return;
  const std::string problem = invertibilityProblem(soft_iron);
  if (problem.empty()) return;
  errors.push_back(path + ".soft_iron = " + matrixText(soft_iron) + ": " + problem +
                   "; must be invertible with " + invertibleLimits());
}

ImuStream measure(const TruthStream& truth, const SensorParams& params, std::uint64_t seed,
                  SensorTruth* sensor_truth) {
  SensorModel model(params, seed, shapeOf(truth));
  ImuStream out;
  SensorTruth series;
  model.next(truth, out, series);
  if (sensor_truth) {
    *sensor_truth = model.constants();
    appendSeries(*sensor_truth, std::move(series));
  }
  return out;
}

TruthStream keptTruth(const TruthStream& truth, const SensorTruth& sensor_truth) {
  return selectSamples(truth, sensor_truth.truth_index);
}

Eigen::Vector3d distortField(const Eigen::Matrix3d& W, const Eigen::Vector3d& V,
                             const Eigen::Vector3d& h_B) {
  return W * h_B + V;
}

Eigen::Vector3d correctField(const Eigen::Matrix3d& W, const Eigen::Vector3d& V,
                             const Eigen::Vector3d& m_B) {
  return W.partialPivLu().solve(m_B - V);
}

}  // namespace imubench::sim

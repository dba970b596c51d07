#include "imubench/twin/mag_reference_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace imubench::twin {
namespace {

struct Reading {
  Eigen::Vector3d m;   ///< reading (uT)
  Eigen::Matrix3d R;   ///< R_WS
};

struct Solution {
  Eigen::Matrix3d W = Eigen::Matrix3d::Identity();
  Eigen::Vector3d V = Eigen::Vector3d::Zero();
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
};

double residualOf(const Reading& r, const Solution& s) { return (r.m - s.W * r.R.transpose() * s.e - s.V).norm(); }

double sumOfSquares(const std::vector<Reading>& readings, const Solution& s) {
  double sum = 0.0;
  for (const auto& r : readings) sum += std::pow(residualOf(r, s), 2);
  return sum;
}

Solution solve(const std::vector<Reading>& readings, int iterations) {
  Solution s;
  {  // W = I: m = R^T e + V, linear in (e, V)
    Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& r : readings) {
      Eigen::Matrix<double, 3, 6> J;
      J << r.R.transpose(), Eigen::Matrix3d::Identity();
      N += J.transpose() * J;
      b += J.transpose() * r.m;
    }
    const Eigen::Matrix<double, 6, 1> x = N.ldlt().solve(b);
    s.e = x.head<3>();
    s.V = x.tail<3>();
  }
  double previous = sumOfSquares(readings, s);
  for (int it = 0; it < iterations; ++it) {
    // (W, V) for e: each axis i, m_i = W_i . h + V_i with h = R^T e
    Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
    Eigen::Matrix<double, 4, 3> b = Eigen::Matrix<double, 4, 3>::Zero();
    for (const auto& r : readings) {
      Eigen::Vector4d h;
      h << r.R.transpose() * s.e, 1.0;
      N += h * h.transpose();
      b += h * r.m.transpose();
    }
    const Eigen::Matrix<double, 4, 3> x = N.ldlt().solve(b);
    s.W = x.topRows<3>().transpose();
    s.V = x.row(3).transpose();
    // gauge det W = 1
    const double scale = std::cbrt(s.W.determinant());
    s.W /= scale;
    s.e *= scale;
    // e for (W, V)
    Eigen::Matrix3d Ne = Eigen::Matrix3d::Zero();
    Eigen::Vector3d be = Eigen::Vector3d::Zero();
    for (const auto& r : readings) {
      const Eigen::Matrix3d A = s.W * r.R.transpose();
      Ne += A.transpose() * A;
      be += A.transpose() * (r.m - s.V);
    }
    s.e = Ne.ldlt().solve(be);
    const double now = sumOfSquares(readings, s);
    if (previous - now <= 1e-12 * previous) break;
    previous = now;
  }
  return s;
}

Solution trimmedSolve(std::vector<Reading> readings, const MagFitParams& p, std::size_t* kept) {
  Solution s = solve(readings, p.iterations);
  for (int round = 0; round < p.trim_rounds; ++round) {
    std::vector<double> res;
    for (const auto& r : readings) res.push_back(residualOf(r, s));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double limit = p.trim_factor * sorted[sorted.size() / 2];
    std::vector<Reading> inside;
    for (std::size_t i = 0; i < readings.size(); ++i) {
      if (res[i] <= limit) inside.push_back(readings[i]);
    }
    if (inside.size() == readings.size() || inside.size() < 50) break;
    readings = std::move(inside);
    s = solve(readings, p.iterations);
  }
  if (kept != nullptr) *kept = readings.size();
  return s;
}

}  // namespace

double inclinationOf(const Eigen::Vector3d& e) { return std::asin(std::clamp(-e.z() / e.norm(), -1.0, 1.0)); }
double declinationOf(const Eigen::Vector3d& e) { return std::atan2(e.x(), e.y()); }

MagReferenceFit fitMagAgainstReference(std::span<const ImuSample> imu, std::span<const Eigen::Quaterniond> q_WS,
                                       std::span<const std::uint8_t> use, const MagFitParams& params) {
  std::vector<Reading> readings;
  for (std::size_t k = 0; k < imu.size(); ++k) {
    if ((!use.empty() && use[k] == 0) || (imu[k].fresh & kMagFresh) == 0 || !imu[k].mag_B.allFinite() ||
        !q_WS[k].coeffs().allFinite()) {
      continue;
    }
    readings.push_back({imu[k].mag_B, q_WS[k].normalized().toRotationMatrix()});
  }
  if (readings.size() < 50) {
    throw std::invalid_argument("only " + std::to_string(readings.size()) +
                                " magnetometer readings with a reference: too few for the iron fit");
  }
  MagReferenceFit out;
  out.readings = readings.size();
  const Solution s = trimmedSolve(readings, params, &out.kept);
  out.soft_iron = s.W;
  out.hard_iron_uT = s.V;
  out.field_W_uT = s.e;
  // residual of the kept readings, per axis
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  std::vector<double> all;
  for (const auto& r : readings) all.push_back(residualOf(r, s));
  std::vector<double> sorted = all;
  std::sort(sorted.begin(), sorted.end());
  const double limit = params.trim_factor * sorted[sorted.size() / 2];
  for (const auto& r : readings) {
    const Eigen::Vector3d e = r.m - s.W * r.R.transpose() * s.e - s.V;
    if (e.norm() > limit) continue;
    sq += e.cwiseProduct(e);
    ++n;
  }
  for (int i = 0; i < 3; ++i) out.residual_rms_uT[i] = {std::sqrt(sq[i] / static_cast<double>(n)), 0.0, n};

  // jackknife over blocks
  const auto blocks = static_cast<std::size_t>(std::max(params.blocks, 0));
  std::vector<Solution> leave_out;
  for (std::size_t b = 0; b < blocks; ++b) {
    std::vector<Reading> rest;
    for (std::size_t i = 0; i < readings.size(); ++i) {
      if (i * blocks / readings.size() != b) rest.push_back(readings[i]);
    }
    leave_out.push_back(trimmedSolve(rest, params, nullptr));
  }
  const double factor = static_cast<double>(blocks - 1) / static_cast<double>(blocks);
  const auto jackknife = [&](auto of) {
    if (blocks < 2) return std::numeric_limits<double>::quiet_NaN();
    double mean = 0.0, var = 0.0;
    for (const auto& j : leave_out) mean += of(j);
    mean /= static_cast<double>(blocks);
    for (const auto& j : leave_out) var += std::pow(of(j) - mean, 2);
    return std::sqrt(factor * var);
  };
  for (int i = 0; i < 3; ++i) {
    out.hard_iron[i] = {s.V[i], jackknife([i](const Solution& j) { return j.V[i]; }), out.kept};
    for (int c = 0; c < 3; ++c) out.soft_iron_sigma(i, c) = jackknife([i, c](const Solution& j) { return j.W(i, c); });
  }
  out.field_norm_uT = {s.e.norm(), jackknife([](const Solution& j) { return j.e.norm(); }), out.kept};
  out.inclination_rad = {inclinationOf(s.e), jackknife([](const Solution& j) { return inclinationOf(j.e); }), out.kept};
  out.declination_rad = {declinationOf(s.e), jackknife([](const Solution& j) { return declinationOf(j.e); }), out.kept};
  return out;
}

std::vector<Eigen::Vector3d> residualField_W(std::span<const ImuSample> imu, std::span<const Eigen::Quaterniond> q_WS,
                                             const MagReferenceFit& fit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> out(imu.size(), Eigen::Vector3d::Constant(nan));
  const Eigen::Matrix3d W_inv = fit.soft_iron.inverse();
  for (std::size_t k = 0; k < imu.size(); ++k) {
    if ((imu[k].fresh & kMagFresh) == 0 || !imu[k].mag_B.allFinite() || !q_WS[k].coeffs().allFinite()) continue;
    out[k] = q_WS[k].normalized() * (W_inv * (imu[k].mag_B - fit.hard_iron_uT)) - fit.field_W_uT;
  }
  return out;
}

std::vector<Eigen::Vector3d> residualField_S(std::span<const ImuSample> imu, std::span<const Eigen::Quaterniond> q_WS,
                                             const MagReferenceFit& fit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector3d> out(imu.size(), Eigen::Vector3d::Constant(nan));
  for (std::size_t k = 0; k < imu.size(); ++k) {
    if ((imu[k].fresh & kMagFresh) == 0 || !imu[k].mag_B.allFinite() || !q_WS[k].coeffs().allFinite()) continue;
    out[k] = imu[k].mag_B - fit.soft_iron * (q_WS[k].normalized().conjugate() * fit.field_W_uT) - fit.hard_iron_uT;
  }
  return out;
}

}  // namespace imubench::twin

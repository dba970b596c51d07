#include "imubench/twin/reference_alignment.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace imubench::twin {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// The reference's motion at each compared row, at the IMU's time plus an offset.
struct Comparison {
  std::span<const ImuSample> imu;
  const sim::PoseSpline& spline;
  const std::vector<std::size_t>& rows;
  Eigen::Vector3d g_W;

  double gyroCost(double offset_s, const Eigen::Matrix3d& R_SM, const Eigen::Vector3d& bias, std::size_t from,
                  std::size_t to) const {
    double sum = 0.0;
    for (std::size_t i = from; i < to; ++i) {
      const std::size_t k = rows[i];
      sum += (imu[k].gyr_B - bias - R_SM * spline.at(imu[k].t_s + offset_s).omega_B).squaredNorm();
    }
    return sum;
  }
};

double goldenSection(const std::function<double(double)>& f, double lo, double hi) {
  constexpr double kRatio = 0.6180339887498949;
  double x1 = hi - kRatio * (hi - lo), x2 = lo + kRatio * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  while (hi - lo > 1e-6) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kRatio * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kRatio * (hi - lo);
      f2 = f(x2);
    }
  }
  return 0.5 * (lo + hi);
}

struct BlockFit {
  double offset_s = 0.0;
  Eigen::Matrix3d R_SM = Eigen::Matrix3d::Identity();
  Eigen::Vector3d lever_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
};

BlockFit fitRows(const Comparison& c, const Eigen::Vector3d& bias, std::size_t from, std::size_t to,
                 double max_offset_s) {
  BlockFit fit;
  std::vector<sim::ReferenceState> states(to - from);
  // the offset for the current rotation, then the rotation for that offset; twice, since a
  // rotation left out biases the offset (and the offset the rotation)
  for (int round = 0; round < 2; ++round) {
    // a coarse scan first (the cost has several minima a sample period apart), then golden section
    const double step = 0.002;
    double best = 0.0, best_cost = std::numeric_limits<double>::infinity();
    for (double d = -max_offset_s; d <= max_offset_s + 1e-12; d += step) {
      const double cost = c.gyroCost(d, fit.R_SM, bias, from, to);
      if (cost < best_cost) {
        best_cost = cost;
        best = d;
      }
    }
    fit.offset_s = goldenSection([&](double d) { return c.gyroCost(d, fit.R_SM, bias, from, to); },
                                 std::max(-max_offset_s, best - step), std::min(max_offset_s, best + step));
    // rotation: Procrustes of the bias-free gyro on the reference rate
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (std::size_t i = from; i < to; ++i) {
      const std::size_t k = c.rows[i];
      states[i - from] = c.spline.at(c.imu[k].t_s + fit.offset_s);
      H += (c.imu[k].gyr_B - bias) * states[i - from].omega_B.transpose();
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    fit.R_SM = svd.matrixU() * D * svd.matrixV().transpose();
  }
  // lever arm and accelerometer bias: linear least squares
  Eigen::Matrix<double, 6, 6> N = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t i = from; i < to; ++i) {
    const sim::ReferenceState& s = states[i - from];
    const Eigen::Vector3d omega_S = fit.R_SM * s.omega_B, alpha_S = fit.R_SM * s.alpha_B;
    const Eigen::Vector3d f_S = fit.R_SM * (s.q_WB.conjugate() * (s.a_W - c.g_W));
    Eigen::Matrix<double, 3, 6> J;
    J << skew(alpha_S) + skew(omega_S) * skew(omega_S), Eigen::Matrix3d::Identity();
    N += J.transpose() * J;
    rhs += J.transpose() * (c.imu[c.rows[i]].acc_B - f_S);
  }
  const Eigen::Matrix<double, 6, 1> x = N.ldlt().solve(rhs);
  fit.lever_S = x.head<3>();
  fit.accel_bias = x.tail<3>();
  return fit;
}

Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Figure withSpread(double value, const std::vector<double>& blocks, std::size_t samples) {
  double mean = 0.0, var = 0.0;
  for (double b : blocks) mean += b;
  mean /= static_cast<double>(blocks.size());
  for (double b : blocks) var += (b - mean) * (b - mean);
  const double n = static_cast<double>(blocks.size());
  return {value, std::sqrt(var / (n - 1.0) / n), samples};
}

}  // namespace

AlignedReference alignedReference(const sim::RecordedPoses& poses, const ReferenceAlignment& alignment,
                                  const AlignmentParams& params, double delay_s) {
  const sim::RecordedPoses bridged = sim::bridgeGaps(poses);
  const sim::PoseSpline spline(bridged.t_s, bridged.q_WM, bridged.p_W, params.attitude_knot_spacing_s,
                               params.position_knot_spacing_s);
  const double angle = alignment.rotation_MS.norm();
  const Eigen::Quaterniond q_MS = angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, alignment.rotation_MS / angle))
                                              : Eigen::Quaterniond::Identity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  AlignedReference out;
  out.q_WS.assign(poses.t_s.size(), Eigen::Quaterniond(nan, nan, nan, nan));
  out.p_S_W.assign(poses.t_s.size(), Eigen::Vector3d::Constant(nan));
  for (std::size_t k = 0; k < poses.t_s.size(); ++k) {
    if (!poses.q_WM[k].coeffs().allFinite() || !poses.p_W[k].allFinite()) continue;
    const sim::ReferenceState s = spline.at(poses.t_s[k] + alignment.time_offset_s.value - delay_s);
    out.q_WS[k] = s.q_WB * q_MS;
    out.p_S_W[k] = s.p_W + out.q_WS[k] * alignment.lever_arm_S_m;
  }
  return out;
}

RecordedReference referenceAsRecorded(std::span<const TruthSample> truth, const sim::RecordedAlignment& alignment) {
  const double angle = alignment.rotation.norm();
  const Eigen::Quaterniond q_MS = angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, alignment.rotation / angle))
                                              : Eigen::Quaterniond::Identity();
  RecordedReference out;
  out.q_WM.resize(truth.size());
  out.p_W.resize(truth.size());
  if (truth.empty()) return out;
  std::size_t j = 0;  // truth[j].t_s <= t < truth[j + 1].t_s; t rises with k
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const double t = std::clamp(truth[k].t_s - alignment.time_offset_s, truth.front().t_s, truth.back().t_s);
    while (j + 2 < truth.size() && truth[j + 1].t_s <= t) ++j;
    while (j > 0 && truth[j].t_s > t) --j;
    const TruthSample& a = truth[j];
    const TruthSample& b = truth[std::min(j + 1, truth.size() - 1)];
    const double u = b.t_s > a.t_s ? std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0) : 0.0;
    const Eigen::Quaterniond q_WS = a.q_WB.slerp(u, b.q_WB);
    out.q_WM[k] = q_WS * q_MS.conjugate();
    out.p_W[k] = (1.0 - u) * a.p_W + u * b.p_W - q_WS * alignment.lever_arm;
  }
  return out;
}

std::vector<std::uint8_t> comparableRows(const sim::RecordedPoses& poses, std::span<const std::uint8_t> movement,
                                         double margin_s) {
  const std::size_t n = poses.t_s.size();
  std::vector<std::uint8_t> out(n, 0);
  std::vector<double> missing_t;
  for (std::size_t k = 0; k < n; ++k) {
    if (!poses.q_WM[k].coeffs().allFinite() || !poses.p_W[k].allFinite()) missing_t.push_back(poses.t_s[k]);
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!movement.empty() && movement[k] == 0) continue;
    const double t = poses.t_s[k];
    const auto near = std::lower_bound(missing_t.begin(), missing_t.end(), t - margin_s);
    if (near != missing_t.end() && *near <= t + margin_s) continue;
    out[k] = 1;
  }
  return out;
}

ReferenceAlignment alignReference(std::span<const ImuSample> imu, const sim::RecordedPoses& poses,
                                  std::span<const std::uint8_t> movement, const Eigen::Vector3d& gyro_bias_radps,
                                  const AlignmentParams& params) {
  const std::vector<std::uint8_t> mask = comparableRows(poses, movement, params.gap_margin_s);
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < mask.size(); ++k) {
    if (mask[k] != 0 && imu[k].gyr_B.allFinite() && imu[k].acc_B.allFinite()) rows.push_back(k);
  }
  const auto blocks = static_cast<std::size_t>(params.blocks);
  if (rows.size() < 100 * blocks) {
    throw std::invalid_argument("only " + std::to_string(rows.size()) +
                                " rows of movement with a reference: too few to align the reference to the IMU");
  }
  const sim::RecordedPoses bridged = sim::bridgeGaps(poses);
  const sim::PoseSpline spline(bridged.t_s, bridged.q_WM, bridged.p_W, params.attitude_knot_spacing_s,
                               params.position_knot_spacing_s);
  const Comparison comparison{imu, spline, rows, Eigen::Vector3d(0.0, 0.0, -9.81)};

  const BlockFit all = fitRows(comparison, gyro_bias_radps, 0, rows.size(), params.max_time_offset_s);
  std::vector<double> offsets, angles;
  std::array<std::vector<double>, 3> lever, bias;
  for (std::size_t b = 0; b < blocks; ++b) {
    const BlockFit f = fitRows(comparison, gyro_bias_radps, b * rows.size() / blocks, (b + 1) * rows.size() / blocks,
                               params.max_time_offset_s);
    offsets.push_back(f.offset_s);
    angles.push_back(Eigen::AngleAxisd(f.R_SM).angle());
    for (int i = 0; i < 3; ++i) {
      lever[i].push_back(f.lever_S[i]);
      bias[i].push_back(f.accel_bias[i]);
    }
  }
  ReferenceAlignment out;
  out.rows = rows.size();
  out.gyro_bias_radps = gyro_bias_radps;
  out.time_offset_s = withSpread(all.offset_s, offsets, rows.size());
  // the rotation of the motion: from marker axes to sensor axes, R_MS = R_SM^T
  out.rotation_MS = rotationVector(all.R_SM.transpose());
  out.rotation_angle_rad = withSpread(out.rotation_MS.norm(), angles, rows.size());
  out.lever_arm_S_m = all.lever_S;
  for (int i = 0; i < 3; ++i) {
    out.lever_arm_m[i] = withSpread(all.lever_S[i], lever[i], rows.size());
    out.accel_bias_mps2[i] = withSpread(all.accel_bias[i], bias[i], rows.size());
  }
  return out;
}

}  // namespace imubench::twin

#include "imubench/estimator/mag_ekf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "imubench/estimator/quaternion.hpp"

namespace imubench {

namespace {

using Vector15 = MagEkf::Vector15;
using Matrix15 = MagEkf::Matrix15;

Eigen::Map<const Eigen::Matrix3d> softIronOf(const Vector15& x) { return Eigen::Map<const Eigen::Matrix3d>(x.data() + 6); }
Eigen::Map<Eigen::Matrix3d> softIronOf(Vector15& x) { return Eigen::Map<Eigen::Matrix3d>(x.data() + 6); }

bool usableCovariance(const Matrix15& P) { return P.allFinite() && (P.diagonal().array() >= 0.0).all(); }

}  // namespace

void MagEkfParams::validate(const std::string& path, std::vector<std::string>& errors) const {
  const double det = initial_soft_iron.determinant();
  if (!initial_soft_iron.allFinite() || !(std::abs(det) > 1e-6)) {
    errors.push_back(path + ".initial_soft_iron: must be invertible (|det| > 1e-6), got det = " +
                     std::to_string(det));
  }
}

MagEkf::MagEkf(const MagEkfParams& params) : params_(params) {
  coeffs_.measurement_variance = params_.measurement_sigma_uT * params_.measurement_sigma_uT;
  coeffs_.initial_variance << Eigen::Vector3d::Constant(params_.sigma_h0_uT * params_.sigma_h0_uT),
      Eigen::Vector3d::Constant(params_.sigma_V0_uT * params_.sigma_V0_uT),
      Eigen::Matrix<double, 9, 1>::Constant(params_.sigma_W0 * params_.sigma_W0);
  coeffs_.initial_soft_iron_inverse = params_.initial_soft_iron.inverse();
  reset();
}

void MagEkf::reset() {
  state_ = State{};
  diagnostics_ = Diagnostics{};
}

void MagEkf::resetCovariance() { state_.P = coeffs_.initial_variance.asDiagonal(); }

void MagEkf::initialize(const Eigen::Vector3d& m_B) {
  State& s = state_;
  s.x.head<3>() = coeffs_.initial_soft_iron_inverse * (m_B - params_.initial_hard_iron);
  s.x.segment<3>(3) = params_.initial_hard_iron;
  softIronOf(s.x) = params_.initial_soft_iron;
  resetCovariance();
  applyGauge();  // W0 and h0 as given may not satisfy the gauge (e.g. |h0| != M_ref)
  s.initialized = true;
}

Eigen::Matrix3d MagEkf::softIron() const { return softIronOf(state_.x); }

Eigen::Vector3d MagEkf::correct(const Eigen::Vector3d& m_B) const {
  return softIronOf(state_.x).partialPivLu().solve(m_B - state_.x.segment<3>(3));
}

double MagEkf::observability() const {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(state_.information, Eigen::EigenvaluesOnly);
  // an eigenvalue of a PSD matrix: round-off below 0 means 0
  return std::max(0.0, eig.eigenvalues()(0));
}

Eigen::Vector3d MagEkf::measurementModel(const Vector15& x) {
  return softIronOf(x) * x.head<3>() + x.segment<3>(3);
}

MagEkf::Matrix3x15 MagEkf::measurementJacobian(const Vector15& x) {
  Matrix3x15 H;
  H.leftCols<3>() = softIronOf(x);
  H.middleCols<3>(3).setIdentity();
  for (int j = 0; j < 3; ++j) H.middleCols<3>(6 + 3 * j) = x(j) * Eigen::Matrix3d::Identity();
  return H;
}

Eigen::Matrix3d MagEkf::fieldTransition(const Eigen::Vector3d& omega_B, double dt_s, MagEkfParams::Transition t) {
  // dh_B/dt = -omega_B x h_B: the field seen in the body turns opposite to the body
  const Eigen::Vector3d phi = -omega_B * dt_s;
  return t == MagEkfParams::Transition::kExact ? rotationFromVector(phi)
                                               : Eigen::Matrix3d(Eigen::Matrix3d::Identity() + skew(phi));
}

MagEkf::Matrix15 MagEkf::transitionJacobian(const Eigen::Vector3d& omega_B, double dt_s,
                                            MagEkfParams::Transition t) {
  Matrix15 F = Matrix15::Identity();
  F.topLeftCorner<3, 3>() = fieldTransition(omega_B, dt_s, t);
  return F;
}

void MagEkf::predict(const Eigen::Vector3d& omega_B, double dt_s) {
  diagnostics_.flags = Flags{};
  State& s = state_;
  if (!s.initialized) return;
  const Eigen::Matrix3d phi = fieldTransition(omega_B, dt_s, params_.transition);

  // F = blockdiag(Phi, I): only the h rows and columns of P change
  s.x.head<3>() = (phi * s.x.head<3>()).eval();
  s.P.topRows<3>() = (phi * s.P.topRows<3>()).eval();
  s.P.leftCols<3>() = (s.P.leftCols<3>() * phi.transpose()).eval();

  const Eigen::Matrix3d h_cross = skew(s.x.head<3>());
  const double gyro_var_rate = params_.gyro_noise_density * params_.gyro_noise_density;
  s.P.topLeftCorner<3, 3>() += dt_s * gyro_var_rate * h_cross * h_cross.transpose() +
                               params_.field_random_walk * dt_s * Eigen::Matrix3d::Identity();
  s.P.diagonal().segment<3>(3).array() += params_.hard_iron_random_walk * dt_s;
  s.P.diagonal().tail<9>().array() += params_.soft_iron_random_walk * dt_s;

  if (!usableCovariance(s.P)) {
    resetCovariance();
    diagnostics_.flags.covariance_reset = true;
    ++diagnostics_.covariance_resets;
  }
}

bool MagEkf::seedHardIronFromSphereFit(const Eigen::Vector3d& m_B) {
  State& s = state_;
  // |m|^2 = 2 m^T c + k, k = r^2 - |c|^2: linear in (c, k)
  const Eigen::Vector4d a(2.0 * m_B.x(), 2.0 * m_B.y(), 2.0 * m_B.z(), 1.0);
  s.fit_normal += a * a.transpose();
  s.fit_rhs += a * m_B.squaredNorm();

  // spread of the samples so far: covariance of m from the same sums
  const double n = s.fit_normal(3, 3);
  const Eigen::Vector3d mean = s.fit_normal.topRightCorner<3, 1>() / (2.0 * n);
  const Eigen::Matrix3d scatter = s.fit_normal.topLeftCorner<3, 3>() / (4.0 * n) - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter, Eigen::EigenvaluesOnly);
  const double min_spread = params_.sphere_fit_min_spread_uT;
  if (!(eig.eigenvalues()(0) >= min_spread * min_spread)) return false;

  const Eigen::Vector4d solution = s.fit_normal.ldlt().solve(s.fit_rhs);
  if (!solution.allFinite()) return false;
  s.hard_iron_seeded = true;
  diagnostics_.flags.hard_iron_seeded = true;
  // restart from the fitted centre, as initialize() does from the given V0
  const Eigen::Vector3d centre = solution.head<3>();
  s.x.head<3>() = coeffs_.initial_soft_iron_inverse * (m_B - centre);
  s.x.segment<3>(3) = centre;
  softIronOf(s.x) = params_.initial_soft_iron;
  resetCovariance();
  return true;
}

void MagEkf::update(const Eigen::Vector3d& m_B) {
  State& s = state_;
  if (!s.initialized) {
    initialize(m_B);
    return;
  }
  if (params_.hard_iron_init == MagEkfParams::HardIronInit::kSphereFit && !s.hard_iron_seeded &&
      seedHardIronFromSphereFit(m_B)) {
    return;
  }

  const Vector15 x_prior = s.x;
  const Eigen::Matrix3d R = coeffs_.measurement_variance * Eigen::Matrix3d::Identity();
  Vector15 x_iter = x_prior;
  Matrix3x15 H;
  Eigen::Matrix<double, 15, 3> K;
  for (int it = 0; it < params_.iterations; ++it) {
    H = measurementJacobian(x_iter);
    const Eigen::Matrix3d S = H * s.P * H.transpose() + R;
    const Eigen::LLT<Eigen::Matrix3d> llt(S);
    if (llt.info() != Eigen::Success) {
      diagnostics_.flags.update_rejected = true;
      ++diagnostics_.rejected_updates;
      return;
    }
    // K = P H^T S^-1, computed as (S^-1 H P)^T since P and S are symmetric
    K = llt.solve(H * s.P).transpose();
    const Eigen::Vector3d residual = m_B - measurementModel(x_iter);
    if (it == 0) {
      diagnostics_.innovation_uT = residual;
      diagnostics_.nis = residual.dot(llt.solve(residual));
    }
    // iterated EKF: relinearised about x_iter, the step is still taken from the prior
    x_iter = x_prior + K * (residual - H * (x_prior - x_iter));
  }

  // Joseph form: P = (I - K H) P (I - K H)^T + K R K^T, symmetric and PSD in floating point
  const Matrix15 A = Matrix15::Identity() - K * H;
  Matrix15 P = A * s.P * A.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  if (!x_iter.allFinite() || !usableCovariance(P)) {
    diagnostics_.flags.update_rejected = true;
    ++diagnostics_.rejected_updates;
    return;
  }
  s.x = x_iter;
  s.P = P;
  applyGauge();
  checkSoftIron();
  ++diagnostics_.updates;

  const double h_norm = s.x.head<3>().norm();
  if (h_norm > 0.0) {
    Eigen::Vector4d a;
    a << 1.0, s.x.head<3>() / h_norm;
    s.information += a * a.transpose();
  }
}

void MagEkf::applyGauge() {
  State& s = state_;
  if (params_.gauge == MagEkfParams::Gauge::kNone) return;
  const Eigen::Vector3d h = s.x.head<3>();
  const Eigen::Matrix3d W = softIronOf(s.x);
  const Eigen::Matrix<double, 9, 1> w = s.x.tail<9>();

  // x' = (s h, V, w / s); J = dx'/dx, which annihilates the gauge direction (h, 0, -w)
  Matrix15 J = Matrix15::Identity();
  double scale = 1.0;
  if (params_.gauge == MagEkfParams::Gauge::kDetW) {
    const double det = W.determinant();
    if (!(std::abs(det) > 1e-12)) return;  // left to checkSoftIron()
    scale = std::cbrt(det);
    // d s / d vec(W) = (s / 3) vec(W^-T)^T
    const Eigen::Matrix3d W_inv_T = W.inverse().transpose();
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> nu(W_inv_T.data());
    J.topLeftCorner<3, 3>() = scale * Eigen::Matrix3d::Identity();
    J.topRightCorner<3, 9>() = (scale / 3.0) * h * nu.transpose();
    J.bottomRightCorner<9, 9>() =
        (Eigen::Matrix<double, 9, 9>::Identity() - (1.0 / 3.0) * w * nu.transpose()) / scale;
  } else {
    const double h_norm = h.norm();
    if (!(h_norm > 1e-9)) return;
    scale = params_.reference_field_uT / h_norm;
    J.topLeftCorner<3, 3>() = scale * (Eigen::Matrix3d::Identity() - h * h.transpose() / (h_norm * h_norm));
    J.bottomLeftCorner<9, 3>() = w * h.transpose() / (h_norm * params_.reference_field_uT);
    J.bottomRightCorner<9, 9>() = Eigen::Matrix<double, 9, 9>::Identity() / scale;
  }
  s.x.head<3>() = scale * h;
  s.x.tail<9>() = w / scale;
  if (params_.gauge_covariance == MagEkfParams::GaugeCovariance::kTransform) {
    s.P = (J * s.P * J.transpose()).eval();
    s.P = 0.5 * (s.P + s.P.transpose()).eval();
  }
}

void MagEkf::checkSoftIron() {
  State& s = state_;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(softIronOf(s.x));
  const Eigen::Vector3d sv = svd.singularValues();
  if (sv(2) >= params_.singular_inverse_condition * sv(0) && std::isfinite(sv(0))) return;
  // recover: restart W from W0 with its prior uncertainty, uncorrelated with the rest
  diagnostics_.flags.soft_iron_near_singular = true;
  diagnostics_.flags.covariance_reset = true;
  ++diagnostics_.covariance_resets;
  const double scale = params_.gauge == MagEkfParams::Gauge::kDetW ? 1.0 / std::cbrt(params_.initial_soft_iron.determinant()) : 1.0;
  softIronOf(s.x) = scale * params_.initial_soft_iron;
  s.P.bottomRows<9>().setZero();
  s.P.rightCols<9>().setZero();
  s.P.bottomRightCorner<9, 9>() = coeffs_.initial_variance.tail<9>().asDiagonal();
}

}  // namespace imubench

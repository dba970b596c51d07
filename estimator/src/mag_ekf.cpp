#include "imubench/estimator/mag_ekf.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <utility>

#include "imubench/estimator/quaternion.hpp"
#include "imubench/estimator/smallest_eigenvalue.hpp"

namespace imubench {

namespace {

using Vector15 = MagEkf::Vector15;
using Matrix15 = MagEkf::Matrix15;
using Matrix15x3 = Eigen::Matrix<double, 15, 3>;

Eigen::Map<const Eigen::Matrix3d> softIronOf(const Vector15& x) { return Eigen::Map<const Eigen::Matrix3d>(x.data() + 6); }
Eigen::Map<Eigen::Matrix3d> softIronOf(Vector15& x) { return Eigen::Map<Eigen::Matrix3d>(x.data() + 6); }

/// H d for H = dz/dx at x, without forming H: W d_h + d_V + sum_j h_j d_wj.
Eigen::Vector3d jacobianTimes(const Vector15& x, const Vector15& d) {
  return softIronOf(x) * d.head<3>() + d.segment<3>(3) + x(0) * d.segment<3>(6) + x(1) * d.segment<3>(9) +
         x(2) * d.segment<3>(12);
}

/// True if every entry is finite: v - v is 0 for a finite entry and NaN for inf and NaN, and a
/// sum (vectorised, no branch) of zeros is 0, of anything with a NaN NaN.
template <class Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& v) {
  return (v.array() - v.array()).sum() == 0.0;
}

/// C = P H^T at x (H = [W, I3, h^T (x) I3]): column k is P_h W(k, :)^T + P_Vk + sum_j h_j P_wjk.
void covarianceTimesJacobianT(const Matrix15& P, const Vector15& x, Matrix15x3& C) {
  for (int k = 0; k < 3; ++k) {
    C.col(k) = P.col(0) * x(6 + k) + P.col(1) * x(9 + k) + P.col(2) * x(12 + k) + P.col(3 + k) +
               x(0) * P.col(6 + k) + x(1) * P.col(9 + k) + x(2) * P.col(12 + k);
  }
}

/// Lower Cholesky factor of a 3x3 symmetric S; false unless S is positive definite.
bool cholesky3(const Eigen::Matrix3d& S, Eigen::Matrix3d& L) {
  L.setZero();
  if (!(S(0, 0) > 0.0)) return false;
  L(0, 0) = std::sqrt(S(0, 0));
  L(1, 0) = S(1, 0) / L(0, 0);
  L(2, 0) = S(2, 0) / L(0, 0);
  const double d1 = S(1, 1) - L(1, 0) * L(1, 0);
  if (!(d1 > 0.0)) return false;
  L(1, 1) = std::sqrt(d1);
  L(2, 1) = (S(2, 1) - L(2, 0) * L(1, 0)) / L(1, 1);
  const double d2 = S(2, 2) - L(2, 0) * L(2, 0) - L(2, 1) * L(2, 1);
  if (!(d2 > 0.0)) return false;
  L(2, 2) = std::sqrt(d2);
  return true;
}

/// y = L^-1 r for the lower triangular L of cholesky3().
Eigen::Vector3d forwardSolve(const Eigen::Matrix3d& L, const Eigen::Vector3d& r) {
  Eigen::Vector3d y;
  y(0) = r(0) / L(0, 0);
  y(1) = (r(1) - L(1, 0) * y(0)) / L(1, 1);
  y(2) = (r(2) - L(2, 0) * y(0) - L(2, 1) * y(1)) / L(2, 2);
  return y;
}

/// Column j of P -= G G^T from row j & ~1 down (fixed sizes: Eigen unrolls and vectorises them),
/// then its rows above j copied from row j, whose columns are done by then.
template <int j>
void subtractOuterProductColumn(const Matrix15x3& G, Matrix15& P) {
  constexpr int row = j & ~1, n = 15 - row;
  P.col(j).segment<n>(row) -= G.col(0).segment<n>(row) * G(j, 0) + G.col(1).segment<n>(row) * G(j, 1) +
                              G.col(2).segment<n>(row) * G(j, 2);
  if constexpr (j > 0) P.col(j).head<j>() = P.row(j).head<j>().transpose();
}

/// P -= G G^T on the lower triangle, mirrored onto the upper one column by column (a fixed-size
/// copy, which costs half of a triangular assignment from P^T): P stays exactly symmetric.
/// noinline: inlined into update() the unrolled columns compile to some 900 instructions more.
template <std::size_t... J>
[[gnu::noinline]] void subtractOuterProduct(const Matrix15x3& G, Matrix15& P, std::index_sequence<J...>) {
  (subtractOuterProductColumn<static_cast<int>(J)>(G, P), ...);
}

}  // namespace

void MagEkfParams::validate(const std::string& path, std::vector<std::string>& errors) const {
  const double det = initial_soft_iron.determinant();
  if (!initial_soft_iron.allFinite() || !(std::abs(det) > 1e-6)) {
    errors.push_back(path + ".initial_soft_iron: must be invertible (|det| > 1e-6), got det = " +
                     std::to_string(det));
  }
}

MagEkf::MagEkf(const MagEkfParams& params) : params_(params) {
  coeffs_.initial_variance << Eigen::Vector3d::Constant(params_.sigma_h0_uT * params_.sigma_h0_uT),
      Eigen::Vector3d::Constant(params_.sigma_V0_uT * params_.sigma_V0_uT),
      Eigen::Matrix<double, 9, 1>::Constant(params_.sigma_W0 * params_.sigma_W0);
  coeffs_.initial_soft_iron_inverse = params_.initial_soft_iron.inverse();
  reset();
}

void MagEkf::reset() {
  state_ = State{};
  diagnostics_ = Diagnostics{};
  refreshSoftIronInverse();
}

void MagEkf::resetCovariance() { state_.P = coeffs_.initial_variance.asDiagonal(); }

void MagEkf::initialize(const Eigen::Vector3d& m_B) {
  State& s = state_;
  s.x.head<3>() = coeffs_.initial_soft_iron_inverse * (m_B - params_.initial_hard_iron);
  s.x.segment<3>(3) = params_.initial_hard_iron;
  softIronOf(s.x) = params_.initial_soft_iron;
  resetCovariance();
  applyGauge();  // W0 and h0 as given may not satisfy the gauge (e.g. |h0| != M_ref)
  refreshSoftIronInverse();
  s.initialized = true;
}

Eigen::Matrix3d MagEkf::softIron() const { return softIronOf(state_.x); }

Eigen::Vector3d MagEkf::correct(const Eigen::Vector3d& m_B) const {
  return soft_iron_inverse_ * (m_B - state_.x.segment<3>(3));
}

Eigen::Matrix3d MagEkf::correctedCovariance(const Eigen::Vector3d& m_B) const {
  // c = W^-1 (m - V): dc = -W^-1 (dV + dW c), and dW c = (c^T (x) I3) dvec(W)
  const Eigen::Vector3d c = correct(m_B);
  Eigen::Matrix<double, 3, 12> J;
  J.leftCols<3>() = -soft_iron_inverse_;
  for (int j = 0; j < 3; ++j) J.middleCols<3>(3 + 3 * j) = -c(j) * soft_iron_inverse_;
  const Eigen::Matrix3d cov = J * state_.P.bottomRightCorner<12, 12>() * J.transpose();
  return 0.5 * (cov + cov.transpose());
}

void MagEkf::setState(const State& state) {
  state_ = state;
  refreshSoftIronInverse();
}

void MagEkf::refreshSoftIronInverse() { soft_iron_inverse_ = softIronOf(state_.x).inverse(); }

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
  s.rotation_since_update_rad += omega_B.norm() * dt_s;

  // F = blockdiag(Phi, I): P_rh <- P_rh Phi^T, P_hr = P_rh^T, P_hh <- Phi P_hh Phi^T; the rest is
  // unchanged. On the columns of h, which are contiguous: P_(:,h) Phi^T.
  s.x.head<3>() = (phi * s.x.head<3>()).eval();
  const Eigen::Matrix<double, 15, 3> cols = s.P.leftCols<3>().lazyProduct(phi.transpose());
  s.P.bottomLeftCorner<12, 3>() = cols.bottomRows<12>();
  s.P.topRightCorner<3, 12>() = cols.bottomRows<12>().transpose();

  // Q_h = dt density^2 [h]x [h]x^T + q_h dt I, with [h]x [h]x^T = |h|^2 I - h h^T
  const Eigen::Vector3d h = s.x.head<3>();
  const double q_gyro = dt_s * (params_.gyro_noise_density * params_.gyro_noise_density);
  Eigen::Matrix3d P_hh = phi.lazyProduct(cols.topRows<3>()) - q_gyro * h * h.transpose();
  P_hh.diagonal().array() += q_gyro * h.squaredNorm() + params_.field_random_walk * dt_s;
  // the products above round differently on either side of the diagonal: keep P_hh symmetric
  s.P.topLeftCorner<3, 3>() = 0.5 * (P_hh + P_hh.transpose());
  s.P.diagonal().segment<3>(3).array() += params_.hard_iron_random_walk * dt_s;
  s.P.diagonal().tail<9>().array() += params_.soft_iron_random_walk * dt_s;

  // only the h rows and columns and the diagonal changed; the rest was checked when update() wrote it
  if (!allFinite(cols) || !allFinite(P_hh) || !allFinite(s.P.diagonal()) || (s.P.diagonal().array() < 0.0).any()) {
    resetCovariance();
    diagnostics_.flags.covariance_reset = true;
    ++diagnostics_.covariance_resets;
  }
}

void MagEkf::forgetField() {
  State& s = state_;
  if (!s.initialized) return;
  s.P.topRows<3>().setZero();
  s.P.leftCols<3>().setZero();
  s.P.topLeftCorner<3, 3>() = coeffs_.initial_variance.head<3>().asDiagonal();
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
  refreshSoftIronInverse();
  return true;
}

void MagEkf::update(const Eigen::Vector3d& m_B) { update(m_B, params_.measurement_sigma_uT * params_.measurement_sigma_uT); }

void MagEkf::inflateHardIron(double sigma_uT) {
  State& s = state_;
  if (!s.initialized) return;
  const double var = sigma_uT * sigma_uT;
  for (int i = 3; i < 6; ++i) {
    const double keep = s.P(i, i);
    s.P.row(i).setZero();
    s.P.col(i).setZero();
    s.P(i, i) = std::max(keep, var);
  }
}

double MagEkf::hardIronSigma_uT() const {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(state_.P.block<3, 3>(3, 3), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(eig.eigenvalues()(2), 0.0));
}

void MagEkf::update(const Eigen::Vector3d& m_B, double measurement_variance_uT2) {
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
  Vector15 x_iter = x_prior;
  Matrix15x3 G;  // C L^-T, with C = P H^T and S = H C + R = L L^T
  int it = 0;
  do {  // iterations >= 1 (validated)
    // C = P H^T = P_h W^T + P_V + sum_j h_j P_wj (H = [W, I3, h^T (x) I3])
    const Eigen::Matrix3d W = softIronOf(x_iter);
    Matrix15x3 C;
    covarianceTimesJacobianT(s.P, x_iter, C);
    Eigen::Matrix3d S = W.lazyProduct(C.topRows<3>()) + C.middleRows<3>(3) + x_iter(0) * C.middleRows<3>(6) +
                        x_iter(1) * C.middleRows<3>(9) + x_iter(2) * C.middleRows<3>(12);
    S.diagonal().array() += measurement_variance_uT2;
    Eigen::Matrix3d L;
    if (!cholesky3(S, L)) {
      diagnostics_.flags.update_rejected = true;
      ++diagnostics_.rejected_updates;
      return;
    }
    // G = C L^-T, column by column
    G.col(0) = C.col(0) / L(0, 0);
    G.col(1) = (C.col(1) - L(1, 0) * G.col(0)) / L(1, 1);
    G.col(2) = (C.col(2) - L(2, 0) * G.col(0) - L(2, 1) * G.col(1)) / L(2, 2);

    const Eigen::Vector3d residual = m_B - measurementModel(x_iter);
    if (it == 0) {
      diagnostics_.innovation_uT = residual;
      diagnostics_.nis = forwardSolve(L, residual).squaredNorm();
    }
    // K r = G L^-1 r. Iterated EKF: relinearised about x_iter, the step is still taken from the prior
    const Eigen::Vector3d r = it == 0 ? residual : Eigen::Vector3d(residual - jacobianTimes(x_iter, x_prior - x_iter));
    x_iter = x_prior + G * forwardSolve(L, r);
  } while (++it < params_.iterations);

  // P+ = P - K S K^T = P - G G^T. Finite G and a finite, non-negative diagonal bound every entry
  // (|(G G^T)_ij| <= max((G G^T)_ii, (G G^T)_jj)), so these checks cover the whole of P+.
  // (A non-finite G makes its row's diagonal entry non-finite.)
  const Vector15 diagonal = s.P.diagonal() - G.cwiseAbs2().rowwise().sum();
  const bool usable = allFinite(x_iter) && allFinite(diagonal) && (diagonal.array() >= 0.0).all();
  if (!usable) {
    diagnostics_.flags.update_rejected = true;
    ++diagnostics_.rejected_updates;
    return;
  }
  s.x = x_iter;
  subtractOuterProduct(G, s.P, std::make_index_sequence<15>{});
  applyGauge();
  checkSoftIron();
  ++diagnostics_.updates;

  const double h_norm = s.x.head<3>().norm();
  if (h_norm > 0.0) {
    Eigen::Vector4d a;
    a << 1.0, s.x.head<3>() / h_norm;
    s.information += s.rotation_since_update_rad * a * a.transpose();
    s.rotation_since_update_rad = 0.0;
    // the information only grows: its previous smallest eigenvalue bounds the new one from below
    s.observability = smallestEigenvalueAbove(s.information, s.observability);
  }
}

void MagEkf::applyGauge() {
  State& s = state_;
  if (params_.gauge == MagEkfParams::Gauge::kNone) return;
  const Eigen::Vector3d h = s.x.head<3>();
  double scale = 1.0;
  if (params_.gauge == MagEkfParams::Gauge::kDetW) {
    const double det = softIronOf(s.x).determinant();
    if (!(std::abs(det) > 1e-12)) return;  // left to checkSoftIron()
    scale = std::cbrt(det);
  } else {
    const double h_norm = h.norm();
    if (!(h_norm > 1e-9)) return;
    scale = params_.reference_field_uT / h_norm;
  }
  if (params_.gauge_covariance == MagEkfParams::GaugeCovariance::kTransform) {
    const Matrix15 J = gaugeJacobian(s.x, scale);
    s.P = (J * s.P * J.transpose()).eval();
    s.P = 0.5 * (s.P + s.P.transpose()).eval();
  }
  s.x.head<3>() = scale * h;
  s.x.tail<9>() /= scale;
}

MagEkf::Matrix15 MagEkf::gaugeJacobian(const Vector15& x, double scale) const {
  // x' = (s h, V, w / s); J = dx'/dx annihilates the gauge direction (h, 0, -w)
  const Eigen::Vector3d h = x.head<3>();
  const Eigen::Matrix<double, 9, 1> w = x.tail<9>();
  Matrix15 J = Matrix15::Identity();
  if (params_.gauge == MagEkfParams::Gauge::kDetW) {
    // d s / d vec(W) = (s / 3) vec(W^-T)^T
    const Eigen::Matrix3d W_inv_T = softIronOf(x).inverse().transpose();
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> nu(W_inv_T.data());
    J.topLeftCorner<3, 3>() = scale * Eigen::Matrix3d::Identity();
    J.topRightCorner<3, 9>() = (scale / 3.0) * h * nu.transpose();
    J.bottomRightCorner<9, 9>() = (Eigen::Matrix<double, 9, 9>::Identity() - (1.0 / 3.0) * w * nu.transpose()) / scale;
  } else {
    const double h_norm = h.norm();
    J.topLeftCorner<3, 3>() = scale * (Eigen::Matrix3d::Identity() - h * h.transpose() / (h_norm * h_norm));
    J.bottomLeftCorner<9, 3>() = w * h.transpose() / (h_norm * params_.reference_field_uT);
    J.bottomRightCorner<9, 9>() = Eigen::Matrix<double, 9, 9>::Identity() / scale;
  }
  return J;
}

void MagEkf::checkSoftIron() {
  State& s = state_;
  refreshSoftIronInverse();
  // sigma_min / sigma_max >= 1 / (|W|_F |W^-1|_F): the SVD runs only when that bound is too weak to
  // show the condition is met (not at all near W0 = I), so the decision is the SVD's
  const Eigen::Matrix3d W = softIronOf(s.x);
  const double c = params_.singular_inverse_condition;
  if (1.0 / std::sqrt(W.squaredNorm() * soft_iron_inverse_.squaredNorm()) >= c) return;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(W);
  const Eigen::Vector3d sv = svd.singularValues();
  if (sv(2) >= c * sv(0) && std::isfinite(sv(0))) return;
  // recover: restart W from W0 with its prior uncertainty, uncorrelated with the rest
  diagnostics_.flags.soft_iron_near_singular = true;
  diagnostics_.flags.covariance_reset = true;
  ++diagnostics_.covariance_resets;
  const double scale = params_.gauge == MagEkfParams::Gauge::kDetW ? 1.0 / std::cbrt(params_.initial_soft_iron.determinant()) : 1.0;
  softIronOf(s.x) = scale * params_.initial_soft_iron;
  s.P.bottomRows<9>().setZero();
  s.P.rightCols<9>().setZero();
  s.P.bottomRightCorner<9, 9>() = coeffs_.initial_variance.tail<9>().asDiagonal();
  refreshSoftIronInverse();
}

}  // namespace imubench

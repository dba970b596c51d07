// Madgwick's objective and gradient (madgwick.hpp) from the math: numerical derivatives, zero
// at the truth, and the widely copied factor-of-2 reference-field bug caught.
#include "imubench/estimator/madgwick.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../draws_in_order.hpp"
#include "imubench/estimator/quaternion.hpp"

namespace imubench {
namespace {

Eigen::Vector3d earthField(double inclination_deg, double declination_deg) {
  const double I = inclination_deg * kDegToRad, D = declination_deg * kDegToRad;
  return {std::cos(I) * std::sin(D), std::cos(I) * std::cos(D), -std::sin(I)};
}

Eigen::Quaterniond randomAttitude(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto v = testing::drawnInOrder<Eigen::Vector4d>([&] { return u(rng); });
  return Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
}

/// ½‖f_g‖² + ½‖f_b‖², b_W held fixed (as Madgwick's gradient step holds it).
double objective(const Eigen::Vector4d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& m,
                 const Eigen::Vector3d& b_W) {
  return 0.5 * madgwickResidual(q, Eigen::Vector3d::UnitZ(), a).squaredNorm() +
         0.5 * madgwickResidual(q, b_W, m).squaredNorm();
}

TEST(MadgwickGradient, JacobianMatchesCentralDifferences) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto draw = [&] { return u(rng); };
  for (int trial = 0; trial < 20; ++trial) {
    // also off the unit sphere: the Jacobian is of the polynomial, not of the rotation
    const auto q = testing::drawnInOrder<Eigen::Vector4d>(draw);
    const auto d = testing::drawnInOrder<Eigen::Vector3d>(draw), s = testing::drawnInOrder<Eigen::Vector3d>(draw);
    const Eigen::Matrix<double, 3, 4> J = madgwickResidualJacobian(q, d);
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      Eigen::Vector4d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Eigen::Vector3d num = (madgwickResidual(qp, d, s) - madgwickResidual(qm, d, s)) / (2 * h);
      EXPECT_LT((J.col(j) - num).norm(), 1e-8) << "trial " << trial << " column " << j;
    }
  }
}

TEST(MadgwickGradient, AnalyticGradientMatchesNumericalGradientOfObjective) {
  std::mt19937 rng(11);
  const Eigen::Vector3d m_W = earthField(59, -7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Quaterniond truth = randomAttitude(rng);
    const Eigen::Quaterniond q = randomAttitude(rng);  // away from the truth
    const Eigen::Vector3d a = truth.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d m = truth.conjugate() * m_W;
    const double D = -7 * kDegToRad;
    const Eigen::Vector4d grad = madgwickGradient(q, a, &m, D);
    const Eigen::Vector3d b_W = madgwickReferenceField(q, m, D);
    const double h = 1e-6;
    for (int j = 0; j < 4; ++j) {
      Eigen::Vector4d qp = wxyz(q), qm = wxyz(q);
      qp[j] += h;
      qm[j] -= h;
      const double num = (objective(qp, a, m, b_W) - objective(qm, a, m, b_W)) / (2 * h);
      EXPECT_NEAR(grad[j], num, 1e-7) << "trial " << trial << " component " << j;
    }
  }
}

TEST(MadgwickGradient, ZeroAtTheTrueAttitude) {
  std::mt19937 rng(3);
  for (double D_deg : {0.0, -7.0}) {
    const Eigen::Vector3d m_W = earthField(59, D_deg);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Quaterniond truth = randomAttitude(rng);
      const Eigen::Vector3d a = truth.conjugate() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d m = truth.conjugate() * m_W;
      EXPECT_LT(madgwickGradient(truth, a, &m, D_deg * kDegToRad).norm(), 1e-14);
      EXPECT_LT(madgwickGradient(truth, a, nullptr, 0.0).norm(), 1e-14);
    }
  }
}

// The circulated C code's reference is (b_x, b_z)/2 where the objective wants (b_x, b_z)
// (in ENU: (b_y, b_z)). At the truth that leaves f_b = (c - 1) m̂ and a gradient along q (the
// polynomial R(q) grows with ‖q‖): the optimum does not move, but the field term is mis-weighted
// against gravity everywhere else. Two checks catch it: the reference has the length of the
// measured unit field, and the gradient at the truth is zero (1e-14 above, > 1e-3 with the bug).
TEST(MadgwickGradient, FactorOfTwoReferenceBugIsCaught) {
  const Eigen::Vector3d m_W = earthField(59, 0);
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 3).normalized()));
  const Eigen::Vector3d m = truth.conjugate() * m_W;
  const Eigen::Vector3d b_W = madgwickReferenceField(truth, m, 0.0);
  EXPECT_NEAR(b_W.norm(), 1.0, 1e-15);
  EXPECT_NEAR(b_W.x(), 0.0, 1e-15);
  EXPECT_NEAR(b_W.y(), std::cos(59 * kDegToRad), 1e-15);
  EXPECT_NEAR(b_W.z(), -std::sin(59 * kDegToRad), 1e-15);
  const Eigen::Vector4d q = wxyz(truth);
  for (double factor : {0.5, 2.0}) {
    const Eigen::Vector4d buggy = madgwickResidualJacobian(q, factor * b_W).transpose() *
                                  madgwickResidual(q, factor * b_W, m);
    EXPECT_GT(buggy.norm(), 1e-3) << "factor " << factor;
  }
}

TEST(MadgwickFilter, StaysAtTruthAndConvergesFromAYawError) {
  MadgwickParams p;
  p.initial_attitude = InitialAttitude::kIdentity;
  MadgwickEstimator filter(p, MagInput::kRaw);
  const Eigen::Quaterniond truth(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  ImuSample s;
  s.acc_B = truth.conjugate() * Eigen::Vector3d(0, 0, 9.81);
  s.mag_B = 54.5 * (truth.conjugate() * earthField(59, 0));
  for (int k = 0; k < 3000; ++k) filter.step(s, 0.01);
  EXPECT_LT(filter.q_WB().angularDistance(truth), 2e-3);  // the normalised step chatters by ~beta dt
  for (int k = 0; k < 1000; ++k) filter.step(s, 0.01);
  EXPECT_LT(filter.q_WB().angularDistance(truth), 2e-3);  // the normalised step chatters by ~beta dt
}

}  // namespace
}  // namespace imubench

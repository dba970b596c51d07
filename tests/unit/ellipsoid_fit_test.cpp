// Ellipsoid fit: exact algebraic seed, recovery of V and of the shape W W^T, the rotation part of a
// non-symmetric W that no ellipsoid fit can see, the refusals, the coverage figure, determinism.

#include "imubench/magfit/ellipsoid_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "calibration_test_support.hpp"
#include "imubench/magfit/algebraic_fit.hpp"

namespace imubench {
namespace {

using testing::Gaussian;

constexpr double kField_uT = 54.5;
constexpr double kNoise_uT = 0.3;
const Eigen::Vector3d kHardIron_uT(25.0, -40.0, 15.0);

// a symmetric positive definite soft iron, within +-10% of I
Eigen::Matrix3d symmetricSoftIron() {
  Eigen::Matrix3d W;
  W << 1.10, 0.05, -0.03,
       0.05, 0.92, 0.04,
      -0.03, 0.04, 1.02;
  return W;
}

// the same shape behind a 15 deg rotation: W = R P, whose symmetric polar factor is R P R^T
const Eigen::Vector3d kRotationAxis = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
constexpr double kRotationDeg = 15.0;
Eigen::Matrix3d nonSymmetricSoftIron() {
  return rotationFromVector(kRotationAxis * kRotationDeg * kDegToRad) * symmetricSoftIron();
}

// n directions uniform over the cap of half-angle cap_deg about +z (180: the whole sphere)
std::vector<Eigen::Vector3d> capDirections(int n, double cap_deg, std::uint32_t seed) {
  Gaussian rng(seed);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double z = rng.uniform(std::cos(cap_deg * kDegToRad), 1.0);
    const double phi = rng.uniform(0.0, 2.0 * kPi);
    const double r = std::sqrt(1.0 - z * z);
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

// m = W h + V + noise for h = kField_uT * each direction
std::vector<Eigen::Vector3d> distort(const std::vector<Eigen::Vector3d>& u, const Eigen::Matrix3d& W,
                                     double noise_uT, std::uint32_t seed) {
  Gaussian rng(seed);
  std::vector<Eigen::Vector3d> m;
  for (const Eigen::Vector3d& x : u) m.push_back(W * (kField_uT * x) + kHardIron_uT + rng.normal3(noise_uT));
  return m;
}

// evaluation.md: rotation-free shape error, |A^-1 A^-T / det^(2/3) - W W^T / det^(2/3)|_F
double shapeError(const Eigen::Matrix3d& A, const Eigen::Matrix3d& W) {
  const Eigen::Matrix3d A_inv = A.inverse();
  const Eigen::Matrix3d S_fit = A_inv * A_inv.transpose() / std::pow(A_inv.determinant(), 2.0 / 3.0);
  const Eigen::Matrix3d S_true = W * W.transpose() / std::pow(std::abs(W.determinant()), 2.0 / 3.0);
  return (S_fit - S_true).norm();
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kRadToDeg;
}

TEST(AlgebraicFit, NoiseFreePointsGiveTheExactCentreAndShape) {
  const Eigen::Matrix3d W = nonSymmetricSoftIron();
  const std::vector<Eigen::Vector3d> m = distort(capDirections(200, 180.0, 1), W, 0.0, 2);
  const AlgebraicEllipsoid fit = fitQuadric(m);
  ASSERT_TRUE(fit.ok) << fit.refusal;
  EXPECT_LT((fit.centre_uT - kHardIron_uT).norm(), 1e-8);
  // (m - V)^T Q (m - V) = 1 with Q = (W W^T)^-1 / |h|^2
  const Eigen::Matrix3d Q_true = (W * W.transpose()).inverse() / (kField_uT * kField_uT);
  EXPECT_LT((fit.shape - Q_true).norm() / Q_true.norm(), 1e-9);
}

TEST(AlgebraicFit, HyperboloidIsNotAnEllipsoid) {
  // x^2 + y^2 - z^2 = R^2: M = diag(1, 1, -1)
  Gaussian rng(3);
  std::vector<Eigen::Vector3d> m;
  for (int i = 0; i < 500; ++i) {
    const double z = rng.uniform(-kField_uT, kField_uT), phi = rng.uniform(0.0, 2.0 * kPi);
    const double r = std::sqrt(kField_uT * kField_uT + z * z);
    m.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  const AlgebraicEllipsoid fit = fitQuadric(m);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.refusal.find("not an ellipsoid"), std::string::npos) << fit.refusal;
  EXPECT_NE(fit.refusal.find("2 positive, 1 negative"), std::string::npos) << fit.refusal;

  const EllipsoidFitResult full = fitEllipsoid(m);
  EXPECT_FALSE(full.ok);
  EXPECT_NE(full.refusal.find("not an ellipsoid"), std::string::npos) << full.refusal;
}

TEST(EllipsoidFit, RecoversHardIronAndSymmetricSoftIron) {
  const Eigen::Matrix3d W = symmetricSoftIron();
  const std::vector<Eigen::Vector3d> u = capDirections(2000, 180.0, 4);
  const std::vector<Eigen::Vector3d> m = distort(u, W, kNoise_uT, 5);
  const EllipsoidFitResult fit = fitEllipsoid(m);
  ASSERT_TRUE(fit.ok) << fit.refusal;
  EXPECT_TRUE(fit.solution_usable);
  EXPECT_NE(fit.solver_report.find("Ceres Solver Report"), std::string::npos) << fit.solver_report;
  EXPECT_GE(fit.iterations, 1);

  // V: noise 0.3 uT over 2000 points gives ~0.01 uT per axis
  EXPECT_LT((fit.hard_iron_uT - kHardIron_uT).norm(), 0.1);
  // shape: noise-limited, ~1e-3 at 2000 points (falls as 1/sqrt(n); 0 without noise)
  EXPECT_LT(shapeError(fit.correction, W), 3e-3);
  // W symmetric positive definite: A = (W / cbrt det W)^-1 exactly, no rotation left
  const Eigen::Matrix3d W_free = W / std::cbrt(W.determinant());
  EXPECT_LT((fit.correction.inverse() - W_free).norm(), 3e-3);
  // gauge det A = 1: R = |h| cbrt(det W)
  EXPECT_NEAR(fit.radius_uT, kField_uT * std::cbrt(W.determinant()), 0.05);
  // residuals: the radial part of isotropic noise, 0.3 uT through A (~W^-1, singular values 0.9-1.1)
  EXPECT_GT(fit.residual_rms_uT, 0.25);
  EXPECT_LT(fit.residual_rms_uT, 0.36);
  double worst_deg = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) worst_deg = std::max(worst_deg, angleDeg(fit.correct(m[i]), u[i]));
  EXPECT_LT(worst_deg, 1.5);  // noise alone: 0.3 uT / 54.5 uT = 0.3 deg per axis
  EXPECT_GT(fit.coverage, 0.95);
}

TEST(EllipsoidFit, CorrectionIsSymmetricPositiveDefiniteWithUnitDeterminant) {
  const std::vector<Eigen::Vector3d> m = distort(capDirections(500, 180.0, 6), nonSymmetricSoftIron(), kNoise_uT, 7);
  const EllipsoidFitResult fit = fitEllipsoid(m);
  ASSERT_TRUE(fit.ok) << fit.refusal;
  EXPECT_LT((fit.correction - fit.correction.transpose()).norm(), 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(fit.correction).eigenvalues()(0), 0.0);
  EXPECT_NEAR(fit.correction.determinant(), 1.0, 1e-12);
}

TEST(EllipsoidFit, NonSymmetricSoftIronLeavesItsRotationInTheCalibratedField) {
  // W = R P: A W = s R for the symmetric A the fit returns, so the calibrated field is R h (scaled),
  // spherical but turned: for a unit h at angle beta from the axis, the direction error g satisfies
  // cos g = cos^2 beta + sin^2 beta cos 15 deg. Up to 15 deg, although V and the shape are right.
  const Eigen::Matrix3d W = nonSymmetricSoftIron();
  const std::vector<Eigen::Vector3d> u = capDirections(2000, 180.0, 8);
  const std::vector<Eigen::Vector3d> m = distort(u, W, kNoise_uT, 9);
  const EllipsoidFitResult fit = fitEllipsoid(m);
  ASSERT_TRUE(fit.ok) << fit.refusal;

  EXPECT_LT((fit.hard_iron_uT - kHardIron_uT).norm(), 0.1);
  EXPECT_LT(shapeError(fit.correction, W), 3e-3);
  EXPECT_LT(fit.residual_rms_uT, 0.36);  // spherical to the noise
  // the scale-free soft iron itself is wrong by the rotation: |R P - P|_F ~ 2 sin(7.5 deg) sqrt(2) |P|
  const Eigen::Matrix3d W_free = W / std::cbrt(W.determinant());
  EXPECT_GT((fit.correction.inverse() - W_free).norm(), 0.2);

  double worst_deg = 0.0, worst_gap_deg = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double error_deg = angleDeg(fit.correct(m[i]), u[i]);
    const double cos_beta = u[i].dot(kRotationAxis);
    const double predicted_deg =
        std::acos(std::clamp(cos_beta * cos_beta + (1.0 - cos_beta * cos_beta) * std::cos(kRotationDeg * kDegToRad),
                             -1.0, 1.0)) * kRadToDeg;
    worst_deg = std::max(worst_deg, error_deg);
    worst_gap_deg = std::max(worst_gap_deg, std::abs(error_deg - predicted_deg));
  }
  EXPECT_GT(worst_deg, 14.0);
  EXPECT_LT(worst_gap_deg, 1.5);  // the noise allowance of the symmetric case
}

TEST(EllipsoidFitRefusal, TooFewPointsSaysHowManyAndTheMinimum) {
  const std::vector<Eigen::Vector3d> m = distort(capDirections(49, 180.0, 10), symmetricSoftIron(), kNoise_uT, 11);
  const EllipsoidFitResult fit = fitEllipsoid(m);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.refusal.find("too few points"), std::string::npos) << fit.refusal;
  EXPECT_NE(fit.refusal.find("49"), std::string::npos) << fit.refusal;
  EXPECT_NE(fit.refusal.find("50"), std::string::npos) << fit.refusal;
  EXPECT_TRUE(fit.solver_report.empty());
  // the same points with a lower minimum are enough
  EllipsoidFitParams params;
  params.min_points = 40;
  EXPECT_TRUE(fitEllipsoid(m, params).ok);
}

TEST(EllipsoidFitRefusal, DeskRotationIsPlanar) {
  // flat on a desk turning about the vertical: h_B stays on a circle of constant z
  const std::vector<testing::MotionSample> desk = testing::deskMotion(10.0, 100.0);
  Gaussian rng(12);
  std::vector<Eigen::Vector3d> m;
  for (const testing::MotionSample& s : desk) m.push_back(symmetricSoftIron() * s.h_B + kHardIron_uT + rng.normal3(kNoise_uT));
  const EllipsoidFitResult fit = fitEllipsoid(m);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.refusal.find("planar"), std::string::npos) << fit.refusal;
  EXPECT_NE(fit.refusal.find("coverage"), std::string::npos) << fit.refusal;
}

TEST(EllipsoidFitRefusal, SmallCapHasTooLittleCoverage) {
  // noise-free, so the seed is exact and the coverage is that of a 50 deg cap: (1 - cos 50)^2 / 4 = 0.032.
  // (A cap of 30 deg is already refused as planar: scatter ratio ~0.02.)
  const std::vector<Eigen::Vector3d> m = distort(capDirections(1000, 50.0, 13), symmetricSoftIron(), 0.0, 14);
  const EllipsoidFitResult fit = fitEllipsoid(m);
  EXPECT_FALSE(fit.ok);
  EXPECT_NE(fit.refusal.find("too little coverage of the sphere of directions: 0.03"), std::string::npos)
      << fit.refusal;
  // accepted with a lower bar, and then exact: no noise
  EllipsoidFitParams params;
  params.min_coverage = 0.02;
  const EllipsoidFitResult accepted = fitEllipsoid(m, params);
  ASSERT_TRUE(accepted.ok) << accepted.refusal;
  EXPECT_LT((accepted.hard_iron_uT - kHardIron_uT).norm(), 1e-6);
  EXPECT_NEAR(accepted.coverage, std::pow(1.0 - std::cos(50.0 * kDegToRad), 2.0) / 4.0, 0.005);
}

TEST(EllipsoidFitRefusal, NonFiniteSampleIsNamed) {
  std::vector<Eigen::Vector3d> m = distort(capDirections(100, 180.0, 15), symmetricSoftIron(), kNoise_uT, 16);
  m[7].y() = std::nan("");
  const EllipsoidFitResult fit = fitEllipsoid(m);
  EXPECT_FALSE(fit.ok);
  EXPECT_EQ(fit.refusal, "sample 7 is not finite");
}

TEST(DirectionCoverage, MatchesTheClosedFormOfSphereHemisphereCapAndCircle) {
  EXPECT_GT(directionCoverage(capDirections(20000, 180.0, 17)), 0.97);
  EXPECT_NEAR(directionCoverage(capDirections(20000, 90.0, 18)), 0.25, 0.01);
  const double cap45 = std::pow(1.0 - std::cos(45.0 * kDegToRad), 2.0) / 4.0;
  EXPECT_NEAR(directionCoverage(capDirections(20000, 45.0, 19)), cap45, 0.05 * cap45);
  // lengths do not matter, zero vectors are skipped
  std::vector<Eigen::Vector3d> circle;
  for (int i = 0; i < 360; ++i) circle.emplace_back((1.0 + i) * std::cos(i * kDegToRad), (1.0 + i) * std::sin(i * kDegToRad), 0.0);
  circle.emplace_back(Eigen::Vector3d::Zero());
  EXPECT_LT(directionCoverage(circle), 1e-12);
  // six axis directions: covariance I/3, full coverage
  const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                             -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()};
  EXPECT_NEAR(directionCoverage(axes), 1.0, 1e-12);
  EXPECT_EQ(directionCoverage(std::vector<Eigen::Vector3d>(5, Eigen::Vector3d::UnitZ())), 0.0);
  EXPECT_EQ(directionCoverage({}), 0.0);
}

TEST(EllipsoidFit, IsDeterministic) {
  const std::vector<Eigen::Vector3d> m = distort(capDirections(1000, 180.0, 20), nonSymmetricSoftIron(), kNoise_uT, 21);
  const EllipsoidFitResult a = fitEllipsoid(m), b = fitEllipsoid(m);
  ASSERT_TRUE(a.ok);
  EXPECT_EQ(a.hard_iron_uT, b.hard_iron_uT);
  EXPECT_EQ(a.correction, b.correction);
  EXPECT_EQ(a.radius_uT, b.radius_uT);
  EXPECT_EQ(a.residual_rms_uT, b.residual_rms_uT);
  EXPECT_EQ(a.iterations, b.iterations);
}

}  // namespace
}  // namespace imubench

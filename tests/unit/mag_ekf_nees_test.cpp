// Consistency of the magnetometer EKF (design.md, tests tier "An EKF NEES/consistency test"): on N
// seeded synthetic shakes, the normalised estimation error squared of (V, scale-free W) at the end
// of each run, averaged over the runs, against its 95 % chi-square bounds.
//
// The setup is the textbook one: each run's initial error is drawn from P0 (V0 = V + sigma_V0 u,
// W0 = W_sf + sigma_W0 U), so the filter's claim "my error has covariance P" holds at the start and
// is tested at the end. The error is taken in the gauge the filter keeps (det W^ = 1) against the
// scale-free truth W / cbrt(det W); the covariance is mapped through the same normalisation,
// W -> W / cbrt(det W), whose Jacobian at det W = 1 is I9 - vec(W) vec(W^-T)^T / 3 (the scale
// direction drops out), so the NEES has 3 + 8 = 11 degrees of freedom (pseudo-inverse).

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "calibration_test_support.hpp"
#include "imubench/estimator/mag_ekf.hpp"

namespace imubench {
namespace {

using testing::Gaussian;
using testing::kGyroSigma100Hz;

constexpr int kRuns = 40;
constexpr int kDof = 11;

/// Chi-square quantile by the Wilson-Hilferty cube approximation (accurate to < 1 % for dof > 100).
double chiSquareQuantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

/// NEES of (V, scale-free W) of one filter against the truth, with the normalised covariance.
double nees(const MagEkf& ekf, const Eigen::Matrix3d& W_true, const Eigen::Vector3d& V_true) {
  const Eigen::Matrix3d W_hat = ekf.softIron();
  const double det = W_hat.determinant();
  const Eigen::Matrix3d W_hat_sf = W_hat / std::cbrt(det);
  const Eigen::Matrix3d W_sf = testing::scaleFree(W_true);
  Eigen::Matrix<double, 12, 1> e;
  e.head<3>() = ekf.hardIron() - V_true;
  e.tail<9>() = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(Eigen::Matrix3d(W_hat_sf - W_sf).data());

  // G = d(V, vec(W / cbrt det W)) / d x at x^
  Eigen::Matrix<double, 12, 15> G = Eigen::Matrix<double, 12, 15>::Zero();
  G.block<3, 3>(0, 3).setIdentity();
  const Eigen::Matrix3d W_inv_T = W_hat.inverse().transpose();
  const Eigen::Map<const Eigen::Matrix<double, 9, 1>> w(W_hat.data()), w_inv_T(W_inv_T.data());
  G.block<9, 9>(3, 6) = (Eigen::Matrix<double, 9, 9>::Identity() - w * w_inv_T.transpose() / 3.0) / std::cbrt(det);
  const Eigen::Matrix<double, 12, 12> C = G * ekf.covariance() * G.transpose();

  // pseudo-inverse over the 11 directions that carry information
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(0.5 * (C + C.transpose()));
  const double largest = eig.eigenvalues().maxCoeff();
  double sum = 0.0;
  int used = 0;
  for (int i = 0; i < 12; ++i) {
    const double lambda = eig.eigenvalues()(i);
    if (lambda < 1e-9 * largest) continue;
    const double p = eig.eigenvectors().col(i).dot(e);
    sum += p * p / lambda;
    ++used;
  }
  EXPECT_EQ(used, kDof);
  return sum;
}

/// Mean NEES over kRuns shakes of `seconds`, each with its own motion, distortion, noise and initial error.
double meanNees(double seconds, MagEkfParams params) {
  double total = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    const auto seed = static_cast<std::uint32_t>(run);
    const auto motion = testing::shakeMotion(seconds, 100.0, 1000 + seed);
    const auto d = testing::paperDistortion(2000 + seed);
    Gaussian draw(3000 + seed);
    Eigen::Matrix3d W0 = testing::scaleFree(d.W);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) W0(i, j) += params.sigma_W0 * draw.normal();
    params.initial_soft_iron = W0;
    params.initial_hard_iron = d.V + draw.normal3(params.sigma_V0_uT);
    MagEkf ekf{params};
    testing::runEkf(ekf, motion, d, params.measurement_sigma_uT, kGyroSigma100Hz, 4000 + seed, [](std::size_t) {});
    total += nees(ekf, d.W, d.V);
  }
  return total / kRuns;
}

MagEkfParams warmStartParams() {
  MagEkfParams p;
  p.sigma_V0_uT = 2.0;
  p.sigma_W0 = 0.02;
  return p;
}

TEST(MagEkfNees, ChiSquareBoundsOfTheMeanOverRuns) {
  // the mean of kRuns NEES values times kRuns is chi-square with kRuns * kDof dof if consistent
  const double n = kRuns * kDof;
  const double lower = chiSquareQuantile(n, -1.959964) / kRuns, upper = chiSquareQuantile(n, 1.959964) / kRuns;
  // check: 440 dof, exact 2.5 % and 97.5 % quantiles 383.77 and 500.01 (series of the incomplete gamma), / 40
  EXPECT_NEAR(lower, 9.5944, 0.002);
  EXPECT_NEAR(upper, 12.5003, 0.002);
  const double mean = meanNees(5.0, warmStartParams());
  RecordProperty("mean_nees", std::to_string(mean));
  EXPECT_GT(mean, lower) << "mean NEES " << mean;
  EXPECT_LT(mean, upper) << "mean NEES " << mean;
}

TEST(MagEkfNees, ColdStartIsOverconfidentByAMeasuredFactor) {
  // The default cold start (V0 = 0, W0 = I, the default P0) on the same 5 s shakes: the end state's
  // error is far outside what P claims, in every run (measured: NEES 37 to 4e6, median 588, i.e. an
  // inflation of the median over its dof of about 53). The start is inside P0 (|V| = 49 uT against
  // sigma_V0 = 50 uT per axis) but too far for the linearisation: the filter converges to a biased
  // calibration with a small P. The bounds below document that range; a fix that makes the cold
  // start consistent fails this test on purpose, and should then move it to the bounds above.
  std::vector<double> values;
  for (int run = 0; run < kRuns; ++run) {
    const auto seed = static_cast<std::uint32_t>(run);
    const auto motion = testing::shakeMotion(5.0, 100.0, 1000 + seed);
    const auto d = testing::paperDistortion(2000 + seed);
    MagEkf ekf{MagEkfParams{}};
    testing::runEkf(ekf, motion, d, 0.3, kGyroSigma100Hz, 4000 + seed, [](std::size_t) {});
    values.push_back(nees(ekf, d.W, d.V));
  }
  std::sort(values.begin(), values.end());
  const double median = 0.5 * (values[kRuns / 2 - 1] + values[kRuns / 2]);
  const double single_run_upper = 21.92;  // 97.5 % quantile of chi-square with 11 dof
  EXPECT_GT(values.front(), single_run_upper) << "some cold-started run is consistent now";
  EXPECT_GT(median / kDof, 20.0) << "median NEES " << median;
  EXPECT_LT(median / kDof, 150.0) << "median NEES " << median;
}

}  // namespace
}  // namespace imubench

// The structured MagEkf against its dense textbook form (mag_ekf_dense_reference.hpp) on long
// streams, for every option that changes the update; the tracked observability against a general
// eigensolver; the SVD-free soft-iron check against the SVD.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "calibration_test_support.hpp"
#include "imubench/estimator/smallest_eigenvalue.hpp"
#include "mag_ekf_dense_reference.hpp"

namespace imubench {
namespace {

using testing::Gaussian;
using testing::kGyroSigma100Hz;

double eigenSolverMinimum(const Eigen::Matrix4d& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(M, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

/// A shake, then turns on a desk: rich excitation first, one axis afterwards (the paper's runs).
std::vector<testing::MotionSample> shakeThenDesk(double shake_s, double desk_s) {
  auto motion = testing::shakeMotion(shake_s, 100.0, 300);
  const auto desk = testing::deskMotion(desk_s, 100.0);
  motion.insert(motion.end(), desk.begin(), desk.end());
  return motion;
}

/// Worst relative difference of x and of P between the two forms over the stream.
struct Mismatch {
  double x = 0.0;
  double P = 0.0;
  double observability = 0.0;  ///< |tracked - eigensolver| / trace(information)
};

Mismatch compareWithDense(const MagEkfParams& params, const std::vector<testing::MotionSample>& motion) {
  const auto d = testing::paperDistortion(301);
  Gaussian noise(302);
  MagEkf fast(params);
  fast.initialize(d.distort(motion[0].h_B) + noise.normal3(0.3));
  testing::DenseMagEkf dense(params, fast.state());
  Mismatch worst;
  for (std::size_t k = 1; k < motion.size(); ++k) {
    const Eigen::Vector3d omega = motion[k - 1].omega_B + noise.normal3(kGyroSigma100Hz);
    const Eigen::Vector3d m = d.distort(motion[k].h_B) + noise.normal3(0.3);
    fast.predict(omega, 0.01);
    dense.predict(omega, 0.01);
    fast.update(m);
    EXPECT_TRUE(dense.update(m)) << "k = " << k;
    EXPECT_FALSE(fast.flags().update_rejected || fast.flags().covariance_reset) << "k = " << k;
    const MagEkf::State& a = fast.state();
    const MagEkf::State& b = dense.state();
    worst.x = std::max(worst.x, (a.x - b.x).norm() / b.x.norm());
    worst.P = std::max(worst.P, (a.P - b.P).norm() / b.P.norm());
    worst.observability = std::max(worst.observability, std::abs(fast.observability() - eigenSolverMinimum(b.information)) /
                                                            b.information.trace());
    if (::testing::Test::HasFailure()) break;
  }
  return worst;
}

TEST(MagEkfStructure, MatchesTheDenseFormOnALongStream) {
  // 200 s at 100 Hz with the defaults: the run every scenario makes
  const Mismatch m = compareWithDense(MagEkfParams{}, shakeThenDesk(20.0, 180.0));
  EXPECT_LT(m.x, 1e-9);
  EXPECT_LT(m.P, 1e-9);
  EXPECT_LT(m.observability, 1e-13);
}

TEST(MagEkfStructure, MatchesTheDenseFormForEveryUpdateOption) {
  const auto motion = testing::shakeMotion(30.0, 100.0, 306);
  const auto d = testing::paperDistortion(301);
  for (auto gauge : {MagEkfParams::Gauge::kDetW, MagEkfParams::Gauge::kNormH, MagEkfParams::Gauge::kNone}) {
    for (auto cov : {MagEkfParams::GaugeCovariance::kKeep, MagEkfParams::GaugeCovariance::kTransform}) {
      for (auto transition : {MagEkfParams::Transition::kExact, MagEkfParams::Transition::kFirstOrder}) {
        for (int iterations : {1, 3}) {
          MagEkfParams params;
          params.gauge = gauge;
          params.gauge_covariance = cov;
          params.transition = transition;
          params.iterations = iterations;
          // norm_h needs a V0 near the truth (mag_ekf_test.cpp)
          if (gauge == MagEkfParams::Gauge::kNormH) params.initial_hard_iron = d.V + Eigen::Vector3d(2.0, -2.0, 1.0);
          SCOPED_TRACE("gauge " + std::to_string(static_cast<int>(gauge)) + " covariance " +
                       std::to_string(static_cast<int>(cov)) + " transition " +
                       std::to_string(static_cast<int>(transition)) + " iterations " + std::to_string(iterations));
          const Mismatch m = compareWithDense(params, motion);
          EXPECT_LT(m.x, 1e-9);
          EXPECT_LT(m.P, 1e-9);
        }
      }
    }
  }
}

/// A long stream through every path of the update besides the healthy one, against the dense
/// form with the same recovery rules: a per-sample measurement variance, rejected updates (a
/// non-finite reading), forgotten field and hard iron, a covariance reset (a non-finite P) and a
/// soft-iron reset (a nearly singular W^), for three gauge, covariance and iteration options.
TEST(MagEkfStructure, MatchesTheDenseFormThroughEveryRecoveryPath) {
  const auto motion = shakeThenDesk(20.0, 40.0);
  const auto d = testing::paperDistortion(301);
  struct Option {
    MagEkfParams::Gauge gauge;
    MagEkfParams::GaugeCovariance covariance;
    int iterations;
  };
  for (const Option& o : {Option{MagEkfParams::Gauge::kDetW, MagEkfParams::GaugeCovariance::kKeep, 1},
                          Option{MagEkfParams::Gauge::kNormH, MagEkfParams::GaugeCovariance::kTransform, 3},
                          Option{MagEkfParams::Gauge::kNone, MagEkfParams::GaugeCovariance::kKeep, 2}}) {
    MagEkfParams params;
    params.gauge = o.gauge;
    params.gauge_covariance = o.covariance;
    params.iterations = o.iterations;
    if (o.gauge == MagEkfParams::Gauge::kNormH) params.initial_hard_iron = d.V + Eigen::Vector3d(2.0, -2.0, 1.0);
    SCOPED_TRACE("gauge " + std::to_string(static_cast<int>(o.gauge)) + " iterations " + std::to_string(o.iterations));
    Gaussian noise(307);
    MagEkf fast(params);
    fast.initialize(d.distort(motion[0].h_B) + noise.normal3(0.3));
    testing::DenseMagEkf dense(params, fast.state());
    int rejected = 0, covariance_resets = 0, soft_iron_resets = 0;
    double worst_x = 0.0, worst_P = 0.0;
    for (std::size_t k = 1; k < motion.size(); ++k) {
      const Eigen::Vector3d omega = motion[k - 1].omega_B + noise.normal3(kGyroSigma100Hz);
      Eigen::Vector3d m = d.distort(motion[k].h_B) + noise.normal3(0.3);
      const double variance = 0.09 * noise.uniform(0.5, 2.0);
      if (k % 997 == 0) m.x() = std::nan("");
      if (k % 1499 == 0) {
        fast.forgetField();
        dense.forgetField();
      }
      if (k % 1777 == 0) {
        fast.inflateHardIron(5.0);
        dense.inflateHardIron(5.0);
      }
      if (k == 2500 || k == 4000) {
        MagEkf::State s = fast.state();
        if (k == 2500) s.P(0, 7) = s.P(7, 0) = std::nan("");  // the next prediction resets P
        if (k == 4000) {  // W^ with sigma_min / sigma_max = 0.01: the next update resets it
          const Eigen::Matrix3d W = rotationFromVector(Eigen::Vector3d(0.3, -0.2, 0.5)) *
                                    Eigen::Vector3d(1.0, 1.0, 0.01).asDiagonal() *
                                    rotationFromVector(Eigen::Vector3d(-0.1, 0.4, 0.2)).transpose();
          s.x.tail<9>() = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(W.data());
        }
        fast.setState(s);
        dense = testing::DenseMagEkf(params, s);
      }
      fast.predict(omega, 0.01);
      dense.predict(omega, 0.01);
      fast.update(m, variance);
      dense.update(m, variance);
      EXPECT_EQ(fast.flags().update_rejected, dense.flags().update_rejected) << "k = " << k;
      EXPECT_EQ(fast.flags().covariance_reset, dense.flags().covariance_reset) << "k = " << k;
      EXPECT_EQ(fast.flags().soft_iron_near_singular, dense.flags().soft_iron_near_singular) << "k = " << k;
      rejected += fast.flags().update_rejected;
      covariance_resets += fast.flags().covariance_reset && !fast.flags().soft_iron_near_singular;
      soft_iron_resets += fast.flags().soft_iron_near_singular;
      const MagEkf::State& a = fast.state();
      const MagEkf::State& b = dense.state();
      worst_x = std::max(worst_x, (a.x - b.x).norm() / b.x.norm());
      worst_P = std::max(worst_P, (a.P - b.P).norm() / b.P.norm());
      if (::testing::Test::HasFailure()) break;
    }
    EXPECT_EQ(rejected, static_cast<int>((motion.size() - 1) / 997));
    EXPECT_EQ(covariance_resets, 1);
    EXPECT_EQ(soft_iron_resets, 1);
    EXPECT_LT(worst_x, 1e-9);
    EXPECT_LT(worst_P, 1e-9);
  }
}

TEST(SmallestEigenvalue, TracksAGrowingSumOfOuterProductsLikeAnEigensolver) {
  // directions spread over the sphere (three nearly equal eigenvalues, the slow case), on a
  // circle (the smallest one stays 0) and from a rest (rank one for a long time)
  Gaussian rng(303);
  for (int kind = 0; kind < 3; ++kind) {
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
    double tracked = 0.0, worst = 0.0;
    for (int k = 0; k < 20000; ++k) {
      Eigen::Vector3d u = kind == 0 ? rng.normal3(1.0) : Eigen::Vector3d(std::cos(0.01 * k), std::sin(0.01 * k), 0.0);
      if (kind == 2 && k < 5000) u = Eigen::Vector3d(0.3, 0.4, 0.866) + rng.normal3(1e-4);
      Eigen::Vector4d a;
      a << 1.0, u.normalized();
      M += a * a.transpose();
      tracked = smallestEigenvalueAbove(M, tracked);
      worst = std::max(worst, std::abs(tracked - std::max(0.0, eigenSolverMinimum(M))) / M.trace());
    }
    EXPECT_LT(worst, 1e-13) << "kind " << kind;
  }
}

TEST(SmallestEigenvalue, FromZeroOnAnyPositiveSemiDefiniteMatrix) {
  Gaussian rng(304);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix4d A;
    for (int i = 0; i < 16; ++i) A(i / 4, i % 4) = rng.normal();
    const double s2 = rng.uniform(0, 1), s1 = rng.uniform(0, 1), s0 = std::pow(10.0, rng.uniform(-6, 0));  // see normal3()
    const Eigen::Vector4d spectrum(s0, s1, s2, 1.0);
    const Eigen::Matrix4d Q = Eigen::HouseholderQR<Eigen::Matrix4d>(A).householderQ();
    const Eigen::Matrix4d M = Q * spectrum.asDiagonal() * Q.transpose();
    EXPECT_NEAR(smallestEigenvalueAbove(M, 0.0), spectrum.minCoeff(), 1e-13) << "trial " << trial;
  }
}

TEST(MagEkfStructure, SoftIronCheckDecidesLikeTheSvd) {
  // W = U diag(1, 1, r) V^T around the reset threshold 0.05 = sigma_min / sigma_max
  Gaussian rng(305);
  for (double ratio : {0.5, 0.2, 0.0501, 0.0499, 0.01}) {
    MagEkfParams params;
    params.gauge = MagEkfParams::Gauge::kNone;
    MagEkf ekf(params);
    ekf.initialize(Eigen::Vector3d(10.0, 20.0, 30.0));
    MagEkf::State s = ekf.state();
    const Eigen::Matrix3d W = rotationFromVector(rng.normal3(1.0)) * Eigen::Vector3d(1.0, 1.0, ratio).asDiagonal() *
                              rotationFromVector(rng.normal3(1.0)).transpose();
    s.x.tail<9>() = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(W.data());
    s.P *= 1e-12;  // the update leaves W as it is
    ekf.setState(s);
    ekf.predict(Eigen::Vector3d::Zero(), 0.01);
    ekf.update(W * Eigen::Vector3d(1.0, 2.0, 3.0));
    EXPECT_EQ(ekf.flags().soft_iron_near_singular, ratio < 0.05) << "ratio " << ratio;
  }
}

}  // namespace
}  // namespace imubench

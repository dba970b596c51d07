// The filters of low_pass.hpp against their definitions: A = exp(F Δt) against a numerical
// integration of the ODE, DC gain 1, the analogue Butterworth's |H| (half power at
// f_c = √2/(2π τ)), a step Δt that changes every sample, and the first-order gain in seconds.
#include "imubench/estimator/low_pass.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <limits>

#include "imubench/core/params.hpp"

namespace imubench {
namespace {

/// H(e^{jωΔt}) of s_k = A s_{k−1} + (I − A) e1 x_k, y = e1ᵀ s.
std::complex<double> response(const Butterworth2Coeffs& c, double f_hz, double dt_s) {
  using M = Eigen::Matrix<std::complex<double>, 2, 2>;
  M A;
  A << c.a00, c.a01, c.a10, c.a11;
  const std::complex<double> z1 = std::polar(1.0, -2.0 * kPi * f_hz * dt_s);  // z^-1
  const Eigen::Matrix<std::complex<double>, 2, 1> b = (M::Identity() - A).col(0);
  return (M::Identity() - A * z1).inverse().row(0) * b;
}

TEST(Butterworth2, TransitionMatrixIsTheExponentialOfTheOde) {
  // integrate ÿ = ω²(x − y) − √2 ω ẏ with x = 0 by RK4 in tiny steps, from (1, 0) and (0, 1)
  const double tau = 0.5, dt = 0.01, w = std::sqrt(2.0) / tau;
  const auto f = [&](const Eigen::Vector2d& s) { return Eigen::Vector2d(s(1), -w * w * s(0) - std::sqrt(2.0) * w * s(1)); };
  const Butterworth2Coeffs c = butterworth2(tau, dt);
  const Eigen::Vector2d starts[] = {{1.0, 0.0}, {0.0, 1.0}};
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d s = starts[j];
    const int n = 1000;
    const double h = dt / n;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d k1 = f(s), k2 = f(s + 0.5 * h * k1), k3 = f(s + 0.5 * h * k2), k4 = f(s + h * k3);
      s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const Eigen::Vector2d column = j == 0 ? Eigen::Vector2d(c.a00, c.a10) : Eigen::Vector2d(c.a01, c.a11);
    EXPECT_LT((s - column).norm(), 1e-12) << "column " << j;
  }
}

TEST(Butterworth2, UnitDcGainAndTheAnalogueResponseWellBelowTheSampleRate) {
  for (const double dt : {0.01, 0.0035, 0.001}) {
    for (const double tau : {0.5, 3.0}) {
      const Butterworth2Coeffs c = butterworth2(tau, dt);
      EXPECT_NEAR(std::abs(response(c, 0.0, dt)), 1.0, 1e-12);
      const double w_c = std::sqrt(2.0) / tau, f_c = w_c / (2.0 * kPi);
      EXPECT_NEAR(std::abs(response(c, f_c, dt)), std::sqrt(0.5), 2e-3) << "tau " << tau << " dt " << dt;
      for (const double f : {0.1 * f_c, 0.5 * f_c, 2.0 * f_c}) {
        const std::complex<double> s(0.0, 2.0 * kPi * f);
        const double analogue = std::abs(w_c * w_c / (s * s + std::sqrt(2.0) * w_c * s + w_c * w_c));
        EXPECT_NEAR(std::abs(response(c, f, dt)), analogue, 5e-3) << f;
      }
    }
  }
}

TEST(LowPass2, SettledFilterHoldsItsInputWhateverTheStep) {
  LowPass2<3> lp;
  const Eigen::Vector3d x(1.0, -2.0, 9.81);
  lp.settle(x);
  for (int k = 0; k < 100; ++k) {
    // the magnetometer's step alternates between one and two samples on BROAD: no transient
    ASSERT_LT((lp.step(butterworth2(0.05, k % 2 == 0 ? 0.0035 : 0.007), x) - x).norm(), 1e-12);
  }
}

TEST(LowPass2, AVaryingStepFollowsTheSameContinuousFilter) {
  // a sine through the filter with steps alternating 1x and 2x, against the fixed small step
  const double tau = 0.05;
  const auto x = [](double t) { return Eigen::Matrix<double, 1, 1>(std::sin(2.0 * kPi * 2.0 * t)); };
  LowPass2<1> fine, jittered;
  double t_jit = 0.0, worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double dt = k % 2 == 0 ? 0.0035 : 0.007;
    // hold the input at the middle of the interval for both, so only the stepping differs
    for (int i = 0; i < 70; ++i) fine.step(butterworth2(tau, dt / 70), x(t_jit + dt / 2));
    jittered.step(butterworth2(tau, dt), x(t_jit + dt / 2));
    t_jit += dt;
    worst = std::max(worst, std::abs(fine.y(0) - jittered.y(0)));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(LowPass2, InfiniteTimeConstantHoldsTheOutputAndZeroPassesThrough) {
  LowPass2<1> hold, pass;
  const Eigen::Matrix<double, 1, 1> a(1.0), b(5.0);
  hold.settle(a);
  EXPECT_EQ(hold.step(butterworth2(std::numeric_limits<double>::infinity(), 0.01), b)(0), 1.0);
  EXPECT_EQ(pass.step(butterworth2(0.0, 0.01), b)(0), 5.0);
}

TEST(FirstOrderGain, ReachesOneMinusOneOverEAfterTauAtAnyRate) {
  for (const double dt : {0.01, 0.0035, 0.001}) {
    const double tau = 9.0, k = firstOrderGain(tau, dt);
    double y = 0.0;
    const int n = static_cast<int>(std::lround(tau / dt));
    for (int i = 0; i < n; ++i) y += k * (1.0 - y);
    EXPECT_NEAR(y, 1.0 - std::exp(-n * dt / tau), 1e-12);
    EXPECT_NEAR(y, 1.0 - std::exp(-1.0), 1e-3);
  }
  EXPECT_EQ(firstOrderGain(std::numeric_limits<double>::infinity(), 0.01), 0.0);
  EXPECT_EQ(firstOrderGain(0.0, 0.01), 1.0);
}

}  // namespace
}  // namespace imubench

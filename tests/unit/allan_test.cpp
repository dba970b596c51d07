// Overlapping Allan deviation and its IEEE Std 952 read-offs (allan.hpp), against hand-worked
// values and the closed forms sigma = N / sqrt(tau) (white noise) and K sqrt(tau / 3) (random walk).
#include "imubench/eval/allan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "imubench/core/params.hpp"
#include "imubench/sim/rng.hpp"
#include "imubench/sim/sensor_model.hpp"

namespace imubench::eval {
namespace {

/// The curve point at cluster time tau (the test fails if there is none).
const AllanPoint& at(const std::vector<AllanPoint>& curve, double tau_s) {
  for (const AllanPoint& p : curve)
    if (std::abs(p.tau_s - tau_s) < 1e-9 * tau_s) return p;
  ADD_FAILURE() << "no point at tau = " << tau_s;
  return curve.front();
}

TEST(AllanDeviation, HandWorkedAlternatingSequence) {
  // y = +1, -1, +1, ...: means over m = 1, 3 alternate +-1, +-1/3; over even m they are 0.
  // sigma^2 = 1/2 <(mean_{j+1} - mean_j)^2> = 2 (m = 1), 0 (m = 2, 4), 2/9 (m = 3)
  std::vector<double> y(9);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = k % 2 == 0 ? 1.0 : -1.0;
  const auto curve = overlappingAllanDeviation(y, 0.5, 20);
  ASSERT_EQ(curve.size(), 4u);  // m = 1 .. (9 - 1) / 2
  const double expected_adev[] = {std::sqrt(2.0), 0.0, std::sqrt(2.0) / 3.0, 0.0};
  for (std::size_t i = 0; i < 4; ++i) {
    const double m = static_cast<double>(i + 1);
    EXPECT_DOUBLE_EQ(curve[i].tau_s, 0.5 * m);
    EXPECT_NEAR(curve[i].adev, expected_adev[i], 1e-12) << "m = " << m;
    EXPECT_EQ(curve[i].clusters, 9u - 2u * (i + 1) + 1u);
  }
}

TEST(AllanDeviation, RampGivesTauOverRootTwo) {
  // y_k = a t_k: adjacent means differ by a tau, so sigma = a tau / sqrt(2) for every tau
  const double a = 0.3, dt = 0.1;
  std::vector<double> y(1000);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = 5.0 + a * dt * static_cast<double>(k);
  for (const AllanPoint& p : overlappingAllanDeviation(y, dt))
    EXPECT_NEAR(p.adev, a * p.tau_s / std::sqrt(2.0), 1e-9 * a * p.tau_s) << "tau = " << p.tau_s;
}

TEST(AllanDeviation, LogSpacedDistinctClusterSizes) {
  const std::vector<double> y(1001, 0.0);
  const auto curve = overlappingAllanDeviation(y, 1.0, 10);
  // m = round(10^(k/10)) without repeats, up to (1001 - 1) / 2 = 500:
  // 1, 2, 3, 4, 5, 6, 8, 10, 13, 16, 20, 25, 32, 40, 50, 63, 79, 100, 126, 158, 200, 251, 316, 398
  ASSERT_FALSE(curve.empty());
  EXPECT_DOUBLE_EQ(curve.front().tau_s, 1.0);
  EXPECT_DOUBLE_EQ(curve[6].tau_s, 8.0);
  EXPECT_DOUBLE_EQ(curve.back().tau_s, 398.0);
  EXPECT_EQ(curve.size(), 24u);
  for (std::size_t i = 1; i < curve.size(); ++i) EXPECT_GT(curve[i].tau_s, curve[i - 1].tau_s);
  EXPECT_TRUE(overlappingAllanDeviation(std::vector<double>{1.0, 2.0}, 1.0).empty());
}

TEST(AllanDeviation, WhiteNoiseFollowsMinusHalfSlope) {
  // an hour at 100 Hz of white noise of density N: per-sample sigma = N / sqrt(dt)
  const double N = 2e-3, dt = 0.01;
  sim::Rng rng(11);
  std::vector<double> y(360'000);
  for (double& v : y) v = 0.7 + N / std::sqrt(dt) * rng.gaussian();
  const auto curve = overlappingAllanDeviation(y, dt);
  // relative std of the estimate is about 1 / sqrt(3 n / m): 0.2 % at 0.1 s, 1.1 % at 4 s
  for (double tau : {0.01, 0.1, 1.0, 3.98})
    EXPECT_NEAR(at(curve, tau).adev / (N / std::sqrt(tau)), 1.0, 0.03) << "tau = " << tau;
  const AllanReadOff r = readOffAllan(curve);
  EXPECT_NEAR(r.white_noise_density / N, 1.0, 0.02);
  EXPECT_GT(r.white_noise_points, 10u);
  EXPECT_TRUE(std::isnan(r.rate_random_walk));  // the curve never turns up
  EXPECT_FALSE(r.minimum_is_interior);
}

TEST(AllanDeviation, RandomWalkFollowsPlusHalfSlope) {
  // y_k = y_{k-1} + K sqrt(dt) r_k: sigma = K sqrt(tau / 3) (plus O(1/m^2) from sampling)
  const double K = 1e-3, dt = 0.01;
  sim::Rng rng(12);
  std::vector<double> y(360'000);
  double walk = 0.0;
  for (double& v : y) v = (walk += K * std::sqrt(dt) * rng.gaussian());
  const auto curve = overlappingAllanDeviation(y, dt);
  // relative std about 1 / sqrt(2 n / m): 1.2 % at 1 s, 3.7 % at 10 s
  for (double tau : {0.1, 1.0, 3.16, 10.0})
    EXPECT_NEAR(at(curve, tau).adev / (K * std::sqrt(tau / 3.0)), 1.0, 0.1) << "tau = " << tau;
  const AllanReadOff r = readOffAllan(curve);
  EXPECT_NEAR(r.rate_random_walk / K, 1.0, 0.1);
  EXPECT_TRUE(std::isnan(r.white_noise_density));  // no -1/2 slope anywhere
}

TEST(AllanDeviation, NoUsablePointsGiveNaN) {
  const AllanReadOff r = readOffAllan({});
  EXPECT_TRUE(std::isnan(r.white_noise_density));
  EXPECT_TRUE(std::isnan(r.bias_instability));
  EXPECT_TRUE(std::isnan(r.rate_random_walk));
}

TEST(AllanReadOff, MinimumOfWhitePlusWalkGivesBiasFloor) {
  // the exact curve sigma^2 = N^2 / tau + K^2 tau / 3 has its minimum 2 N K / sqrt(3) at
  // tau_c = sqrt(3) N / K; B is that minimum / sqrt(2 ln 2 / pi)
  const double N = 0.01, K = 1e-4;
  std::vector<AllanPoint> curve;
  for (int k = -20; k <= 40; ++k) {
    const double tau = std::pow(10.0, k / 10.0);
    curve.push_back({tau, std::sqrt(N * N / tau + K * K * tau / 3.0), 1000});
  }
  const AllanReadOff r = readOffAllan(curve);
  const double tau_c = std::sqrt(3.0) * N / K;
  EXPECT_NEAR(std::log10(r.tau_at_min_s), std::log10(tau_c), 0.051);  // nearest grid point
  EXPECT_NEAR(r.bias_instability * std::sqrt(2.0 * std::log(2.0) / kPi) / std::sqrt(2.0 * N * K / std::sqrt(3.0)),
              1.0, 0.01);
  EXPECT_TRUE(r.minimum_is_interior);
  // the fits stay where the other term is below 1/9 of the variance: within 6 % of N and K
  EXPECT_NEAR(r.white_noise_density / N, 1.0, 0.06);
  EXPECT_NEAR(r.rate_random_walk / K, 1.0, 0.06);
}

TEST(AllanReadOff, SensorModelStaticStreamMatchesConfiguredNoise) {
  // three hours at 50 Hz, at rest, level, facing the field: only the noise terms move the readings
  const double dt = 0.02;
  const std::size_t n = 540'000;
  TruthStream truth(n);
  for (std::size_t k = 0; k < n; ++k) {
    truth[k].t_s = dt * static_cast<double>(k);
    truth[k].f_B = Eigen::Vector3d(0.0, 0.0, 9.81);
    truth[k].h_B = Eigen::Vector3d(0.0, 28.0, -46.7);
  }
  sim::SensorParams params;
  params.gyro.noise_density = 7e-3 * kDegToRad;        // 7 mdps/sqrt(Hz), LPMS-B2
  params.gyro.bias_random_walk = 3e-4 * kDegToRad;     // 0.3 mdps/sqrt(s), 65 deg/h/sqrt(h)
  params.gyro.turn_on_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  params.accel.noise_density = 120e-6 * 9.80665;       // 120 ug/sqrt(Hz)
  const ImuStream imu = sim::measure(truth, params, 2024);

  std::vector<double> y(n);
  for (int axis = 0; axis < 6; ++axis) {
    for (std::size_t k = 0; k < n; ++k) y[k] = axis < 3 ? imu[k].gyr_B[axis] : imu[k].acc_B[axis - 3];
    const AllanReadOff r = readOffAllan(overlappingAllanDeviation(y, dt));
    const bool gyro = axis < 3;
    const double N = gyro ? params.gyro.noise_density : params.accel.noise_density;
    std::printf("%s[%d]: N %.4g (configured %.4g), K %.4g (configured %.4g), B %.4g at tau %.4g s\n",
                gyro ? "gyro" : "accel", axis % 3, r.white_noise_density, N, r.rate_random_walk,
                gyro ? params.gyro.bias_random_walk : 0.0, r.bias_instability, r.tau_at_min_s);
    EXPECT_NEAR(r.white_noise_density / N, 1.0, 0.10) << "axis " << axis;
    if (gyro) {
      EXPECT_NEAR(r.rate_random_walk / params.gyro.bias_random_walk, 1.0, 0.30) << "axis " << axis;
      EXPECT_TRUE(r.minimum_is_interior);
      // the floor of white noise plus random walk, sqrt(2 N K / sqrt(3)) at tau_c = sqrt(3) N / K = 40 s
      const double floor = std::sqrt(2.0 * N * params.gyro.bias_random_walk / std::sqrt(3.0));
      EXPECT_NEAR(r.bias_instability * std::sqrt(2.0 * std::log(2.0) / kPi) / floor, 1.0, 0.2) << "axis " << axis;
    }
  }
}

}  // namespace
}  // namespace imubench::eval

// Overlapping Allan deviation and its IEEE Std 952 read-offs (allan.hpp), against hand-worked
// values and the closed forms sigma = N / sqrt(tau) (white noise), K sqrt(tau / 3) (random walk)
// and that of a first-order Gauss-Markov bias (checked against the sampled process summed directly).
#include "imubench/eval/allan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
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

// The closed form of a Gauss-Markov process (allan.hpp) against the exact Allan variance of the
// sampled process, an AR(1) y_k = phi y_(k-1) + w_k of lag covariance sigma^2 phi^|l|, summed
// directly: for means ybar_1, ybar_2 of two adjacent clusters of m samples,
//   sigma_A^2 = Var(ybar) - Cov(ybar_1, ybar_2),
//   Var = sigma^2 / m^2 sum_{|l| < m} (m - |l|) phi^|l|,  Cov = sigma^2 / m^2 sum_{|l| < m} (m - |l|) phi^(m + l).
TEST(GaussMarkovAllan, ClosedFormMatchesTheSampledProcessAndPeaksAt0p617SigmaAt1p89Tc) {
  const double sigma = 2.0, tc = 1.0, dt = 1e-3, phi = std::exp(-dt / tc);
  for (int m : {1, 10, 30, 100, 1000, 1893, 10000, 100000}) {
    double var = 0.0, cov = 0.0;
    for (int l = -(m - 1); l <= m - 1; ++l) {
      const double count = m - std::abs(l);
      var += count * std::pow(phi, std::abs(l));
      cov += count * std::pow(phi, m + l);
    }
    const double md = m;
    const double exact = sigma * std::sqrt((var - cov) / (md * md));
    // a cluster mean of m samples is not the integral: at tau << tau_c the sampled process is a
    // random walk, whose sigma_A^2 is K^2 tau / 3 (1 + 1 / (2 m^2)) (so the continuous form is
    // sqrt(2 / 3) of it at m = 1); beyond that the two agree to O(dt / tau_c)
    const double sampled = 1.0 / std::sqrt(1.0 + 1.0 / (2.0 * md * md));
    EXPECT_NEAR(gaussMarkovAllanDeviation(sigma, tc, md * dt) / exact, sampled, 2e-4) << "m = " << m;
  }
  // the limits: a random walk of K = sigma sqrt(2 / tau_c) at short tau, white noise of
  // N = sigma sqrt(2 tau_c) at long tau
  EXPECT_NEAR(gaussMarkovAllanDeviation(sigma, tc, 1e-4) / (sigma * std::sqrt(2.0 / tc) * std::sqrt(1e-4 / 3.0)), 1.0, 1e-4);
  EXPECT_NEAR(gaussMarkovAllanDeviation(sigma, tc, 1e4) / (sigma * std::sqrt(2.0 * tc) / std::sqrt(1e4)), 1.0, 2e-4);
  // the hump, by a fine grid search
  double best_x = 0.0, best = 0.0;
  for (double x = 0.5; x < 5.0; x += 1e-5) {
    const double a = gaussMarkovAllanDeviation(1.0, 1.0, x);
    if (a > best) best = a, best_x = x;
  }
  EXPECT_NEAR(best_x, kGaussMarkovPeakTauRatio, 1e-4);
  EXPECT_NEAR(best, kGaussMarkovPeakAdevRatio, 1e-5);
}

TEST(GaussMarkovAllan, ReadOffFindsTheHumpOfAnExactCurveWithWhiteNoise) {
  // sigma_A^2 = N^2 / tau + GM^2 on the 10-per-decade grid: the read-off recovers sigma and tau_c
  const double N = 0.01, sigma = 0.05, tc = 3.0;
  std::vector<AllanPoint> curve;
  for (int k = -20; k <= 40; ++k) {
    const double tau = std::pow(10.0, k / 10.0), gm = gaussMarkovAllanDeviation(sigma, tc, tau);
    curve.push_back({tau, std::sqrt(N * N / tau + gm * gm), 1000});
  }
  const AllanReadOff r = readOffAllan(curve);
  EXPECT_NEAR(r.white_noise_density / N, 1.0, 0.02);
  EXPECT_NEAR(r.gauss_markov_sigma / sigma, 1.0, 0.01);
  EXPECT_NEAR(r.gauss_markov_correlation_time_s / tc, 1.0, 0.05);  // a parabola on a flat top
  EXPECT_FALSE(r.minimum_is_interior);  // the long-tau tail falls as white noise of sigma sqrt(2 tau_c)
  // no hump: white noise alone
  std::vector<AllanPoint> white;
  for (int k = -20; k <= 30; ++k) white.push_back({std::pow(10.0, k / 10.0), N / std::sqrt(std::pow(10.0, k / 10.0)), 1000});
  EXPECT_TRUE(std::isnan(readOffAllan(white).gauss_markov_sigma));
}

// The Gauss-Markov bias instability of the sensor model, on a simulated static stream: the
// measured overlapping ADEV follows sqrt(N^2 / tau + GM(tau)^2) and the hump gives back the
// configured sigma and tau_c. One hour at 100 Hz; tau_c of 1 to 4 s keeps the hump and its tail
// well averaged (n / m >= 200 clusters at the hump).
TEST(GaussMarkovAllan, SensorModelBiasInstabilityFollowsTheClosedForm) {
  const double dt = 0.01;
  const std::size_t n = 360'000;
  TruthStream truth(n);
  for (std::size_t k = 0; k < n; ++k) {
    truth[k].t_s = dt * static_cast<double>(k);
    truth[k].f_B = Eigen::Vector3d(0.0, 0.0, 9.81);
    truth[k].h_B = Eigen::Vector3d(0.0, 28.0, -46.7);
  }
  sim::SensorParams params;  // gyro white noise 7 mdps/sqrt(Hz), accelerometer 120 ug/sqrt(Hz)
  params.gyro.bias_instability = Eigen::Vector3d(0.02, 0.03, 0.02) * kDegToRad;
  params.gyro.bias_correlation_time = Eigen::Vector3d(1.0, 2.0, 4.0);
  params.accel.bias_instability = Eigen::Vector3d(3e-3, 2e-3, 4e-3);
  params.accel.bias_correlation_time = Eigen::Vector3d(2.0, 4.0, 1.0);
  const ImuStream imu = sim::measure(truth, params, 77);

  std::vector<double> y(n);
  for (int axis = 0; axis < 6; ++axis) {
    const bool gyro = axis < 3;
    const int i = axis % 3;
    for (std::size_t k = 0; k < n; ++k) y[k] = gyro ? imu[k].gyr_B[i] : imu[k].acc_B[i];
    const auto curve = overlappingAllanDeviation(y, dt);
    const double N = gyro ? params.gyro.noise_density : params.accel.noise_density;
    const double sigma = gyro ? params.gyro.bias_instability[i] : params.accel.bias_instability[i];
    const double tc = gyro ? params.gyro.bias_correlation_time[i] : params.accel.bias_correlation_time[i];
    // relative std of the estimate about 1 / sqrt(n / m): 0.5 % at 0.1 s, 1.7 % at 1 s, 5 % at 10 s,
    // 9 % at 31.6 s; tolerances about twice that
    for (const auto& [tau, tolerance] : {std::pair{0.1, 0.02}, {1.0, 0.04}, {3.98, 0.08}, {10.0, 0.10}, {31.62, 0.18}}) {
      const double gm = gaussMarkovAllanDeviation(sigma, tc, tau);
      EXPECT_NEAR(at(curve, tau).adev / std::sqrt(N * N / tau + gm * gm), 1.0, tolerance)
          << (gyro ? "gyro" : "accel") << "[" << i << "] tau = " << tau;
    }
    const AllanReadOff r = readOffAllan(curve);
    const double to_output = gyro ? kRadToDeg : 1.0;
    std::printf("%s[%d]: N %.4g (configured %.4g), GM sigma %.4g (configured %.4g), tau_c %.3g s (configured %.3g)\n",
                gyro ? "gyro" : "accel", i, to_output * r.white_noise_density, to_output * N,
                to_output * r.gauss_markov_sigma, to_output * sigma, r.gauss_markov_correlation_time_s, tc);
    EXPECT_NEAR(r.white_noise_density / N, 1.0, 0.05) << "axis " << axis;
    EXPECT_NEAR(r.gauss_markov_sigma / sigma, 1.0, 0.10) << "axis " << axis;
    EXPECT_NEAR(r.gauss_markov_correlation_time_s / tc, 1.0, 0.25) << "axis " << axis;
  }
}

}  // namespace
}  // namespace imubench::eval

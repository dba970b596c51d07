// The error terms added to the sensor model (sensor_error_terms.hpp) against their definitions:
// Gauss-Markov bias instability, accelerometer bias walk, scale/misalignment, quantisation,
// saturation with flags, magnetometer misalignment; and that all of them default to off.
#include "imubench/sim/sensor_error_terms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "imubench/sim/rng.hpp"
#include "imubench/sim/sensor_model.hpp"
#include "sensor_test_support.hpp"

namespace imubench::sim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using namespace testing;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The sample interval the sensor model uses: (t_last - t_first) / (n - 1).
double nominalDt(const TruthStream& truth) {
  return (truth.back().t_s - truth.front().t_s) / static_cast<double>(truth.size() - 1);
}

/// The GaussMarkov process at n samples.
std::vector<Vector3d> gaussMarkov(const Vector3d& sigma, const Vector3d& tau_s, double dt_s, std::size_t n,
                                  Rng& rng) {
  GaussMarkov process(sigma, tau_s, dt_s);
  std::vector<Vector3d> b(n);
  for (Vector3d& b_k : b) b_k = process.next(rng);
  return b;
}

/// n samples at 100 Hz with the same omega_B, f_B and h_B throughout.
TruthStream constantTruth(std::size_t n, const Vector3d& omega_B, const Vector3d& f_B,
                          const Vector3d& h_B) {
  TruthStream truth(n);
  for (std::size_t k = 0; k < n; ++k) {
    truth[k].t_s = 0.01 * static_cast<double>(k);
    truth[k].omega_B = omega_B;
    truth[k].f_B = f_B;
    truth[k].h_B = h_B;
  }
  return truth;
}

/// Per-axis variance of non-overlapping increments b[k] - b[k - lag], and their count.
Vector3d incrementVariance(const std::vector<Vector3d>& b, std::size_t lag, double& count) {
  Vector3d sum = Vector3d::Zero(), sum2 = Vector3d::Zero();
  count = 0.0;
  for (std::size_t k = lag; k < b.size(); k += lag, count += 1.0) {
    const Vector3d d = b[k] - b[k - lag];
    sum += d;
    sum2 += d.cwiseProduct(d);
  }
  return sum2 / count - (sum / count).cwiseProduct(sum / count);
}

TEST(GaussMarkov, StationaryVarianceAndLag1AutocorrelationMatchTheDefinition) {
  const double dt = 0.01;
  const std::size_t n = 1'000'000;
  const Vector3d sigma(0.01, 0.5, 2.0), tau(0.05, 0.1, 0.2);
  Rng rng(42);
  const std::vector<Vector3d> b = gaussMarkov(sigma, tau, dt, n, rng);
  ASSERT_EQ(b.size(), n);
  Vector3d sum = Vector3d::Zero(), sum2 = Vector3d::Zero(), lag1 = Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    sum += b[k];
    sum2 += b[k].cwiseProduct(b[k]);
    if (k > 0) lag1 += b[k].cwiseProduct(b[k - 1]);
  }
  const double N = static_cast<double>(n);
  for (int i = 0; i < 3; ++i) {
    const double phi = std::exp(-dt / tau(i));
    const double mean = sum(i) / N;
    const double var = sum2(i) / N - mean * mean;
    const double rho = (lag1(i) / (N - 1.0) - mean * mean) / var;
    // sampling std of an AR(1) variance: sqrt(2 / N * (1 + phi^2) / (1 - phi^2)) (0.7 %..1.4 %);
    // of its lag-1 autocorrelation sqrt((1 - phi^2) / N) (about 4e-4). Bounds at 5 sigma. The
    // Euler forms phi = 1 - dt / tau and drive sqrt(2 dt / tau) miss them by 5e-3 and 5..10 %.
    const double var_tol = 5.0 * std::sqrt(2.0 / N * (1.0 + phi * phi) / (1.0 - phi * phi));
    EXPECT_NEAR(var / (sigma(i) * sigma(i)), 1.0, var_tol) << "axis " << i;
    EXPECT_NEAR(rho, phi, 5.0 * std::sqrt((1.0 - phi * phi) / N)) << "axis " << i;
    EXPECT_NEAR(mean, 0.0, 5.0 * sigma(i) * std::sqrt(2.0 * tau(i) / dt / N)) << "axis " << i;
    RecordProperty("var_over_sigma2_axis" + std::to_string(i), std::to_string(var / (sigma(i) * sigma(i))));
    RecordProperty("rho_minus_phi_axis" + std::to_string(i), std::to_string(rho - phi));
  }
}

TEST(GaussMarkov, VeryLargeTauIsARandomWalkNotWhiteNoise) {
  // for lag L with L dt << tau, Var(b_k+L - b_k) = 2 sigma^2 (1 - phi^L) ~= L dt q^2 with
  // q = sigma sqrt(2 / tau): linear in time, a random walk. White noise of std sigma would give
  // 2 sigma^2 at every lag, 10^5 times more here.
  const double dt = 0.01, tau = 1e7;
  const std::size_t n = 1'000'000;
  const Vector3d sigma(1.0, 0.1, 3.0);
  Rng rng(7);
  const std::vector<Vector3d> b = gaussMarkov(sigma, Vector3d::Constant(tau), dt, n, rng);
  for (const std::size_t lag : {std::size_t{1}, std::size_t{10}, std::size_t{1000}}) {
    double count = 0.0;
    const Vector3d var = incrementVariance(b, lag, count);
    const double tol = 5.0 * std::sqrt(2.0 / count);  // 2.2 % (lag 10) .. 22 % (lag 1000)
    for (int i = 0; i < 3; ++i) {
      const double q2 = 2.0 * sigma(i) * sigma(i) / tau;
      EXPECT_NEAR(var(i) / (static_cast<double>(lag) * dt * q2), 1.0, tol)
          << "lag " << lag << " axis " << i;
    }
  }
  // consecutive values nearly equal: lag-1 autocorrelation e^(-1e-9), not 0 as for white noise
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 1; k < n; ++k) {
    sxy += b[k](0) * b[k - 1](0);
    sxx += b[k - 1](0) * b[k - 1](0);
  }
  EXPECT_GT(sxy / sxx, 0.999);
}

TEST(GaussMarkov, InfiniteTauIsTheLimitAConstantBiasDrawnOnce) {
  Rng rng(3);
  const Vector3d sigma(0.1, 0.2, 0.3);
  const std::vector<Vector3d> b = gaussMarkov(sigma, Vector3d::Constant(kInf), 0.01, 1000, rng);
  Rng first(3);
  EXPECT_TRUE(sameBits(b[0], sigma.cwiseProduct(gaussian3(first))));
  for (const Vector3d& b_k : b) ASSERT_TRUE(sameBits(b_k, b[0]));
}

TEST(GaussMarkov, AddsToTheGyroAndAccelBiasFromTheirOwnStreams) {
  const std::size_t n = 2'000;
  const TruthStream truth = makeTruth(n, 100.0);
  const double dt = nominalDt(truth);
  SensorParams p = noiseFree();
  p.gyro.turn_on_bias = Vector3d(0.01, -0.02, 0.03);
  p.gyro.bias_instability = Vector3d(0.002, 0.0, 0.004);  // y axis off
  p.gyro.bias_correlation_time = Vector3d(5.0, 5.0, 50.0);
  p.accel.bias = Vector3d(0.1, 0.2, -0.3);
  p.accel.bias_instability = Vector3d(0.01, 0.02, 0.03);
  p.accel.bias_correlation_time = Vector3d(1.0, 2.0, 3.0);
  SensorTruth st;
  const ImuStream imu = measure(truth, p, 99, &st);
  Rng gyro_rng(deriveSeed(99, Channel::kGyroBiasInstability));
  Rng accel_rng(deriveSeed(99, Channel::kAccelBiasInstability));
  const auto g_g = gaussMarkov(p.gyro.bias_instability, p.gyro.bias_correlation_time, dt, n, gyro_rng);
  const auto g_a = gaussMarkov(p.accel.bias_instability, p.accel.bias_correlation_time, dt, n, accel_rng);
  ASSERT_EQ(st.gyro_bias_B.size(), n);
  ASSERT_EQ(st.accel_bias_series_B.size(), n);
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_TRUE(sameBits(st.gyro_bias_B[k], p.gyro.turn_on_bias + g_g[k])) << k;
    EXPECT_TRUE(sameBits(st.accel_bias_series_B[k], p.accel.bias + g_a[k])) << k;
    EXPECT_TRUE(sameBits(imu[k].gyr_B, truth[k].omega_B + st.gyro_bias_B[k])) << k;
    EXPECT_TRUE(sameBits(imu[k].acc_B, truth[k].f_B + st.accel_bias_series_B[k])) << k;
    EXPECT_EQ(st.gyro_bias_B[k](1), p.gyro.turn_on_bias(1)) << k;
  }
  EXPECT_GT(std::abs(g_g[n - 1](2)), 0.0);
}

TEST(AccelBiasRandomWalk, IncrementVarianceIsQSquaredDtPerAxis) {
  const double dt = 0.01;
  const std::size_t n = 100'001;
  const TruthStream truth = makeTruth(n, 100.0);
  SensorParams p = noiseFree();
  p.accel.bias = Vector3d(0.05, 0.0, -0.05);
  p.accel.bias_random_walk = Vector3d(1e-3, 2e-3, 4e-3);
  SensorTruth st;
  const ImuStream imu = measure(truth, p, 11, &st);
  ASSERT_EQ(st.accel_bias_series_B.size(), n);
  EXPECT_TRUE(sameBits(st.accel_bias_series_B[0], p.accel.bias));
  EXPECT_TRUE(sameBits(st.accel_bias_B, p.accel.bias));
  for (const std::size_t lag : {std::size_t{1}, std::size_t{100}}) {
    double count = 0.0;
    const Vector3d var = incrementVariance(st.accel_bias_series_B, lag, count);
    for (int i = 0; i < 3; ++i) {
      const double q = p.accel.bias_random_walk(i);
      EXPECT_NEAR(var(i) / (static_cast<double>(lag) * q * q * dt), 1.0, 5.0 * std::sqrt(2.0 / count))
          << "lag " << lag << " axis " << i;
    }
  }
  for (std::size_t k = 0; k < n; k += 997) {
    EXPECT_TRUE(sameBits(imu[k].acc_B, truth[k].f_B + st.accel_bias_series_B[k])) << k;
  }
}

TEST(ScaleMisalignment, HandWorkedCaseAppliedExactlyOnce) {
  Matrix3d M;
  M << 0.01, 0.002, -0.003,
       0.001, -0.02, 0.004,
       0.0, 0.005, 0.03;
  const Vector3d x(1.0, 2.0, 3.0);
  // (I + M) x = (1.01 + 0.004 - 0.009, 0.001 + 1.96 + 0.012, 0 + 0.01 + 3.09)
  const Vector3d expected(1.005, 1.973, 3.1);
  EXPECT_LT((applyScaleMisalignment(M, x) - expected).norm(), 1e-14);

  SensorParams p = noiseFree();
  p.gyro.scale_misalignment = M;
  p.accel.scale_misalignment = M;
  p.accel.bias = Vector3d(0.1, 0.0, -0.2);  // added after the scaling, not scaled itself
  SensorTruth st;
  const ImuStream imu = measure(constantTruth(5, x, x, Vector3d(20.0, 0.0, -45.0)), p, 1, &st);
  for (const ImuSample& s : imu) {
    EXPECT_LT((s.gyr_B - expected).norm(), 1e-14);
    EXPECT_LT((s.acc_B - Vector3d(1.105, 1.973, 2.9)).norm(), 1e-14);
    // applied twice, (I + M)^2 x, would be about 0.01 off
    EXPECT_GT((s.gyr_B - (Matrix3d::Identity() + M) * expected).norm(), 0.01);
  }
  EXPECT_EQ(st.gyro_scale_misalignment, M);
  EXPECT_EQ(st.accel_scale_misalignment, M);
  // off: the input comes back bit for bit, negative zeros included
  const Vector3d signed_zeros(-0.0, 0.0, -1.5);
  EXPECT_TRUE(sameBits(applyScaleMisalignment(Matrix3d::Zero(), signed_zeros), signed_zeros));
}

TEST(Quantisation, ReadingsAreMultiplesOfTheLsbWithinHalfAnLsb) {
  const std::size_t n = 20'000;
  const TruthStream truth = makeTruth(n, 100.0);
  SensorParams analog = allTermsOn();  // white noise on, so the readings cover many steps
  SensorParams digital = analog;
  digital.gyro.lsb = Vector3d(0.01, 0.02, 0.05) * kDegToRad;
  digital.accel.lsb = Vector3d(0.001, 0.002, 0.004);
  digital.mag.lsb = Vector3d(0.15, 0.3, 0.6);
  const ImuStream a = measure(truth, analog, 5);
  const ImuStream d = measure(truth, digital, 5);
  const Vector3d ImuSample::*sensors[3] = {&ImuSample::gyr_B, &ImuSample::acc_B, &ImuSample::mag_B};
  const Vector3d lsbs[3] = {digital.gyro.lsb, digital.accel.lsb, digital.mag.lsb};
  for (int s = 0; s < 3; ++s) {
    for (int i = 0; i < 3; ++i) {
      const double lsb = lsbs[s](i);
      double max_err = 0.0, sum_err = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const double y = (d[k].*sensors[s])(i), x = (a[k].*sensors[s])(i);
        const double steps = y / lsb;
        ASSERT_NEAR(steps, std::round(steps), 1e-9 * (1.0 + std::abs(steps))) << s << i << " " << k;
        ASSERT_LE(std::abs(y - x), 0.5 * lsb * (1.0 + 1e-12)) << s << i << " " << k;
        max_err = std::max(max_err, std::abs(y - x));
        sum_err += y - x;
      }
      // rounding (not truncation): errors reach almost lsb/2 and average to about 0
      EXPECT_GT(max_err, 0.45 * lsb) << s << i;
      EXPECT_LT(std::abs(sum_err / static_cast<double>(n)), 0.05 * lsb) << s << i;
    }
  }
  EXPECT_EQ(quantise(Vector3d(0.26, -0.26, 0.25), Vector3d(0.5, 0.0, 0.5)), Vector3d(0.5, -0.26, 0.5));
}

TEST(Saturation, ClampsAtTheRangeAndFlagsExactlyThoseSamples) {
  const std::size_t n = 4'000;
  TruthStream truth = makeTruth(n, 100.0);
  for (std::size_t k = 0; k < n; ++k) truth[k].omega_B.x() = 3.0 * std::sin(0.01 * static_cast<double>(k));
  SensorParams analog = allTermsOn();
  SensorParams limited = analog;
  limited.gyro.range = Vector3d(2.0, 0.0, 5.0);      // y unlimited
  limited.accel.range = Vector3d(0.3, 1.0, 50.0);
  limited.mag.range = Vector3d(30.0, kInf, 60.0);    // x of W h + V spans about 2.6..47.4 uT
  SensorTruth st;
  const ImuStream a = measure(truth, analog, 9);
  const ImuStream d = measure(truth, limited, 9, &st);
  ASSERT_EQ(st.saturated.size(), n);
  const Vector3d ImuSample::*sensors[3] = {&ImuSample::gyr_B, &ImuSample::acc_B, &ImuSample::mag_B};
  const Vector3d ranges[3] = {limited.gyro.range, limited.accel.range, limited.mag.range};
  const std::uint8_t bits[3] = {kSaturatedGyro, kSaturatedAccel, kSaturatedMag};
  for (int s = 0; s < 3; ++s) {
    int flagged = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Vector3d x = a[k].*sensors[s], y = d[k].*sensors[s];
      bool over = false;
      for (int i = 0; i < 3; ++i) {
        const bool limited_axis = ranges[s](i) > 0.0 && std::isfinite(ranges[s](i));
        if (limited_axis && std::abs(x(i)) > ranges[s](i)) {
          over = true;
          ASSERT_EQ(y(i), std::copysign(ranges[s](i), x(i))) << s << i << " " << k;
        } else {
          ASSERT_EQ(y(i), x(i)) << s << i << " " << k;
        }
      }
      ASSERT_EQ((st.saturated[k] & bits[s]) != 0, over) << s << " " << k;
      flagged += over;
    }
    EXPECT_GT(flagged, 100) << s;
    EXPECT_LT(flagged, static_cast<int>(n) - 100) << s;
    RecordProperty("flagged_" + std::to_string(s), flagged);
  }
  // default: no term limits anything, every flag is 0
  SensorTruth st_default;
  measure(truth, analog, 9, &st_default);
  ASSERT_EQ(st_default.saturated.size(), n);
  for (const std::uint8_t f : st_default.saturated) ASSERT_EQ(f, 0);
}

TEST(Saturation, WithQuantisationASaturatedAxisReadsExactlyTheRange) {
  Vector3d x(2.34, -7.0, 0.5);
  EXPECT_TRUE(digitise(x, Vector3d(0.25, 0.25, 0.25), Vector3d(2.0, 2.0, 0.0)));
  EXPECT_EQ(x, Vector3d(2.0, -2.0, 0.5));
  Vector3d inside(1.9, -1.6, 0.1);
  EXPECT_FALSE(digitise(inside, Vector3d(0.25, 0.25, 0.0), Vector3d(2.0, 2.0, 2.0)));
  EXPECT_EQ(inside, Vector3d(2.0, -1.5, 0.1));  // 1.9 rounds to 2.0 = range: not clamped
}

TEST(MagMisalignment, HandWorkedRotationAppliedBeforeW) {
  SensorParams p = noiseFree();
  p.mag.soft_iron = nonSymmetricW();
  p.mag.hard_iron = Vector3d(5.0, -3.0, 2.0);
  p.mag.misalignment = Vector3d(0.0, 0.0, 90.0 * kDegToRad);
  SensorTruth st;
  const ImuStream imu = measure(constantTruth(3, Vector3d::Zero(), Vector3d::Zero(),
                                              Vector3d(10.0, 20.0, -40.0)), p, 1, &st);
  // R_z(90) h = (-20, 10, -40); W of that = (-22 + 2, 2 + 9 - 2, -6 - 48) = (-20, 9, -54); + V
  for (const ImuSample& s : imu) {
    EXPECT_LT((s.mag_B - Vector3d(-15.0, 6.0, -52.0)).norm(), 1e-12) << s.mag_B.transpose();
    // the other order, R W h + V = R (15, 15, -45) + V = (-10, 12, -43), is far away
    EXPECT_GT((s.mag_B - Vector3d(-10.0, 12.0, -43.0)).norm(), 5.0);
  }
  Matrix3d R_z;
  R_z << 0, -1, 0,
         1, 0, 0,
         0, 0, 1;
  EXPECT_LT((st.mag_misalignment_R - R_z).norm(), 1e-15);
  // a small general rotation is proper orthogonal and turns about its own axis
  const Vector3d phi = Vector3d(1.0, -2.0, 0.5) * kDegToRad;
  const Matrix3d R = misalignmentRotation(phi);
  EXPECT_LT((R.transpose() * R - Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_LT((R * phi - phi).norm(), 1e-16);
}

TEST(SensorErrorTerms, EachNewTermChangesOnlyItsOwnSensor) {
  const TruthStream truth = makeTruth(2'000, 100.0);
  const SensorParams base = allTermsOn();
  const ImuStream ref = measure(truth, base, 1234);

  SensorParams gyro_terms = base;
  gyro_terms.gyro.bias_instability = Vector3d::Constant(0.01);
  gyro_terms.gyro.scale_misalignment(0, 1) = 0.01;
  gyro_terms.gyro.lsb = Vector3d::Constant(1e-3);
  SensorParams accel_terms = base;
  accel_terms.accel.bias_random_walk = Vector3d::Constant(0.01);
  accel_terms.accel.bias_instability = Vector3d::Constant(0.05);
  accel_terms.accel.range = Vector3d::Constant(9.0);
  SensorParams mag_terms = base;
  mag_terms.mag.misalignment = Vector3d(0.01, 0.02, -0.03);
  mag_terms.mag.lsb = Vector3d::Constant(0.3);
  const ImuStream g = measure(truth, gyro_terms, 1234);
  const ImuStream a = measure(truth, accel_terms, 1234);
  const ImuStream m = measure(truth, mag_terms, 1234);

  int g_changed = 0, a_changed = 0, m_changed = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ASSERT_TRUE(sameBits(g[k].acc_B, ref[k].acc_B) && sameBits(g[k].mag_B, ref[k].mag_B)) << k;
    ASSERT_TRUE(sameBits(a[k].gyr_B, ref[k].gyr_B) && sameBits(a[k].mag_B, ref[k].mag_B)) << k;
    ASSERT_TRUE(sameBits(m[k].gyr_B, ref[k].gyr_B) && sameBits(m[k].acc_B, ref[k].acc_B)) << k;
    g_changed += !sameBits(g[k].gyr_B, ref[k].gyr_B);
    a_changed += !sameBits(a[k].acc_B, ref[k].acc_B);
    m_changed += !sameBits(m[k].mag_B, ref[k].mag_B);
  }
  EXPECT_EQ(g_changed, static_cast<int>(truth.size()));
  EXPECT_EQ(a_changed, static_cast<int>(truth.size()));
  EXPECT_EQ(m_changed, static_cast<int>(truth.size()));

  // the gyro's white noise stream is untouched by the instability: the difference is g_k alone
  SensorParams only_gm = base;
  only_gm.gyro.bias_instability = Vector3d(0.01, 0.02, 0.03);
  SensorTruth st_ref, st_gm;
  measure(truth, base, 1234, &st_ref);
  const ImuStream gm = measure(truth, only_gm, 1234, &st_gm);
  Rng rng(deriveSeed(1234, Channel::kGyroBiasInstability));
  const auto g_k = gaussMarkov(only_gm.gyro.bias_instability, only_gm.gyro.bias_correlation_time,
                               nominalDt(truth), truth.size(), rng);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    ASSERT_LT((gm[k].gyr_B - ref[k].gyr_B - g_k[k]).norm(), 1e-15) << k;
  }
}

TEST(SensorErrorTerms, DefaultsReproduceTheModelBeforeTheseTermsBitForBit) {
  // printed with %a from the sensor model before the terms of this file were added
  // (same truth, allTermsOn(), seed 1234)
  struct Golden {
    std::size_t k;
    Vector3d gyr_B, acc_B, mag_B;
  };
  const Golden golden[] = {
      {0, {0x1.69256e419b45bp-7, -0x1.c9f8b4ef1cd72p-3, 0x1.38851ac78b8fep-2},
       {0x1.b89d20156bdf8p-5, 0x1.584947e8230a7p-4, 0x1.3baa524f48f95p+3},
       {0x1.79231c64a5237p+5, -0x1.6581dd888f1ddp+5, -0x1.07876619d5a98p+5}},
      {1, {0x1.c7d760c6cd36ep-7, -0x1.c98a153de9156p-3, 0x1.3806bd424500cp-2},
       {0x1.fa2b375595113p-5, 0x1.817727552a752p-4, 0x1.3c3e016a356fdp+3},
       {0x1.77b3be294a1fbp+5, -0x1.63fcbd06c09e5p+5, -0x1.073442d11307ap+5}},
      {2, {0x1.e22d61ed6363fp-7, -0x1.c7b05365f994dp-3, 0x1.390e82cc99262p-2},
       {0x1.5d9988a7b718p-4, 0x1.c8d8c64ee0e6ap-4, 0x1.3ba2b228a7c12p+3},
       {0x1.7b463941895acp+5, -0x1.5c3b5e71ecc83p+5, -0x1.07785ac0ec92p+5}},
      {49, {0x1.dcb36498684d1p-5, -0x1.c5535a43449b1p-3, 0x1.2f9da550195c1p-2},
       {0x1.e52e82fb74f79p-2, 0x1.b86843e1de1ddp-4, 0x1.3c4b1d3074443p+3},
       {0x1.75f180a3ca1acp+5, -0x1.1d4d2fa3c1c8ap+5, -0x1.14d233ace3f62p+5}},
  };
  SensorTruth st;
  const ImuStream imu = measure(makeTruth(50, 100.0), allTermsOn(), 1234, &st);
  for (const Golden& g : golden) {
    EXPECT_TRUE(sameBits(imu[g.k].gyr_B, g.gyr_B)) << g.k;
    EXPECT_TRUE(sameBits(imu[g.k].acc_B, g.acc_B)) << g.k;
    EXPECT_TRUE(sameBits(imu[g.k].mag_B, g.mag_B)) << g.k;
  }
  EXPECT_TRUE(sameBits(st.gyro_bias_B[49],
                       Vector3d(0x1.7e67b53e3ba06p-7, -0x1.6b62f776b3a6ep-6, 0x1.8b66e2906eb0ap-8)));
}

std::vector<std::string> validationErrors(const SensorParams& p) {
  std::vector<std::string> errors;
  p.gyro.validate("sensor.gyro", errors);
  p.accel.validate("sensor.accel", errors);
  p.mag.validate("sensor.mag", errors);
  return errors;
}

TEST(SensorErrorTermsValidate, DefaultsAndAGeneralConfigurationAreValid) {
  EXPECT_TRUE(validationErrors(SensorParams{}).empty());
  SensorParams p = allTermsOn();
  p.gyro.bias_instability = Vector3d::Constant(1e-3);
  p.gyro.bias_correlation_time = Vector3d(1.0, 1e9, kInf);  // infinity is the limit, allowed here
  p.gyro.scale_misalignment << 0.01, 0.002, 0.0, -0.001, 0.02, 0.003, 0.0, 0.0, -0.01;
  p.gyro.lsb = Vector3d::Constant(1e-4);
  p.gyro.range = Vector3d::Constant(35.0);
  p.mag.lsb = Vector3d::Constant(0.3);
  p.mag.range = Vector3d(0.3, 0.0, 4900.0);  // range = lsb is the smallest allowed
  const auto errors = validationErrors(p);
  EXPECT_TRUE(errors.empty()) << errors.front();
}

TEST(SensorErrorTermsValidate, RejectsNonPositiveCorrelationTimeNamingTheKey) {
  SensorParams p;
  p.gyro.bias_correlation_time(1) = -1.0;
  p.accel.bias_correlation_time(2) = 0.0;
  const auto errors = validationErrors(p);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_TRUE(contains(errors[0], "sensor.gyro.bias_correlation_time_s[1] = -1: must be > 0 (s)"))
      << errors[0];
  EXPECT_TRUE(contains(errors[1], "sensor.accel.bias_correlation_time_s[2] = 0: must be > 0 (s)"))
      << errors[1];
}

TEST(SensorErrorTermsValidate, RejectsScaleMisalignmentThatMakesIPlusMSingular) {
  SensorParams p;
  p.accel.scale_misalignment.diagonal().setConstant(-1.0);  // I + M = 0
  p.gyro.scale_misalignment(2, 2) = std::numeric_limits<double>::quiet_NaN();
  const auto errors = validationErrors(p);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_TRUE(contains(errors[0], "sensor.gyro.scale_misalignment[2][2] = nan: must be a finite"))
      << errors[0];
  EXPECT_TRUE(contains(errors[1], "sensor.accel.scale_misalignment = [[-1, 0, 0]")) << errors[1];
  EXPECT_TRUE(contains(errors[1], "I + M has det = 0")) << errors[1];
  EXPECT_TRUE(contains(errors[1], "|det| >= 1e-06 and condition number <= 1e+06")) << errors[1];
}

TEST(SensorErrorTermsValidate, RejectsARangeBelowOneLsbInTheUnitsOfTheKeys) {
  SensorParams p;
  p.gyro.lsb = Vector3d::Constant(0.5 * kDegToRad);
  p.gyro.range = Vector3d(0.25, 0.0, 1.0) * kDegToRad;
  p.mag.lsb = Vector3d(0.0, 0.5, 0.0);
  p.mag.range = Vector3d(0.1, 0.1, 0.1);  // x, z: no lsb, fine
  const auto errors = validationErrors(p);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_TRUE(contains(errors[0], "sensor.gyro.range_dps[0] = 0.25: must be 0 (off) or >= lsb_dps[0] = 0.5"))
      << errors[0];
  EXPECT_TRUE(contains(errors[1], "sensor.mag.range_uT[1] = 0.1: must be 0 (off) or >= lsb_uT[1] = 0.5"))
      << errors[1];
}

}  // namespace
}  // namespace imubench::sim

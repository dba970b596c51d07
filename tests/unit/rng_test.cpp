// The project's own random numbers: fixed algorithms, pinned bits, right distribution.
#include "imubench/sim/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace imubench::sim {
namespace {

constexpr int kSamples = 1'000'000;

TEST(Rng, Splitmix64MatchesReferenceVectors) {
  // published outputs of the reference splitmix64.c
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
  state = 1234567;
  EXPECT_EQ(splitmix64(state), 6457827717110365317ULL);
  EXPECT_EQ(splitmix64(state), 3203168211198807973ULL);
  EXPECT_EQ(splitmix64(state), 9817491932198370423ULL);
}

TEST(Rng, Xoshiro256StarStarMatchesReferenceVectors) {
  // published outputs of the reference xoshiro256starstar.c started from state {1, 2, 3, 4}
  Rng rng = Rng::fromState({1, 2, 3, 4});
  EXPECT_EQ(rng.next(), 11520ULL);
  EXPECT_EQ(rng.next(), 0ULL);
  EXPECT_EQ(rng.next(), 1509978240ULL);
  EXPECT_EQ(rng.next(), 1215971899390074240ULL);
}

TEST(Rng, SeededStreamIsPinned) {
  // golden values of this project's seeding (splitmix64 -> xoshiro256**) and of deriveSeed:
  // a change here changes every simulated run, so it must be deliberate
  Rng rng(42);
  EXPECT_EQ(rng.next(), 1546998764402558742ULL);
  EXPECT_EQ(rng.next(), 6990951692964543102ULL);
  EXPECT_EQ(deriveSeed(42, Channel::kGyroNoise), 11018229260263075945ULL);
  EXPECT_EQ(deriveSeed(0, Channel::kMagNoise), 8876862756449407321ULL);
  Rng g(7);
  EXPECT_EQ(g.gaussian(), 0x1.edc0d635eea0cp-1);
  EXPECT_EQ(g.gaussian(), -0x1.1052212a30fdfp+0);
}

TEST(Rng, SameSeedSameSequenceOtherSeedOtherSequence) {
  Rng a(2024), b(2024), c(2025);
  int equal_to_c = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next();
    ASSERT_EQ(x, b.next()) << "at draw " << i;
    equal_to_c += x == c.next();
  }
  EXPECT_EQ(equal_to_c, 0);
  Rng d(99), e(99);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(d.gaussian(), e.gaussian()) << "at draw " << i;
}

TEST(Rng, DeriveSeedGivesDistinctStreamsPerSeedAndChannel) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t s = 0; s < 100; ++s) {
    for (std::uint64_t ch = 1; ch <= 16; ++ch) seeds.insert(deriveSeed(s, ch));
  }
  EXPECT_EQ(seeds.size(), 1600u);
  // the same pair always gives the same seed
  EXPECT_EQ(deriveSeed(5, Channel::kAccelNoise), deriveSeed(5, 4));
  // streams of neighbouring channels are uncorrelated: |r| < 5 / sqrt(N)
  Rng gyro(deriveSeed(1, Channel::kGyroNoise)), accel(deriveSeed(1, Channel::kGyroBiasWalk));
  const int n = 200'000;
  double sxy = 0.0;
  for (int i = 0; i < n; ++i) sxy += gyro.gaussian() * accel.gaussian();
  EXPECT_LT(std::abs(sxy / n), 5.0 / std::sqrt(n));
}

TEST(Rng, UniformIsOnHalfOpenUnitIntervalWithUniformMoments) {
  Rng rng(11);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  // mean 1/2 (std 1/sqrt(12 N)), E[u^2] = 1/3 (std sqrt(4/45 / N)); bounds at 5 sigma
  EXPECT_NEAR(sum / kSamples, 0.5, 5.0 / std::sqrt(12.0 * kSamples));
  EXPECT_NEAR(sum2 / kSamples, 1.0 / 3.0, 5.0 * std::sqrt(4.0 / 45.0 / kSamples));
}

std::vector<double> gaussianSamples(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<double> x(n);
  for (double& v : x) v = rng.gaussian();
  return x;
}

TEST(Rng, GaussianMomentsMatchStandardNormal) {
  const std::vector<double> x = gaussianSamples(3, kSamples);
  double m1 = 0.0;
  for (double v : x) m1 += v;
  m1 /= kSamples;
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double v : x) {
    const double d = v - m1, d2 = d * d;
    m2 += d2;
    m3 += d2 * d;
    m4 += d2 * d2;
  }
  m2 /= kSamples;
  m3 /= kSamples;
  m4 /= kSamples;
  // 5-sigma bounds from the sampling std of each statistic for N(0, 1):
  // mean 1/sqrt(N), variance sqrt(2/N), skewness sqrt(6/N), kurtosis sqrt(24/N)
  const double n = kSamples;
  EXPECT_NEAR(m1, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(m2, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m3 / std::pow(m2, 1.5), 0.0, 5.0 * std::sqrt(6.0 / n));
  EXPECT_NEAR(m4 / (m2 * m2), 3.0, 5.0 * std::sqrt(24.0 / n));
}

TEST(Rng, GaussianPassesKolmogorovSmirnovAgainstNormalCdf) {
  std::vector<double> x = gaussianSamples(5, kSamples);
  std::sort(x.begin(), x.end());
  const double n = kSamples;
  double d_max = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double cdf = 0.5 * std::erfc(-x[i] / std::sqrt(2.0));
    d_max = std::max({d_max, cdf - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - cdf});
  }
  // Kolmogorov critical value at significance 0.001: 1.949 / sqrt(N)
  EXPECT_LT(d_max, 1.949 / std::sqrt(n));
  RecordProperty("ks_d_sqrt_n", std::to_string(d_max * std::sqrt(n)));
}

TEST(Rng, GaussianTailFractionsMatchNormal) {
  // fractions beyond 1, 2, 3 sigma: 0.317311, 0.0455003, 0.0026998 (two-sided)
  const std::vector<double> x = gaussianSamples(9, kSamples);
  const double expected[3] = {0.317311, 0.0455003, 0.0026998};
  for (int s = 1; s <= 3; ++s) {
    const double p = expected[s - 1];
    const auto count = std::count_if(x.begin(), x.end(), [s](double v) { return std::abs(v) > s; });
    const double frac = static_cast<double>(count) / kSamples;
    EXPECT_NEAR(frac, p, 5.0 * std::sqrt(p * (1.0 - p) / kSamples)) << "beyond " << s << " sigma";
  }
}

}  // namespace
}  // namespace imubench::sim

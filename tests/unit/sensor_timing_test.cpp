// Timing of the sensor stream against its definitions (sensor_timing.hpp): the magnetometer's own
// rate (held readings) and latency, timestamp jitter and dropped samples.
#include "imubench/sim/sensor_timing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "imubench/sim/sensor_model.hpp"
#include "sensor_test_support.hpp"

namespace imubench::sim {
namespace {

using Eigen::Vector3d;
using namespace testing;

/// Indices k > 0 at which the magnetometer reading differs in any bit from the one before.
std::vector<std::size_t> magChanges(const ImuStream& imu) {
  std::vector<std::size_t> changes;
  for (std::size_t k = 1; k < imu.size(); ++k) {
    if (!sameBits(imu[k].mag_B, imu[k - 1].mag_B)) changes.push_back(k);
  }
  return changes;
}

TEST(MagRate, ReadingsAreHeldBitForBitAndChangeExactlyAtTheirInstants) {
  const TruthStream truth = makeTruth(1000, 100.0);
  SensorParams p;  // default noise: every reading differs from the last
  p.timing.mag_rate_hz = 25.0;
  const ImuStream imu = measure(truth, p, 3);
  // 25 Hz on a 100 Hz grid: a new reading at every 4th sample, held (same bits) in between
  const std::vector<std::size_t> changes = magChanges(imu);
  ASSERT_EQ(changes.size(), 249u);  // readings at k = 4, 8, ..., 996
  for (std::size_t i = 0; i < changes.size(); ++i) EXPECT_EQ(changes[i], 4 * (i + 1));
  // the gyro and accelerometer are still at every sample
  for (std::size_t k = 1; k < 10; ++k) EXPECT_FALSE(sameBits(imu[k].gyr_B, imu[k - 1].gyr_B));
}

TEST(MagRate, OnlyTheLatchSamplesCarryAFreshMagnetometerBit) {
  const TruthStream truth = makeTruth(100, 100.0);
  SensorParams p;
  p.timing.mag_rate_hz = 25.0;
  const ImuStream imu = measure(truth, p, 3);
  for (std::size_t k = 0; k < imu.size(); ++k) {
    // readings at k = 0, 4, 8, ...; gyro and accelerometer are new at every sample
    EXPECT_EQ(imu[k].fresh, k % 4 == 0 ? kAllFresh : (kGyrFresh | kAccFresh)) << k;
  }
  const ImuStream every = measure(truth, SensorParams{}, 3);
  for (const auto& s : every) EXPECT_EQ(s.fresh, kAllFresh);
}

TEST(MagRate, AReadingWhoseLatchSampleWasDroppedIsFreshAtTheNextKeptSample) {
  const TruthStream truth = makeTruth(4000, 100.0);
  SensorParams p;
  p.timing.mag_rate_hz = 25.0;
  p.timing.drop_probability = 0.3;
  SensorTruth st;
  const ImuStream imu = measure(truth, p, 5, &st);
  // fresh exactly where the reading differs from the previous kept sample's
  std::size_t fresh = 0;
  for (std::size_t k = 1; k < imu.size(); ++k) {
    const bool changed = !sameBits(imu[k].mag_B, imu[k - 1].mag_B);
    EXPECT_EQ((imu[k].fresh & kMagFresh) != 0, changed) << k;
    fresh += changed ? 1 : 0;
  }
  EXPECT_GT(fresh, 900u);  // about 1000 readings, a few lost with all of their samples
}

TEST(MagRate, NonDividingRateLatchesAtTheFirstSampleAtOrAfterEachInstant) {
  // 30 Hz on a 100 Hz grid: reading j at t = j / 30 s goes to sample ceil(10 j / 3):
  // j = 1..7 -> 4, 7, 10, 14, 17, 20, 24
  const TruthStream truth = makeTruth(25, 100.0);
  MagLatch latches(truth.front().t_s, 30.0);
  std::vector<bool> latch(truth.size());
  std::vector<std::size_t> at;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    latch[k] = latches.next(truth[k].t_s);
    if (latch[k]) at.push_back(k);
  }
  EXPECT_EQ(at, (std::vector<std::size_t>{0, 4, 7, 10, 14, 17, 20, 24}));
  // noise-free with W = I, V = 0: each held reading is exactly the field at its latch sample
  SensorParams p = noiseFree();
  p.timing.mag_rate_hz = 30.0;
  const ImuStream imu = measure(truth, p, 3);
  std::size_t latched = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (latch[k]) latched = k;
    EXPECT_TRUE(sameBits(imu[k].mag_B, truth[latched].h_B)) << k;
  }
}

TEST(MagRate, WhiteNoiseStdIsTheDensityTimesTheSqrtOfTheMagRate) {
  const TruthStream truth = makeTruth(40'000, 100.0);
  SensorParams p = noiseFree();
  p.mag.noise_density = 0.03;  // uT/sqrt(Hz): 0.15 uT per reading at 25 Hz (0.3 at 100 Hz)
  p.timing.mag_rate_hz = 25.0;
  const ImuStream imu = measure(truth, p, 11);
  double sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < imu.size(); k += 4, ++n) sum2 += (imu[k].mag_B - truth[k].h_B).squaredNorm();
  const double std_uT = std::sqrt(sum2 / (3.0 * static_cast<double>(n)));
  // 30,000 draws: std of the std estimate 0.4 %; 2 % is 5 sigma
  EXPECT_NEAR(std_uT / 0.15, 1.0, 0.02) << std_uT;
  RecordProperty("mag_std_over_expected", std::to_string(std_uT / 0.15));
}

TEST(MagLatency, AWholeNumberOfSamplesShiftsTheFieldByThatDelay) {
  const TruthStream truth = makeTruth(500, 100.0);
  SensorParams p = noiseFree();
  p.timing.mag_latency_s = 0.03;  // 3 samples
  const ImuStream imu = measure(truth, p, 5);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Vector3d expected = k >= 3 ? truth[k - 3].h_B : truth[0].h_B;  // held at t_0 before it
    EXPECT_LT((imu[k].mag_B - expected).norm(), 1e-9) << k;
  }
  // the gyro and accelerometer have no latency
  EXPECT_TRUE(sameBits(imu[100].gyr_B, truth[100].omega_B));
}

TEST(MagLatency, AFractionalDelayInterpolatesBetweenTheSamples) {
  const TruthStream truth = makeTruth(500, 100.0);
  SensorParams p = noiseFree();
  p.timing.mag_latency_s = 0.025;  // 2.5 samples: halfway between k - 3 and k - 2
  const ImuStream imu = measure(truth, p, 5);
  for (std::size_t k = 3; k < truth.size(); ++k) {
    const Vector3d expected = 0.5 * (truth[k - 3].h_B + truth[k - 2].h_B);
    EXPECT_LT((imu[k].mag_B - expected).norm(), 1e-9) << k;
  }
}

TEST(MagLatency, WithItsOwnRateEachHeldReadingIsTheFieldOfLatchTimeMinusTheLatency) {
  const TruthStream truth = makeTruth(400, 100.0);
  SensorParams p = noiseFree();
  p.timing.mag_rate_hz = 20.0;     // latched at every 5th sample
  p.timing.mag_latency_s = 0.02;   // 2 samples
  const ImuStream imu = measure(truth, p, 5);
  for (std::size_t k = 10; k < truth.size(); ++k) {
    const std::size_t latched = 5 * (k / 5);
    EXPECT_LT((imu[k].mag_B - truth[latched - 2].h_B).norm(), 1e-9) << k;
  }
}

TEST(TimestampJitter, HasTheConfiguredStdAndStampsStayIncreasing) {
  const TruthStream truth = makeTruth(40'000, 100.0);
  SensorParams p;
  p.timing.timestamp_jitter_s = 1e-3;  // 0.1 sample intervals, truncated at 4.9 ms = 4.9 sigma
  const ImuStream imu = measure(truth, p, 21);
  SensorParams off = p;
  off.timing.timestamp_jitter_s = 0.0;
  const ImuStream ref = measure(truth, off, 21);
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < imu.size(); ++k) {
    const double e = imu[k].t_s - truth[k].t_s;
    sum += e;
    sum2 += e * e;
    if (k > 0) {
      EXPECT_GT(imu[k].t_s, imu[k - 1].t_s) << k;
    }
    // the values are those of the true instant: only the stamp moves
    EXPECT_TRUE(sameBits(imu[k].gyr_B, ref[k].gyr_B) && sameBits(imu[k].acc_B, ref[k].acc_B) &&
                sameBits(imu[k].mag_B, ref[k].mag_B))
        << k;
  }
  const double n = static_cast<double>(imu.size());
  const double mean = sum / n;
  const double std_s = std::sqrt(sum2 / n - mean * mean);
  // 40,000 draws: std estimate within 0.35 % (1 sigma), mean within 5e-6 s (1 sigma)
  EXPECT_NEAR(std_s / 1e-3, 1.0, 0.02) << std_s;
  RecordProperty("jitter_std_over_configured", std::to_string(std_s / 1e-3));
  EXPECT_NEAR(mean, 0.0, 2.5e-5);
}

TEST(TimestampJitter, AtTheLargestAcceptedStdStampsStayStrictlyIncreasing) {
  const TruthStream truth = makeTruth(20'000, 100.0);
  SensorParams p;
  p.timing.timestamp_jitter_s = 0.99 * 0.49 * 0.01 / 3.0;  // just inside the limit
  const ImuStream imu = measure(truth, p, 22);
  for (std::size_t k = 0; k < imu.size(); ++k) {
    EXPECT_LE(std::abs(imu[k].t_s - truth[k].t_s), 0.49 * 0.01 * (1.0 + 1e-9)) << k;
    if (k > 0) {
      EXPECT_GT(imu[k].t_s, imu[k - 1].t_s) << k;
    }
  }
}

TEST(TimestampJitter, AboveTheLimitIsRejectedNamingTheKeyAndTheLimit) {
  SensorParams p;
  p.timing.timestamp_jitter_s = 0.002;  // above 0.49 * 10 ms / 3 = 1.633 ms at 100 Hz
  try {
    measure(makeTruth(100, 100.0), p, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "sensor.timing.timestamp_jitter_s = 0.002: must be <= 0.00163333 s"))
        << e.what();
  }
}

TEST(MagRate, AboveTheSampleRateIsRejectedNamingTheKeyAndTheRate) {
  SensorParams p;
  p.timing.mag_rate_hz = 200.0;
  try {
    measure(makeTruth(100, 100.0), p, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "sensor.timing.mag_rate_hz = 200: must be 0 (every sample) or <= "
                                   "the sample rate 100 Hz"))
        << e.what();
  }
  p.timing.mag_rate_hz = 100.0;  // equal to the sample rate: a reading at every sample
  const TruthStream truth = makeTruth(100, 100.0);
  EXPECT_EQ(magChanges(measure(truth, p, 1)).size(), 99u);
}

TEST(DroppedSamples, AreAbsentAndTheRestStayAlignedWithTruthIndex) {
  const TruthStream truth = makeTruth(40'000, 100.0);
  SensorParams p = allTermsOn();
  p.timing.timestamp_jitter_s = 1e-3;
  SensorParams dropping = p;
  dropping.timing.drop_probability = 0.1;
  SensorTruth all_truth, kept_truth;
  const ImuStream all = measure(truth, p, 9, &all_truth);
  const ImuStream kept = measure(truth, dropping, 9, &kept_truth);
  const std::vector<std::size_t>& index = kept_truth.truth_index;
  ASSERT_EQ(index.size(), kept.size());
  // about 10 % absent: std of the kept fraction sqrt(0.1 * 0.9 / 40000) = 0.0015; 0.006 is 4 sigma
  const double kept_fraction = static_cast<double>(kept.size()) / static_cast<double>(truth.size());
  EXPECT_NEAR(kept_fraction, 0.9, 0.006);
  RecordProperty("dropped_fraction", std::to_string(1.0 - kept_fraction));
  ASSERT_EQ(kept_truth.gyro_bias_B.size(), kept.size());
  ASSERT_EQ(kept_truth.accel_bias_series_B.size(), kept.size());
  ASSERT_EQ(kept_truth.hard_iron_V_series_uT.size(), kept.size());
  ASSERT_EQ(kept_truth.saturated.size(), kept.size());
  ASSERT_EQ(kept_truth.temperature_degC.size(), kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k) {
    if (k > 0) {
      ASSERT_GT(index[k], index[k - 1]);
    }
    // each kept sample is, bit for bit, the one of the run without drops (stamp included)
    const std::size_t i = index[k];
    EXPECT_EQ(kept[k].t_s, all[i].t_s);
    EXPECT_TRUE(sameBits(kept[k].gyr_B, all[i].gyr_B) && sameBits(kept[k].acc_B, all[i].acc_B) &&
                sameBits(kept[k].mag_B, all[i].mag_B))
        << k;
    EXPECT_TRUE(sameBits(kept_truth.gyro_bias_B[k], all_truth.gyro_bias_B[i])) << k;
  }
  // a sample absent from the output is absent from truth_index: gaps exist
  EXPECT_GT(index.back() + 1 - index.size(), 0u);
  // keptTruth gives the truth sample of every output sample
  const TruthStream aligned = keptTruth(truth, kept_truth);
  ASSERT_EQ(aligned.size(), kept.size());
  for (std::size_t k = 0; k < kept.size(); k += 97) EXPECT_EQ(aligned[k].t_s, truth[index[k]].t_s);
}

TEST(DroppedSamples, OffKeepsEverySampleAndTruthIndexIsTheIdentity) {
  const TruthStream truth = makeTruth(50, 100.0);
  SensorTruth st;
  const ImuStream imu = measure(truth, SensorParams{}, 1, &st);
  ASSERT_EQ(imu.size(), truth.size());
  ASSERT_EQ(st.truth_index.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) EXPECT_EQ(st.truth_index[k], k);
}

TEST(DroppedSamples, DroppingAllButOneSampleIsRejectedNamingTheKey) {
  SensorParams p;
  p.timing.drop_probability = 0.999;
  try {
    measure(makeTruth(10, 100.0), p, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "sensor.timing.drop_probability = 0.999")) << e.what();
  }
}

}  // namespace
}  // namespace imubench::sim

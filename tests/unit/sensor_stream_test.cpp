// A SensorModel fed a truth stream chunk by chunk gives, concatenated, the bits of measure() and
// keptTruth() on the whole stream, with every term of the sensor model on: the state each term
// carries across a chunk boundary (bias walks, Gauss-Markov states, the mag's held reading, its
// latency's recent field, the hard-iron step, the drops' fresh bits) and each term's draws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../chunk_bits.hpp"
#include "imubench/sim/rng.hpp"
#include "imubench/sim/sensor_stream.hpp"

namespace imubench::sim {
namespace {

using imubench::testing::sameBits;
using imubench::testing::sameSeries;

constexpr std::uint64_t kSeed = 42;
constexpr std::size_t kSamples = 3000;

// 30 s near 100 Hz, times uneven (the jitter bound is the smallest spacing, dt the mean), rates,
// forces and fields that swing past the ranges below
TruthStream truthStream() {
  TruthStream truth(kSamples);
  for (std::size_t k = 0; k < kSamples; ++k) {
    const double t = static_cast<double>(k) * 0.01 + 0.002 * std::sin(0.7 * static_cast<double>(k));
    TruthSample& s = truth[k];
    s.t_s = t;
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()));
    s.omega_B = Eigen::Vector3d(3.0 * std::sin(0.9 * t), 1.5 * std::cos(0.4 * t), -0.2 + 0.1 * t);
    s.f_B = Eigen::Vector3d(12.0 * std::sin(0.5 * t), 0.3, 9.81 + 4.0 * std::cos(1.3 * t));
    s.h_B = Eigen::Vector3d(40.0 * std::cos(0.2 * t), 30.0 * std::sin(0.3 * t), -45.0 + std::sin(t));
    s.p_W = Eigen::Vector3d(0.0, 0.0, 0.01 * t);
  }
  return truth;
}

SensorParams everyTerm() {
  SensorParams p;
  p.gyro.turn_on_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  p.gyro.turn_on_bias_sigma = 0.003;
  p.gyro.bias_random_walk = 1e-3;
  p.gyro.bias_instability = Eigen::Vector3d(2e-3, 1e-3, 3e-3);
  p.gyro.bias_correlation_time = Eigen::Vector3d(5.0, 10.0, 20.0);
  p.gyro.scale_misalignment << 0.01, 0.002, 0.0, -0.001, -0.02, 0.003, 0.0, 0.004, 0.015;
  p.gyro.lsb = Eigen::Vector3d::Constant(1e-3);
  p.gyro.range = Eigen::Vector3d(2.5, 2.0, 4.0);
  p.gyro.bias_temp_coeff = Eigen::Vector3d(1e-4, -2e-4, 5e-5);
  p.gyro.scale_temp_coeff = Eigen::Vector3d(1e-4, -5e-5, 3e-5);
  p.accel.bias = Eigen::Vector3d(0.05, -0.03, 0.02);
  p.accel.bias_sigma = 0.01;
  p.accel.bias_random_walk = Eigen::Vector3d(1e-3, 2e-3, 5e-4);
  p.accel.bias_instability = Eigen::Vector3d(2e-3, 3e-3, 1e-3);
  p.accel.bias_correlation_time = Eigen::Vector3d(8.0, 30.0, 3.0);
  p.accel.scale_misalignment << -0.01, 0.0, 0.002, 0.001, 0.02, 0.0, 0.003, -0.002, 0.01;
  p.accel.lsb = Eigen::Vector3d::Constant(1e-3);
  p.accel.range = Eigen::Vector3d(10.0, 10.0, 12.0);
  p.accel.bias_temp_coeff = Eigen::Vector3d(1e-3, 5e-4, -1e-3);
  p.accel.scale_temp_coeff = Eigen::Vector3d(5e-5, 5e-5, -5e-5);
  p.mag.soft_iron << 1.05, 0.04, -0.03, -0.02, 0.94, 0.06, 0.05, -0.01, 1.07;
  p.mag.hard_iron = Eigen::Vector3d(25.0, -40.0, 15.0);
  p.mag.misalignment = Eigen::Vector3d(0.01, -0.02, 0.005);
  p.mag.lsb = Eigen::Vector3d::Constant(0.1);
  p.mag.range = Eigen::Vector3d(60.0, 80.0, 80.0);
  p.mag.hard_iron_step = Eigen::Vector3d(12.0, -8.0, 10.0);
  p.mag.hard_iron_step_time_s = 8.0;
  p.mag.hard_iron_step_end_time_s = 21.0;
  p.temperature = {15.0, 40.0, 10.0, 25.0};
  p.timing.mag_rate_hz = 30.0;
  p.timing.mag_latency_s = 0.047;  // several samples back: the interpolation reads earlier chunks
  p.timing.timestamp_jitter_s = 2e-4;
  p.timing.drop_probability = 0.2;
  return p;
}

/// everyTerm() with the mag latched at every sample (its latency read at every sample), the step on
/// to the end (the V of the first kept sample is not the last chunk's).
SensorParams magAtEverySample() {
  SensorParams p = everyTerm();
  p.timing.mag_rate_hz = 0.0;
  p.mag.hard_iron_step_end_time_s = 0.0;
  p.timing.drop_probability = 0.4;
  return p;
}

/// Chunk sizes: size(i) samples for the i-th chunk.
using ChunkSizes = std::function<std::size_t(std::size_t)>;

struct Chunked {
  ImuStream imu;
  TruthStream truth;
  SensorTruth sensor_truth;
};

Chunked measureInChunks(const TruthStream& truth, const SensorParams& params, const ChunkSizes& size) {
  SensorModel model(params, kSeed, shapeOf(truth));
  Chunked all;
  MeasuredChunk chunk;
  for (std::size_t i = 0, begin = 0; begin < truth.size(); ++i) {
    const std::size_t end = std::min(truth.size(), begin + size(i));
    model.next(TruthStream(truth.begin() + static_cast<std::ptrdiff_t>(begin),
                           truth.begin() + static_cast<std::ptrdiff_t>(end)),
               chunk);
    all.imu.insert(all.imu.end(), chunk.imu.begin(), chunk.imu.end());
    all.truth.insert(all.truth.end(), chunk.truth.begin(), chunk.truth.end());
    appendSeries(all.sensor_truth, std::move(chunk.series));
    begin = end;
  }
  const SensorTruth constants = model.constants();
  EXPECT_TRUE(constants.gyro_bias_B.empty());
  EXPECT_TRUE(constants.truth_index.empty());
  all.sensor_truth.gyro_turn_on_bias_B = constants.gyro_turn_on_bias_B;
  all.sensor_truth.accel_bias_B = constants.accel_bias_B;
  all.sensor_truth.soft_iron_W = constants.soft_iron_W;
  all.sensor_truth.hard_iron_V_uT = constants.hard_iron_V_uT;
  all.sensor_truth.mag_misalignment_R = constants.mag_misalignment_R;
  all.sensor_truth.gyro_scale_misalignment = constants.gyro_scale_misalignment;
  all.sensor_truth.accel_scale_misalignment = constants.accel_scale_misalignment;
  return all;
}

void expectSameBits(const SensorTruth& a, const SensorTruth& b) {
  EXPECT_TRUE(sameBits(a.gyro_turn_on_bias_B, b.gyro_turn_on_bias_B));
  EXPECT_TRUE(sameBits(a.accel_bias_B, b.accel_bias_B));
  EXPECT_TRUE(sameBits(a.soft_iron_W, b.soft_iron_W));
  EXPECT_TRUE(sameBits(a.hard_iron_V_uT, b.hard_iron_V_uT));
  EXPECT_TRUE(sameBits(a.mag_misalignment_R, b.mag_misalignment_R));
  EXPECT_TRUE(sameBits(a.gyro_scale_misalignment, b.gyro_scale_misalignment));
  EXPECT_TRUE(sameBits(a.accel_scale_misalignment, b.accel_scale_misalignment));
  EXPECT_TRUE(sameSeries(a.gyro_bias_B, b.gyro_bias_B)) << "gyro_bias_B";
  EXPECT_TRUE(sameSeries(a.accel_bias_series_B, b.accel_bias_series_B)) << "accel_bias_series_B";
  EXPECT_TRUE(sameSeries(a.hard_iron_V_series_uT, b.hard_iron_V_series_uT)) << "hard_iron_V_series_uT";
  EXPECT_TRUE(sameSeries(a.saturated, b.saturated)) << "saturated";
  EXPECT_TRUE(sameSeries(a.temperature_degC, b.temperature_degC)) << "temperature_degC";
  EXPECT_TRUE(sameSeries(a.truth_index, b.truth_index)) << "truth_index";
}

std::vector<std::pair<std::string, ChunkSizes>> chunkings() {
  std::vector<std::size_t> random_sizes;
  Rng rng(9);
  for (std::size_t n = 0; n < kSamples; n += random_sizes.back()) {
    random_sizes.push_back(static_cast<std::size_t>(rng.uniform01() * 90.0) + 1);
  }
  return {{"1", [](std::size_t) { return std::size_t{1}; }},
          {"7", [](std::size_t) { return std::size_t{7}; }},
          {"4096", [](std::size_t) { return std::size_t{4096}; }},
          {"random", [random_sizes](std::size_t i) { return random_sizes.at(i); }}};
}

class SensorStream : public ::testing::TestWithParam<SensorParams (*)()> {};

TEST_P(SensorStream, ChunksConcatenateToMeasureAndKeptTruth) {
  const TruthStream truth = truthStream();
  const SensorParams params = GetParam()();
  SensorTruth whole_truth;
  const ImuStream whole = measure(truth, params, kSeed, &whole_truth);
  const TruthStream kept = keptTruth(truth, whole_truth);
  // every term is at work: samples dropped, readings held, clamped, the step on and off
  ASSERT_LT(whole.size(), truth.size() * 9 / 10);
  std::uint8_t saturated = 0;
  for (const std::uint8_t s : whole_truth.saturated) saturated |= s;
  EXPECT_EQ(saturated, kSaturatedGyro | kSaturatedAccel | kSaturatedMag);
  std::size_t held = 0, stepped = 0;
  for (std::size_t k = 0; k < whole.size(); ++k) {
    held += (whole[k].fresh & kMagFresh) ? 0 : 1;
    stepped += whole_truth.hard_iron_V_series_uT[k] != params.mag.hard_iron ? 1 : 0;
  }
  if (params.timing.mag_rate_hz > 0.0) {
    EXPECT_GT(held, 0u);
  }
  EXPECT_GT(stepped, 0u);
  EXPECT_LT(stepped, whole.size());

  for (const auto& [name, size] : chunkings()) {
    SCOPED_TRACE("chunks of " + name);
    const Chunked all = measureInChunks(truth, params, size);
    EXPECT_TRUE(sameSeries(all.imu, whole)) << "imu";
    EXPECT_TRUE(sameSeries(all.truth, kept)) << "truth";
    expectSameBits(all.sensor_truth, whole_truth);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryTerm, SensorStream, ::testing::Values(&everyTerm, &magAtEverySample));

/// The message of the std::invalid_argument that f throws ("" if none).
std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SensorStreamRefusal, RefusesWhatMeasureRefusesBeforeTheFirstChunk) {
  const TruthStream truth = truthStream();
  std::vector<SensorParams> refused(3, everyTerm());
  refused[0].timing.mag_rate_hz = 500.0;              // above the sample rate
  refused[1].timing.timestamp_jitter_s = 2e-3;        // beyond the bound of the smallest spacing
  refused[2].timing.drop_probability = 0.99999;       // fewer than 2 samples left
  for (const SensorParams& p : refused) {
    const std::string expected = refusal([&] { measure(truth, p, kSeed); });
    EXPECT_NE(expected, "");
    EXPECT_EQ(refusal([&] { SensorModel(p, kSeed, shapeOf(truth)); }), expected);
  }
  const TruthStream one(1);
  EXPECT_EQ(refusal([&] { SensorModel(everyTerm(), kSeed, StreamShape{1, 0.0, 0.0, 0.0}); }),
            refusal([&] { measure(one, everyTerm(), kSeed); }));
}

TEST(SensorStreamRefusal, RefusesSamplesPastTheShape) {
  const TruthStream truth = truthStream();
  SensorModel model(everyTerm(), kSeed, shapeOf(truth));
  MeasuredChunk out;
  model.next(TruthStream(truth.begin(), truth.end() - 1), out);
  EXPECT_EQ(refusal([&] { model.next(TruthStream(truth.end() - 2, truth.end()), out); }),
            "sensor model: a chunk of 2 samples after 2999 goes past the stream's 3000");
  model.next(TruthStream(truth.end() - 1, truth.end()), out);
}

}  // namespace
}  // namespace imubench::sim

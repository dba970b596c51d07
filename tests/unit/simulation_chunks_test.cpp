// A Simulation's chunks, whatever their sizes, concatenate to the bits of simulate(), and its shape,
// known before the first step, is the bits of the whole stream's shape.
#include <gtest/gtest.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "../chunk_bits.hpp"
#include "imubench/sim/rng.hpp"
#include "imubench/sim/sensor_stream.hpp"
#include "imubench/sim/simulation.hpp"

namespace imubench::sim {
namespace {

using imubench::testing::sameBits;
using imubench::testing::sameSeries;

constexpr std::uint64_t kSeed = 11;

// rest, shake, place, a desk turn, a tilt, a turntable spin and a figure 8: 16.5 s at 100 Hz
MotionScript mixedScript() {
  MotionScript script;
  HandheldShakePhase shake;
  shake.duration_s = 2.0;
  script.steps = {RestPhase{0.5},
                  shake,
                  PlacePhase{1.0, 0.3},
                  DeskRotationPhase{1.0, 2.0},
                  TiltPhase{4.0, 20.0 * kDegToRad, 2.0},
                  TurntablePhase{3.0, 40.0 * kDegToRad, 1.0},
                  Figure8Phase{4.0, 2.0, 0.1, 0.1, 1.0}};
  return script;
}

class SimulationChunks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { whole_ = simulate(mixedScript(), env_, params_, kSeed, &whole_stats_); }

  /// The stream in chunks of the sizes size(i) for the i-th chunk.
  template <class Size>
  static TruthStream chunked(Size size, SimStats& stats) {
    Simulation made(mixedScript(), env_, params_, kSeed);
    Simulation simulation(std::move(made));  // a move takes the run along
    TruthStream all, chunk;
    for (std::size_t i = 0; !simulation.done(); ++i) {
      const std::size_t n = simulation.next(size(i), chunk);
      EXPECT_EQ(n, chunk.size());
      EXPECT_LE(n, size(i));
      all.insert(all.end(), chunk.begin(), chunk.end());
    }
    EXPECT_EQ(simulation.next(7, chunk), 0u);
    EXPECT_TRUE(chunk.empty());
    stats = simulation.stats();
    return all;
  }

  static void expectWhole(const TruthStream& all, const SimStats& stats) {
    EXPECT_TRUE(sameSeries(all, whole_));
    EXPECT_EQ(stats.physics_steps, whole_stats_.physics_steps);
    EXPECT_TRUE(sameBits(stats.max_tracking_error_m, whole_stats_.max_tracking_error_m));
    EXPECT_TRUE(sameBits(stats.max_tracking_error_rad, whole_stats_.max_tracking_error_rad));
  }

  static inline Environment env_;
  static inline SimParams params_;
  static inline SimStats whole_stats_;
  static inline TruthStream whole_;
};

TEST_F(SimulationChunks, TheScriptRunsEveryPhase) {
  ASSERT_EQ(whole_.size(), 1651u);
  for (const Phase phase : {Phase::kRest, Phase::kHandheld, Phase::kPlace, Phase::kDeskRotation, Phase::kTilt,
                            Phase::kTurntable, Phase::kFigure8}) {
    bool seen = false;
    for (const TruthSample& s : whole_) seen = seen || s.phase == phase;
    EXPECT_TRUE(seen) << phaseName(phase);
  }
}

TEST_F(SimulationChunks, ChunksOfOneSevenAndMoreThanTheStreamConcatenateToSimulate) {
  for (const std::size_t size : {std::size_t{1}, std::size_t{7}, std::size_t{4096}}) {
    SCOPED_TRACE(size);
    SimStats stats;
    const TruthStream all = chunked([size](std::size_t) { return size; }, stats);
    expectWhole(all, stats);
  }
}

TEST_F(SimulationChunks, ChunksOfRandomSizesConcatenateToSimulate) {
  std::vector<std::size_t> sizes;
  Rng rng(3);
  for (int i = 0; i < 2000; ++i) sizes.push_back(static_cast<std::size_t>(rng.uniform01() * 60.0) + 1);
  SimStats stats;
  const TruthStream all = chunked([&sizes](std::size_t i) { return sizes.at(i); }, stats);
  expectWhole(all, stats);
}

TEST_F(SimulationChunks, ShapeBeforeTheFirstStepIsTheShapeOfTheWholeStream) {
  const Simulation simulation(mixedScript(), env_, params_, kSeed);
  const StreamShape shape = simulation.shape();
  const StreamShape expected = shapeOf(whole_);
  EXPECT_EQ(shape.samples, expected.samples);
  EXPECT_TRUE(sameBits(shape.t_first_s, expected.t_first_s));
  EXPECT_TRUE(sameBits(shape.t_last_s, expected.t_last_s));
  EXPECT_TRUE(sameBits(shape.min_spacing_s, expected.min_spacing_s));
  EXPECT_TRUE(sameBits(shape.nominalDt_s(), expected.nominalDt_s()));
  EXPECT_FALSE(simulation.done());
  EXPECT_EQ(simulation.stats().physics_steps, 0);
}

TEST_F(SimulationChunks, SimulatedAndMeasuredInChunksIsMeasureOfSimulate) {
  // the pipeline of a long run: each truth chunk measured as it comes, neither stream ever whole
  SensorParams sensor;
  sensor.gyro.bias_random_walk = 1e-3;
  sensor.accel.bias_instability = Eigen::Vector3d::Constant(2e-3);
  sensor.mag.hard_iron_step = Eigen::Vector3d(5.0, 0.0, -5.0);
  sensor.mag.hard_iron_step_time_s = 6.0;
  sensor.temperature = {20.0, 35.0, 5.0, 25.0};
  sensor.timing = {25.0, 0.033, 5e-4, 0.1};
  SensorTruth whole_truth;
  const ImuStream whole = measure(whole_, sensor, kSeed, &whole_truth);

  Simulation simulation(mixedScript(), env_, params_, kSeed);
  SensorModel model(sensor, kSeed, simulation.shape());
  ImuStream imu;
  SensorTruth sensor_truth;
  TruthStream truth_chunk;
  MeasuredChunk measured;
  while (simulation.next(37, truth_chunk) > 0) {
    model.next(truth_chunk, measured);
    imu.insert(imu.end(), measured.imu.begin(), measured.imu.end());
    appendSeries(sensor_truth, std::move(measured.series));
  }
  ASSERT_LT(whole.size(), whole_.size());  // some dropped
  EXPECT_TRUE(sameSeries(imu, whole));
  EXPECT_TRUE(sameSeries(sensor_truth.truth_index, whole_truth.truth_index));
  EXPECT_TRUE(sameSeries(sensor_truth.hard_iron_V_series_uT, whole_truth.hard_iron_V_series_uT));
  EXPECT_TRUE(sameBits(model.constants().hard_iron_V_uT, whole_truth.hard_iron_V_uT));
}

TEST_F(SimulationChunks, ShapeHoldsAtRatesWhoseTimesRound) {
  // at 300 Hz the sample times are not multiples of a binary fraction, so the spacings differ
  SimParams params = params_;
  params.physics_dt_s = 1.0 / 3000.0;
  params.sample_rate_hz = 300.0;
  MotionScript script;
  script.steps = {RestPhase{0.7}, DeskRotationPhase{1.0, 1.0}};
  const TruthStream whole = simulate(script, env_, params, kSeed);
  const StreamShape shape = Simulation(script, env_, params, kSeed).shape();
  const StreamShape expected = shapeOf(whole);
  EXPECT_EQ(shape.samples, expected.samples);
  EXPECT_TRUE(sameBits(shape.t_last_s, expected.t_last_s));
  EXPECT_TRUE(sameBits(shape.min_spacing_s, expected.min_spacing_s));
}

TEST_F(SimulationChunks, TellsProgressAsSimulateDoes) {
  std::vector<std::size_t> whole_done, chunked_done;
  simulate(mixedScript(), env_, params_, kSeed, nullptr,
           [&whole_done](std::size_t done, std::size_t total) {
             whole_done.push_back(done);
             EXPECT_EQ(total, 1651u);
           });
  Simulation simulation(mixedScript(), env_, params_, kSeed,
                        [&chunked_done](std::size_t done, std::size_t) { chunked_done.push_back(done); });
  TruthStream chunk;
  while (simulation.next(100, chunk) > 0) {
  }
  EXPECT_EQ(chunked_done, whole_done);
}

TEST_F(SimulationChunks, RefusesWhatSimulateRefuses) {
  SimParams bad = params_;
  bad.sample_rate_hz = 300.0;  // does not divide 1000 Hz
  std::string whole_error, chunked_error;
  try {
    simulate(mixedScript(), env_, bad, kSeed);
  } catch (const std::invalid_argument& e) {
    whole_error = e.what();
  }
  try {
    Simulation(mixedScript(), env_, bad, kSeed);
  } catch (const std::invalid_argument& e) {
    chunked_error = e.what();
  }
  EXPECT_FALSE(whole_error.empty());
  EXPECT_EQ(chunked_error, whole_error);
}

}  // namespace
}  // namespace imubench::sim

// A run's estimators stream their est_*.csv as they step and keep in memory only the channels
// that are scored (and drawn): the same estimates, the same kept values and the same file bytes as
// an estimator run whole (runEstimator(), every channel kept) and written afterwards.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "../cli/test_support.hpp"
#include "imubench/app/run.hpp"
#include "imubench/app/scenario.hpp"

namespace imubench::app::test {
namespace {

/// Equal bit for bit (NaN included).
bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool has(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

TEST(StreamedEstimates, EqualAWholeRunKeepOnlyWhatIsScoredAndWriteEveryChannel) {
  const fs::path dir = scratchDir();
  const Scenario scenario = parseScenario(kShortScenario, "short.yaml");
  const Measurement m = measureSensor(scenario, truthOnHandling(simulateHandling(scenario), scenario));
  const double dt_s = 1.0 / scenario.simulation.sample_rate_hz;
  fs::create_directories(dir / "plain");
  fs::create_directories(dir / "plots");
  const auto plain = runEstimators(scenario, m, {}, 2, nullptr, {dir / "plain", false});
  const auto drawn = runEstimators(scenario, m, {}, 1, nullptr, {dir / "plots", true});
  ASSERT_EQ(plain.size(), scenario.estimators.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    const EstimatorResult whole = runEstimator(scenario.estimators[i], m.imu, dt_s);
    const std::string& name = whole.spec.name;
    for (const auto* streamed : {&plain[i], &drawn[i]}) {
      ASSERT_EQ(streamed->q_WB.size(), whole.q_WB.size()) << name;
      for (std::size_t k = 0; k < whole.q_WB.size(); ++k) {
        ASSERT_EQ(std::memcmp(streamed->q_WB[k].coeffs().data(), whole.q_WB[k].coeffs().data(), 4 * sizeof(double)), 0)
            << name << " sample " << k;
      }
      for (const auto& channel : streamed->diagnostic_names) {
        EXPECT_TRUE(sameBits(streamed->channel(channel), whole.channel(channel))) << name << " " << channel;
      }
    }
    for (const auto& channel : whole.diagnostic_names) {
      EXPECT_EQ(has(plain[i].diagnostic_names, channel), keptInMemory(channel, false)) << name << " " << channel;
      EXPECT_EQ(has(drawn[i].diagnostic_names, channel), keptInMemory(channel, true)) << name << " " << channel;
    }
    writeEstimateCsv(dir / ("whole_" + name + ".csv"), m.imu, whole);
    const std::string expected = readFile(dir / ("whole_" + name + ".csv"));
    EXPECT_TRUE(readFile(dir / "plain" / ("est_" + name + ".csv")) == expected) << name;
    EXPECT_TRUE(readFile(dir / "plots" / ("est_" + name + ".csv")) == expected) << name;
  }
  // the paper's scored channels are kept, its gate internals are not; its gyro bias only to be drawn
  EXPECT_TRUE(has(plain[0].diagnostic_names, "hard_iron_x_uT"));
  EXPECT_TRUE(has(plain[0].diagnostic_names, "mag_calibrated"));
  EXPECT_FALSE(has(plain[0].diagnostic_names, "gate_rms_uT"));
  EXPECT_FALSE(has(plain[0].diagnostic_names, "gyro_bias_x_radps"));
  EXPECT_TRUE(has(drawn[0].diagnostic_names, "gyro_bias_x_radps"));
  EXPECT_FALSE(has(drawn[0].diagnostic_names, "gate_rms_uT"));
}

// A figure that read a channel keptInMemory() leaves out would silently draw nothing for it: the
// PNGs of the kept channels must be the bytes of those drawn with every channel.
TEST(StreamedEstimates, DrawTheFiguresOfEveryChannel) {
  const fs::path dir = scratchDir();
  const Scenario scenario = parseScenario(kShortScenario, "short.yaml");
  const Measurement m = measureSensor(scenario, truthOnHandling(simulateHandling(scenario), scenario));
  Estimates kept;
  kept.ellipsoid = fitEllipsoidBaseline(m.truth, m.imu, m.sensor_truth, scenario.evaluation, scenario.calibration_window);
  fs::create_directories(dir / "kept");
  kept.estimators = runEstimators(scenario, m, kept.ellipsoid.fit, 1, nullptr, {dir / "kept", true});
  Estimates every = kept;
  for (auto& r : every.estimators) {
    r = runEstimator(r.spec, m.imu, 1.0 / scenario.simulation.sample_rate_hz);
    scoreEstimator(r, m.truth, m.imu, m.sensor_truth, scenario.evaluation, scenario.calibration_window);
    scoreDisturbances(r, m.truth, scenario.disturbances, scenario.evaluation);
  }
  ASSERT_GT(every.estimators[0].diagnostic_names.size(), kept.estimators[0].diagnostic_names.size());
  fs::create_directories(dir / "every");
  const auto plots = writeRunFiles(dir / "kept", scenario, m, kept, true, 1);
  EXPECT_EQ(writeRunFiles(dir / "every", scenario, m, every, true, 1), plots);
  ASSERT_FALSE(plots.empty());
  for (const auto& png : plots) EXPECT_TRUE(readFile(dir / "kept" / png) == readFile(dir / "every" / png)) << png;
}

}  // namespace
}  // namespace imubench::app::test

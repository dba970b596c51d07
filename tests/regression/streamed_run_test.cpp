// A run streams its stages chunk by chunk (runScenario()): its files must be the bytes of the
// staged pipeline that holds every stage whole (simulateHandling(), measureSensor(),
// estimateAndScore(), writeRunFiles(), what a batch calls), whatever the chunk size, with every
// kind of estimator (stepping with the stream, fitted after it, calibrating: its calibration scored
// as it steps, against the rows the staged pipeline holds), disturbances, a hard-iron step, the
// sensor's timing terms (held magnetometer readings, latency, jitter, dropped samples) and a run
// whose calibration window holds no sample.

#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "../cli/test_support.hpp"
#include "imubench/app/run.hpp"
#include "imubench/app/scenario.hpp"

namespace imubench::app::test {
namespace {

/// Every file of a folder but timing.json (wall times), by name.
std::map<std::string, std::string> filesOf(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != "timing.json") files[name] = readFile(entry.path());
  }
  return files;
}

/// The staged pipeline's folder of the scenario.
std::map<std::string, std::string> stagedFiles(const Scenario& scenario, const fs::path& dir) {
  fs::create_directories(dir);
  const Measurement m = measureSensor(scenario, truthOnHandling(simulateHandling(scenario), scenario));
  const Estimates e = estimateAndScore(scenario, m, 1, {dir, true});
  writeRunFiles(dir, scenario, m, e, true, 1);
  return filesOf(dir);
}

std::map<std::string, std::string> streamedFiles(const Scenario& scenario, const fs::path& dir, std::size_t chunk,
                                                 unsigned threads) {
  RunOptions options;
  options.out_dir = dir;
  options.threads = threads;
  options.chunk_samples = chunk;
  std::ostringstream out;
  runScenario(scenario, options, out);
  return filesOf(dir);
}

void expectSameFiles(const std::map<std::string, std::string>& streamed,
                     const std::map<std::string, std::string>& staged, const std::string& what) {
  ASSERT_EQ(streamed.size(), staged.size()) << what;
  for (const auto& [name, bytes] : staged) {
    const auto it = streamed.find(name);
    ASSERT_NE(it, streamed.end()) << what << ": " << name << " missing";
    EXPECT_TRUE(it->second == bytes) << what << ": " << name << " differs";
  }
}

void expectStreamedEqualsStaged(const std::string& text, const std::string& what) {
  const fs::path dir = scratchDir();
  const Scenario scenario = parseScenario(text, "s.yaml");
  const auto staged = stagedFiles(scenario, dir / "staged");
  EXPECT_GT(staged.size(), 10u) << what;
  expectSameFiles(streamedFiles(scenario, dir / "chunk7", 7, 1), staged, what + ", chunks of 7");
  expectSameFiles(streamedFiles(scenario, dir / "chunk1000", 1000, 2), staged, what + ", chunks of 1000, 2 threads");
}

const std::string kFittedAndDisturbed = replaced(
    replaced(kShortScenario, "evaluation:",
             "disturbances:\n  - {type: offset, start_s: 12, end_s: 15, ramp_s: 0.5, field_uT: [15, 0, 0]}\n"
             "evaluation:"),
    "estimators:\n", "estimators:\n  - {name: mahony9_ellipsoid, type: mahony9_ellipsoid}\n");

TEST(StreamedRun, WritesTheStagedPipelinesFiles) {
  expectStreamedEqualsStaged(kShortScenario, "the short scenario");
}

TEST(StreamedRun, WithAFittedEstimatorAndADisturbance) {
  expectStreamedEqualsStaged(kFittedAndDisturbed, "fitted estimator and disturbance");
}

TEST(StreamedRun, WithTheSensorsTimingTerms) {
  const std::string text = replaced(
      kShortScenario, "  mag:\n",
      "  timing: {mag_rate_hz: 50, mag_latency_s: 0.013, timestamp_jitter_s: 0.0004, drop_probability: 0.01}\n"
      "  mag:\n");
  expectStreamedEqualsStaged(text, "timing terms");
}

TEST(StreamedRun, WithAHardIronStep) {
  // the true V changes at 12 s, in the chunk of 1,000 samples after the first: the columns hold V as
  // a series from then on, and the calibration tracked as paper steps reads the V of each sample
  const std::string text =
      replaced(kShortScenario, "    hard_iron_uT: [25, -40, 15]\n",
               "    hard_iron_uT: [25, -40, 15]\n    hard_iron_step_uT: [12, -8, 10]\n    hard_iron_step_time_s: 12\n");
  expectStreamedEqualsStaged(text, "hard-iron step");
}

TEST(StreamedRun, WithoutACalibrationWindow) {
  // no hand-held phase: the fit refuses without the readings, which the run does not keep
  const std::string text = replaced(kShortScenario, "  - {type: handheld_shake, duration_s: 3}\n",
                                    "  - {type: rest, duration_s: 3}\n");
  expectStreamedEqualsStaged(text, "no calibration window");
}

}  // namespace
}  // namespace imubench::app::test

// The preflight check (app/preflight.hpp): every problem a scenario's size or its cross-key
// combinations show is an input error (exit 2) naming the key and the estimate, before anything
// is simulated. The reproducers of issue 13, each through the CLI or preflightProblems().

#include <gtest/gtest.h>

#include "imubench/app/errors.hpp"
#include "imubench/app/preflight.hpp"
#include "imubench/app/scenario.hpp"
#include "imubench/sim/simulate.hpp"
#include "test_support.hpp"

namespace imubench::app::test {
namespace {

/// The limits of a 24 GB machine, whatever this one has.
RunLimits limits24(bool allow_large = false) { return {24e9, allow_large}; }

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

std::vector<std::string> problemsOf(const std::string& text, const RunLimits& limits = limits24()) {
  return preflightProblems(parseScenario(text, "s.yaml"), limits);
}

const std::string kFirstRest = "{type: rest, duration_s: 2}";

/// The short scenario with a rest of duration_s (YAML text) appended to its motion.
std::string withFinalRest(const std::string& duration_s) {
  return replaced(kShortScenario, "sensor:\n", "  - {type: rest, duration_s: " + duration_s + "}\nsensor:\n");
}

TEST(Preflight, TheShortScenarioPasses) {
  EXPECT_TRUE(problemsOf(kShortScenario).empty()) << joined(problemsOf(kShortScenario));
  const RunCost cost = estimateRunCost(parseScenario(kShortScenario, "s.yaml"));
  EXPECT_EQ(cost.duration_s, 20.0);
  EXPECT_EQ(cost.samples, 2001.0);
  EXPECT_EQ(cost.physics_steps, 20001.0);
  EXPECT_GT(cost.memory_bytes, 64e6);
  EXPECT_LT(cost.memory_bytes, 100e6);
}

// the model against the measured peak of a streamed day (README, "Cost": 181 MB, 1 estimator):
// high, so that the check refuses no run that fits, but not so high that it would refuse a week
TEST(Preflight, TheDayLongRunIsEstimatedAboveItsMeasuredPeakAndWithinTwiceIt) {
  const RunCost cost = estimateRunCost(loadScenario(fs::path(IMUBENCH_SOURCE_DIR) / "scenarios" / "static_day.yaml"));
  EXPECT_EQ(cost.samples, 8640001.0);
  EXPECT_GT(cost.memory_bytes, 181e6) << cost.memory_bytes;
  EXPECT_LT(cost.memory_bytes, 2.0 * 181e6) << cost.memory_bytes;
}

// the same for a nine-axis day (README, "Cost": 1.54 GB, paper's calibration scored over 24 h)
TEST(Preflight, TheNineAxisDayIsEstimatedAboveItsMeasuredPeakAndWithinTwiceIt) {
  const RunCost cost =
      estimateRunCost(loadScenario(fs::path(IMUBENCH_SOURCE_DIR) / "scenarios" / "static_day_paper.yaml"));
  EXPECT_EQ(cost.samples, 8640001.0);
  EXPECT_GT(cost.memory_bytes, 1.54e9) << cost.memory_bytes;
  EXPECT_LT(cost.memory_bytes, 2.0 * 1.54e9) << cost.memory_bytes;
}

TEST_F(BadInput, AMillionSecondRestIsRefusedWithItsEstimate) {
  const std::string text = withFinalRest("1e6");
  const std::string problems = joined(problemsOf(text));
  EXPECT_NE(problems.find("simulation.physics_dt_s = 0.001: 100002001 samples and 1000020001 physics steps over "
                          "1000020 s of motion, about 36.7 min of simulation at 2.2 us a step; more than 3e+08 "
                          "steps needs --allow-large"),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find("motion: estimated peak memory "), std::string::npos) << problems;
  EXPECT_NE(problems.find(" GB for 100002001 samples"), std::string::npos) << problems;
  EXPECT_NE(problems.find("more than this machine's 24 GB"), std::string::npos) << problems;
  // --allow-large lets the steps through, never the memory
  const std::string allowed = joined(problemsOf(text, limits24(true)));
  EXPECT_EQ(allowed.find("needs --allow-large"), std::string::npos) << allowed;
  EXPECT_NE(allowed.find("more than this machine's"), std::string::npos) << allowed;
  // and through the CLI: exit 2, the file named, nothing simulated (runExpectingBadInput checks)
  const std::string err = runExpectingBadInput(text, {"--allow-large"});
  EXPECT_NE(err.find(file_ + ": motion: estimated peak memory"), std::string::npos) << err;
}

TEST(Preflight, AbsurdDurationsAreRefusedNotOverflowed) {
  for (const char* duration : {"1e9", "1e16", "1e308"}) {
    const std::string text = withFinalRest(duration);
    const std::string problems = joined(problemsOf(text, limits24(true)));
    EXPECT_NE(problems.find("steps cannot finish"), std::string::npos) << duration << ": " << problems;
    EXPECT_NE(problems.find("more than this machine's 24 GB"), std::string::npos) << duration << ": " << problems;
  }
}

TEST(Preflight, SimulateRefusesACountThatOverflowsInsteadOfCastingIt) {
  // what UBSan reported at sim/src/simulate.cpp: (n_samples - 1) * steps_per_sample for 1e16 s,
  // and a float-to-int cast out of range for 1e308
  for (const double duration : {1e16, 1e308}) {
    sim::MotionScript script;
    script.steps = {sim::RestPhase{duration}};
    EXPECT_THROW(sim::simulate(script, sim::Environment{}, sim::SimParams{}, 1), std::invalid_argument) << duration;
  }
}

TEST(Preflight, AnUncountableStepRatioIsAnInputError) {
  const std::string text = replaced(kShortScenario, "sample_rate_hz: 100", "sample_rate_hz: 1e-300");
  try {
    parseScenario(text, "s.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("simulation.sample_rate_hz = 1e-300: "), std::string::npos) << what;
    EXPECT_NE(what.find("physics steps per sample"), std::string::npos) << what;
  }
}

TEST(Preflight, ATinyPhysicsStepNeedsAllowLargeOrCannotFinish) {
  const std::string text = replaced(kShortScenario, "physics_dt_s: 0.001", "physics_dt_s: 1e-9");
  // 20 s at 1 ns: 2e10 steps, about 12 h: large
  const std::string problems = joined(problemsOf(text));
  EXPECT_NE(problems.find("simulation.physics_dt_s = 1e-09: 2001 samples and 20000000001 physics steps"),
            std::string::npos)
      << problems;
  EXPECT_NE(problems.find("about 12.2 h of simulation"), std::string::npos) << problems;
  EXPECT_NE(problems.find("needs --allow-large"), std::string::npos) << problems;
  EXPECT_TRUE(problemsOf(text, limits24(true)).empty()) << joined(problemsOf(text, limits24(true)));
  // 670 s at 1 ns cannot finish, --allow-large or not
  const std::string longer = replaced(text, "until_s: 20", "until_s: 670");
  EXPECT_NE(joined(problemsOf(longer, limits24(true))).find("more than 4e+10 steps cannot finish"), std::string::npos);
}

TEST_F(BadInput, FewerThanTwoSamples) {
  const std::string text = replaced(kShortScenario, "sample_rate_hz: 100", "sample_rate_hz: 0.01");
  const std::string err = runExpectingBadInput(text);
  EXPECT_NE(err.find(file_ + ": simulation.sample_rate_hz = 0.01: 20 s of motion gives 1 sample; the estimators need "
                             "at least 2"),
            std::string::npos)
      << err;
}

TEST_F(BadInput, APhaseShorterThanAPhysicsStep) {
  const std::string text = replaced(kShortScenario, kFirstRest, "{type: rest, duration_s: 1e-12}");
  const std::string err = runExpectingBadInput(text);
  EXPECT_NE(err.find(file_ + ": motion: a phase of 1e-12 s is shorter than one physics step"), std::string::npos) << err;
}

TEST_F(BadInput, DropsThatLeaveTooFewSamplesAreQuotedExactly) {
  // the message said "= 1" for 0.99999999999, contradicting its own rule (< 1), and came after the simulation
  const std::string with_drops =
      replaced(kShortScenario, "  accel: {noise_density_mps2_per_rthz: 0.0011768}",
               "  accel: {noise_density_mps2_per_rthz: 0.0011768}\n  timing: {drop_probability: 0.99999999999}");
  const std::string err = runExpectingBadInput(with_drops);
  EXPECT_NE(err.find(file_ + ": sensor.timing.drop_probability = 0.99999999999: keeps about 2e-08 of the 2001 samples; "
                             "at least 2 must remain"),
            std::string::npos)
      << err;
}

TEST_F(BadInput, AMissingModelFileIsFoundBeforeTheSimulation) {
  const std::string missing = (dir_ / "nothere.xml").string();
  std::string err = runExpectingBadInput(
      replaced(kShortScenario, "  sample_rate_hz: 100", "  sample_rate_hz: 100\n  model_file: " + missing));
  EXPECT_NE(err.find(file_ + ": simulation.model_file = " + missing + ": no such file"), std::string::npos) << err;

  err = runExpectingBadInput(
      replaced(kShortScenario, "  sample_rate_hz: 100", "  sample_rate_hz: 100\n  model_file: " + dir_.string()));
  EXPECT_NE(err.find(": not a regular file"), std::string::npos) << err;

  const fs::path broken = dir_ / "broken.xml";
  writeFile(broken, "<mujoco><worldbody><body name=\"x\"><geom size=\"1\"/></body></worldbody></mujoco>\n");
  err = runExpectingBadInput(
      replaced(kShortScenario, "  sample_rate_hz: 100", "  sample_rate_hz: 100\n  model_file: " + broken.string()));
  EXPECT_NE(err.find("simulation.model_file = " + broken.string() + ": model " + broken.string() +
                     ": no site named \"imu\""),
            std::string::npos)
      << err;
}

TEST_F(BadInput, AnEstimatorNameTooLongForAFileName) {
  const std::string name(300, 'p');
  const std::string text = replaced(kShortScenario, "{name: mahony6, type: mahony6}", "{name: " + name + ", type: mahony6}");
  const std::string err = runExpectingBadInput(text);
  EXPECT_NE(err.find("estimators[1].name = " + name.substr(0, 60) + "...: longer than 64 characters"),
            std::string::npos)
      << err;
}

TEST_F(BadInput, AnEmptyOutPathIsAUsageError) {
  writeFile(dir_ / "s.yaml", kShortScenario);
  const CliResult r = cli({"run", (dir_ / "s.yaml").string(), "--out", ""});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("--out: expected a folder, got an empty path"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace imubench::app::test

// The shipped scenarios parse and describe the paper's runs; their README lists every parameter
// exactly as `imubench params` prints it.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "imubench/app/errors.hpp"
#include "imubench/app/run.hpp"
#include "imubench/app/scenario.hpp"
#include "imubench/estimator/registry.hpp"
#include "test_support.hpp"

namespace imubench::app::test {
namespace {

const fs::path kScenarios = fs::path(IMUBENCH_SOURCE_DIR) / "scenarios";

TEST(Scenarios, PaperNineAxisIsTable3) {
  const Scenario s = loadScenario(kScenarios / "paper_desk_rotation_9axis.yaml");
  EXPECT_EQ(s.name, "paper_desk_rotation_9axis");
  EXPECT_DOUBLE_EQ(sim::totalDuration(s.motion), 670.0);
  EXPECT_EQ(sim::totalTurns(s.motion, s.seed), 117);
  std::vector<std::string> names;
  for (const auto& e : s.estimators) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"paper", "paper_literal", "mahony6", "mahony9_raw", "madgwick6",
                                             "madgwick9_raw", "mahony9_ellipsoid", "madgwick9_ellipsoid"}));
  EXPECT_TRUE(std::holds_alternative<PaperType>(s.estimators[0].type));
  EXPECT_DOUBLE_EQ(s.sensor.gyro.noise_density, 0.007 * kDegToRad);
  EXPECT_EQ(s.sensor.mag.hard_iron, Eigen::Vector3d(25, -40, 15));
}

TEST(Scenarios, PaperSixAxisIsTable2) {
  const Scenario s = loadScenario(kScenarios / "paper_desk_rotation_6axis.yaml");
  EXPECT_DOUBLE_EQ(sim::totalDuration(s.motion), 615.0);
  EXPECT_EQ(sim::totalTurns(s.motion, s.seed), 105);
}

TEST(Scenarios, TurntableAndFreeAccelerationParseWithTheirLabelledPhases) {
  const Scenario turntable = loadScenario(kScenarios / "turntable.yaml");
  EXPECT_DOUBLE_EQ(sim::totalDuration(turntable.motion), 93.0);
  const auto spin = sim::expandTimeline(turntable.motion, turntable.seed).at(4);
  EXPECT_EQ(spin.phase, Phase::kTurntable);
  EXPECT_DOUBLE_EQ(std::get<sim::TurntablePhase>(spin.spec).rate, 30.0 * kDegToRad);
  EXPECT_EQ(turntable.estimators.at(1).name, "paper_no_guard");

  const Scenario accel = loadScenario(kScenarios / "free_acceleration.yaml");
  EXPECT_DOUBLE_EQ(sim::totalDuration(accel.motion), 143.0);
  int shaking = 0;
  for (const auto& segment : sim::expandTimeline(accel.motion, accel.seed)) shaking += segment.phase == Phase::kFreeAcceleration;
  EXPECT_EQ(shaking, 6);
  EXPECT_EQ(accel.estimators.at(1).name, "paper_no_xi_a");
}

TEST(Scenarios, EveryTypeAtItsDefaultsReadsBackFromTheResolvedYaml) {
  // resolved.yaml writes every parameter of every estimator: a preset's value outside its key's
  // range (paper_literal's bias_tracker.change_interval_s 0 against "> 0", found by scenario_fuzz)
  // made the resolved.yaml of every run with that estimator unreadable
  Scenario s = loadScenario(kScenarios / "paper_desk_rotation_9axis.yaml");
  s.estimators.clear();
  for (const std::string_view type : estimatorTypeNames()) {
    s.estimators.push_back(EstimatorSpec{std::string(type), *estimatorTypeFromName(type)});
  }
  const std::string text = resolvedYaml(s);
  try {
    EXPECT_EQ(resolvedYaml(parseScenario(text, "resolved.yaml")), text);
  } catch (const InputError& e) {
    ADD_FAILURE() << e.what();
  }
}

TEST(Scenarios, ReadmeListsEveryParameter) {
  const std::string readme = readFile(kScenarios / "README.md");
  EXPECT_NE(readme.find(parametersMarkdown()), std::string::npos)
      << "scenarios/README.md is stale: regenerate its last section with `imubench params`";
}

TEST(Scenarios, EllipsoidBaselinesTakeTheFitOrAreDisabled) {
  const Scenario s = loadScenario(kScenarios / "paper_desk_rotation_9axis.yaml");
  EllipsoidFitResult fit;
  fit.ok = true;
  fit.correction = Eigen::Vector3d(1.1, 0.9, 1.0).asDiagonal();
  fit.hard_iron_uT = Eigen::Vector3d(25, -40, 15);
  const EstimatorPlan plan = withFixedCalibration(s.estimators, fit);
  ASSERT_EQ(plan.run.size(), s.estimators.size());
  EXPECT_TRUE(plan.disabled.empty());
  for (const auto& spec : plan.run) {
    const bool fixed = spec.name == "mahony9_ellipsoid" || spec.name == "madgwick9_ellipsoid";
    const FixedMagCalibration* calibration = spec.fixedCalibration();
    ASSERT_EQ(calibration != nullptr, fixed) << spec.name;
    if (!fixed) continue;
    EXPECT_EQ(calibration->correction, fit.correction) << spec.name;
    EXPECT_EQ(calibration->hard_iron_uT, fit.hard_iron_uT) << spec.name;
  }

  // a refused fit disables exactly the estimators that need it, naming the refusal
  fit.ok = false;
  fit.refusal = "planar data";
  const EstimatorPlan refused = withFixedCalibration(s.estimators, fit);
  ASSERT_EQ(refused.disabled.size(), 2u);
  EXPECT_EQ(refused.disabled[0].spec.name, "mahony9_ellipsoid");
  EXPECT_EQ(refused.disabled[1].spec.name, "madgwick9_ellipsoid");
  for (const auto& d : refused.disabled) EXPECT_NE(d.reason.find("refused: planar data"), std::string::npos) << d.reason;
  ASSERT_EQ(refused.run.size(), s.estimators.size() - 2);
  for (const auto& spec : refused.run) EXPECT_EQ(spec.fixedCalibration(), nullptr) << spec.name;
}

}  // namespace
}  // namespace imubench::app::test
